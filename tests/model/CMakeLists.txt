aeroid_add_test(aeroid_model_test
  SOURCES dryden_turbulence_test.cc frames_test.cc input_signals_test.cc
  LIBS aeroid_model)
# Flight dynamics: sensor model, atmosphere, 6-DOF, integrators, trim.
aeroid_add_test(aeroid_dynamics_test
  SOURCES sensor_model_test.cc atmosphere_test.cc equations_of_motion_test.cc
          integrator_test.cc trim_test.cc f16_dynamics_test.cc
  LIBS aeroid_model Ceres::ceres)
# Incremental spline model: splines, multipliers, the model, body-axis
# forces, the structure TOML and its presets.
aeroid_add_test(aeroid_increment_test
  SOURCES increment_forces_test.cc increment_model_test.cc model_structure_test.cc
          multiplier_test.cc natural_cubic_spline_test.cc structure_presets_test.cc
  LIBS aeroid_model)
# DAVE-ML reader, compiled evaluator, exact derivatives and staticShot checks.
aeroid_add_test(aeroid_daveml_test
  SOURCES daveml_checkcases_test.cc daveml_errors_test.cc daveml_jacobian_test.cc
          daveml_mathml_test.cc daveml_tables_test.cc daveml_deep_input_test.cc
  LIBS aeroid_model)
