# The aeroid library, bottom layer first. A layer links only layers listed
# before it here; lower layers never include upper ones.
#   core        units, frames, channels, maneuvers, options, errors, hashing
#   io          HDF5 artifacts, raw flight-data readers, channel maps
#   model       DAVE-ML, atmosphere, 6-DOF dynamics, trim, splines
#   estimation  filters, Levenberg-Marquardt, subset regression, covariance
#   archive     model archive (SQLite index), DAVE-ML and C export
#   stages      the Run<Stage> functions behind the executables
#   workflow    aeroid run: whole-archive runs over the stages, make-style
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(model)
add_subdirectory(estimation)
add_subdirectory(archive)
add_subdirectory(stages)
add_subdirectory(workflow)
