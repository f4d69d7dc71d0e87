aeroid_add_test(aeroid_estimation_test
  SOURCES multi_maneuver_lm_test.cc noise_level_test.cc colored_residuals_test.cc
          bounds_artifact_version_test.cc calibration_uncertainty_test.cc
          maneuver_normal_equations_test.cc brent_minimise_test.cc noise_bias_test.cc
  LIBS aeroid_estimation Ceres::ceres)
aeroid_add_test(aeroid_residual_mask_test
  SOURCES residual_mask_test.cc
  LIBS aeroid_estimation aeroid_test_simulate)
aeroid_add_test(aeroid_subset_test
  SOURCES qr_accumulator_test.cc subset_regression_test.cc subset_bounds_test.cc subset_selection_test.cc
          subset_excitation_test.cc
          subset_colored_t_test.cc
          subset_test_problems.cc
  LIBS aeroid_estimation)
aeroid_add_test(aeroid_kinematic_test
  SOURCES kinematic_model_test.cc kinematic_problem_test.cc kinematic_calibration_test.cc
          kinematic_force_model_test.cc kinematic_jet_kernels_test.cc
          kinematic_filter_kernels_test.cc
  LIBS aeroid_estimation aeroid_test_simulate)
aeroid_add_test(aeroid_aero_test
  SOURCES simple_filter_test.cc tau_schedule_test.cc aero_sensors_test.cc textbook_outputs_test.cc
          textbook_model_test.cc instrument_bias_test.cc instrument_delay_test.cc input_noise_bounds_test.cc
          evaluation_memo_test.cc equations_of_motion_jacobian_test.cc rk4_transition_test.cc
          sensitivity_product_test.cc
  LIBS aeroid_estimation aeroid_test_simulate)
aeroid_add_test(aeroid_aero_initial_estimate_test
  SOURCES aero_initial_estimate_test.cc
  LIBS aeroid_estimation aeroid_test_simulate)
aeroid_add_test(aeroid_unmodelled_controls_test
  SOURCES unmodelled_controls_test.cc
  LIBS aeroid_estimation)
aeroid_add_test(aeroid_validation_metrics_test
  SOURCES validation_metrics_test.cc
  LIBS aeroid_estimation)
