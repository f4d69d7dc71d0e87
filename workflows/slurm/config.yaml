# Snakemake 7 profile for a Slurm cluster: every job of workflows/Snakefile
# is one sbatch job with the rule's threads and resources (mem_mb, runtime
# in minutes). Run from a login node, in the folder that should hold the
# job logs:
#   mkdir -p slurm-logs
#   snakemake -s workflows/Snakefile --profile workflows/slurm \
#     --config workflow=/path/to/archive.toml aeroid=/path/to/build/stages/aeroid
# The output folder named by the workflow file must be on a file system the
# compute nodes share. Add --account/--partition to `cluster` as your site
# requires. Profile keys are Snakemake's long option names.
cluster: "sbatch --parsable --job-name=aeroid-{rule} --cpus-per-task={threads} --mem={resources.mem_mb} --time={resources.runtime} --output=slurm-logs/%x-%j.log"
cluster-cancel: scancel
jobs: 200
latency-wait: 60
restart-times: 1
keep-going: true
printshellcmds: true
default-resources:
  - mem_mb=2000
  - runtime=60
