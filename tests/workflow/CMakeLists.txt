# Tests of `aeroid run` (pipeline/workflow): the workflow file, the up-to-date
# checks, whole runs of a small demo workflow, and the Snakefile.
aeroid_add_test(aeroid_workflow_test
  SOURCES run_workflow_test.cc validation_parts_test.cc workflow_file_test.cc freshness_test.cc
    stage_cli_test.cc
    workflow_test_support.cc
  LIBS aeroid_workflow aeroid_stage_cli)

# Runs workflows/Snakefile with the aeroid executable built here.
aeroid_add_test(aeroid_snakemake_test
  SOURCES snakemake_test.cc workflow_test_support.cc
  LIBS aeroid_workflow)
target_compile_definitions(aeroid_snakemake_test PRIVATE AEROID_BINARY="$<TARGET_FILE:aeroid>")
add_dependencies(aeroid_snakemake_test aeroid)
