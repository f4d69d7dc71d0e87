# Thin stage executables: parse flags, build the stage's Options, call the
# library's Run<Stage>(), print the Summary, map the outcome to an exit code.
# Their flags, config reading and validation come from the Options' field
# visitor (stage_cli.h).
add_library(aeroid_stage_cli STATIC stage_cli.cc)
target_include_directories(aeroid_stage_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(aeroid_stage_cli PUBLIC aeroid_io aeroid_core CLI11::CLI11)

add_executable(aeroid_ingest aeroid_ingest.cc)
target_link_libraries(aeroid_ingest PRIVATE aeroid_stages aeroid_stage_cli CLI11::CLI11)

add_executable(aeroid_kinematic aeroid_kinematic.cc)
target_link_libraries(aeroid_kinematic PRIVATE aeroid_stages aeroid_stage_cli CLI11::CLI11)

add_executable(aeroid_estimate aeroid_estimate.cc)
target_link_libraries(aeroid_estimate PRIVATE aeroid_stages aeroid_archive aeroid_stage_cli CLI11::CLI11)

add_executable(aeroid_structure aeroid_structure.cc)
target_link_libraries(aeroid_structure PRIVATE aeroid_stages aeroid_stage_cli CLI11::CLI11)

add_executable(aeroid_validate aeroid_validate.cc)
target_link_libraries(aeroid_validate PRIVATE aeroid_stages aeroid_stage_cli CLI11::CLI11)

# aeroid: the umbrella executable; one <name>_command.cc per subcommand.
add_executable(aeroid
  aeroid.cc
  model_check_command.cc
  model_trim_command.cc
  simulate_command.cc
  grade_command.cc
  models_command.cc
  run_command.cc
)
target_link_libraries(aeroid PRIVATE aeroid_workflow aeroid_stages aeroid_archive aeroid_model CLI11::CLI11)

# Stage executables carry the names users type (aeroid-ingest, ...).
foreach(stage ingest kinematic estimate structure validate)
  if(TARGET aeroid_${stage})
    set_target_properties(aeroid_${stage} PROPERTIES OUTPUT_NAME aeroid-${stage})
  endif()
endforeach()

# With AEROID_STATIC_LINK the executables are also position-dependent
# (-no-pie): the loader then has no 40 000 relative relocations of their own
# to apply, which dirtied a page each (aeroid-estimate --help: 333 -> 224 page
# faults, 11 -> 9 ms). Not with ThreadSanitizer, which needs PIE.
if(AEROID_STATIC_LINK AND NOT AEROID_SANITIZE_THREAD)
  foreach(exe aeroid_ingest aeroid_kinematic aeroid_estimate aeroid_structure aeroid_validate aeroid)
    target_link_options(${exe} PRIVATE -no-pie)
  endforeach()
endif()
