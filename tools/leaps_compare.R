# Exhaustive best subsets of every size with R's leaps package (Furnival-Wilson
# in Fortran) for tools/bench_subset.cc. Reads <dir>/dims.txt ("rows cols
# nvmax") and <dir>/xy.bin (X column-major, then y, as doubles); writes
# <dir>/leaps_out.txt: the elapsed seconds of regsubsets, then one line per size
# "k rss col1 ... colk" (1-based columns).
#   Rscript tools/leaps_compare.R /tmp/bench_subset_XXXX
args <- commandArgs(trailingOnly = TRUE)
dir <- args[1]
suppressPackageStartupMessages(library(leaps))
dims <- scan(file.path(dir, "dims.txt"), quiet = TRUE)
n <- dims[1]; p <- dims[2]; nvmax <- dims[3]
con <- file(file.path(dir, "xy.bin"), "rb")
x <- matrix(readBin(con, "double", n * p), n, p)
y <- readBin(con, "double", n)
close(con)
colnames(x) <- paste0("c", seq_len(p))
elapsed <- system.time(
  fit <- regsubsets(x, y, method = "exhaustive", nvmax = nvmax, intercept = FALSE,
                    really.big = TRUE)
)[["elapsed"]]
s <- summary(fit)
out <- file(file.path(dir, "leaps_out.txt"), "w")
writeLines(format(elapsed, digits = 10), out)
for (k in seq_len(nrow(s$which))) {
  cols <- which(s$which[k, ])
  writeLines(paste(length(cols), format(s$rss[k], digits = 17), paste(cols, collapse = " ")), out)
}
close(out)
