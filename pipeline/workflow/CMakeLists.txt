# Layer 6, workflow: `aeroid run` over a whole archive (workflow file,
# content-hash up-to-date checks, in-process stage runs). Depends on stages
# and archive (each estimated model is registered).
add_library(aeroid_workflow
  freshness.cc
  run_workflow.cc
  workflow.cc
  workflow_units.cc
)
target_link_libraries(aeroid_workflow PUBLIC aeroid_stages aeroid_archive aeroid_io aeroid_core)
