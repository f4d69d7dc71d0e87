# Thin stage executables: parse flags, build the stage's Options, call the
# library's Run<Stage>(), print the Summary, map the outcome to an exit code.

add_executable(aeroid_kinematic aeroid_kinematic.cc)
target_link_libraries(aeroid_kinematic PRIVATE aeroid_stages CLI11::CLI11)

add_executable(aeroid_ingest aeroid_ingest.cc)
target_link_libraries(aeroid_ingest PRIVATE aeroid_stages CLI11::CLI11)
