# Thin stage executables: parse flags, build the stage's Options, call the
# library's Run<Stage>(), print the Summary, map the outcome to an exit code.
