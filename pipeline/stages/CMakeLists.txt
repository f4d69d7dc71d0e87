# Layer 5, stages: the typed Run<Stage>(options) -> Summary functions behind
# the executables in /stages. Depends on every layer below.
add_library(aeroid_stages
  estimate.cc
  estimate_report.cc
  batch.cc
  calibrated_maneuvers.cc
  simulate.cc
  simulate_config.cc
  synthetic_data_system.cc
  synthetic_flight.cc
  synthetic_maneuvers.cc
  ingest.cc
  kinematic.cc
  kinematic_report.cc
  model_delays.cc
  model_trim.cc
  structure.cc
  structure_linearise.cc
  structure_report.cc
  truth_grading.cc
  truth_at_knot.cc
  validate.cc
  validate_artifact.cc
  validate_assemble.cc
  validate_coefficients.cc
  validate_part.cc
  validate_report.cc
  validate_report_data.cc
  validate_report_json.cc
  validate_report_page.cc
  validate_totals.cc
)
target_link_libraries(aeroid_stages PUBLIC aeroid_estimation aeroid_model aeroid_io aeroid_core)
# The validation report copies the plotly.js that tools/setup-debian.sh
# installs from npm into the source tree (ValidateOptions::plotly_js overrides).
set_source_files_properties(validate_report.cc PROPERTIES COMPILE_DEFINITIONS
  AEROID_PLOTLY_JS_DEFAULT="${PROJECT_SOURCE_DIR}/tools/report/node_modules/plotly.js-dist-min/plotly.min.js")
