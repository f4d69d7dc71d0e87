# Layer 4, estimation: filters (Kalman and the paper's simple filter),
# multi-maneuver Levenberg-Marquardt, covariance and Cramer-Rao bounds, subset
# regression. Depends on core, io and model.
add_library(aeroid_estimation
  maneuver_normal_equations.cc
  multi_maneuver_lm.cc
  noise_level.cc
  parameter_statistics.cc
)
target_link_libraries(aeroid_estimation PUBLIC aeroid_model aeroid_io aeroid_core)
