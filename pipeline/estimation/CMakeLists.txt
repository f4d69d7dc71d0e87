# Layer 4, estimation: filters (Kalman and the paper's simple filter),
# multi-maneuver Levenberg-Marquardt, covariance and Cramer-Rao bounds, subset
# regression. Depends on core, io and model.
add_library(aeroid_estimation
  maneuver_normal_equations.cc
  multi_maneuver_lm.cc
  noise_level.cc
  leaps_tree.cc
  subset_bounds.cc
  subset_incumbents.cc
  qr_accumulator.cc
  subset_regression.cc
  subset_selection.cc
  subset_selection_criteria.cc
  colored_residuals.cc
  parameter_statistics.cc
  kinematic_data.cc
  kinematic_model.cc
  kinematic_problem.cc
  brent_minimise.cc
  kinematic_noise.cc
  calibration.cc
  calibration_artifact.cc
  aero_outputs.cc
  aero_sensors.cc
  increment_binding.cc
  increment_point.cc
  rk4_transition.cc
  simple_filter.cc
  aero_problem.cc
  exciting_samples.cc
  evaluation_memo.cc
  maneuver_fit.cc
  ml_noise.cc
  noise_bias.cc
  tau_schedule.cc
  model_artifact.cc
  structure_artifact.cc
  validation_metrics.cc
  unmodelled_controls.cc
)
target_link_libraries(aeroid_estimation PUBLIC aeroid_model aeroid_io aeroid_core)
aeroid_inline_string_ops(aeroid_estimation)  # cmake/string_ops.cmake
target_link_libraries(aeroid_estimation PRIVATE Ceres::ceres)  # Jet autodiff in the aerodynamic-mode outputs
