# Layer 6, workflow: `aeroid run` over a whole archive (workflow file,
# content-hash up-to-date checks, in-process stage runs). Depends on stages.
add_library(aeroid_workflow
  freshness.cc
  run_workflow.cc
  workflow.cc
  workflow_units.cc
)
target_link_libraries(aeroid_workflow PUBLIC aeroid_stages aeroid_io aeroid_core)
