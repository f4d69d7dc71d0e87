# Layer 3, model: DAVE-ML models, atmosphere, frames, 6-DOF dynamics,
# measurement equations, trim, splines and the incremental model. Depends on
# core and io.
add_library(aeroid_model
  air_data.cc
  aircraft.cc
  aircraft_config.cc
  daveml_checkcases.cc
  daveml_compiler.cc
  daveml_eval.cc
  daveml_mathml.cc
  coefficient_model.cc
  daveml_model.cc
  daveml_parser.cc
  daveml_plan_builder.cc
  daveml_tables.cc
  daveml_units.cc
  daveml_xml.cc
  dryden_turbulence.cc
  equations_of_motion.cc
  equations_of_motion_jacobian.cc
  frames.cc
  input_signals.cc
  integrator.cc
  trim.cc
  increment_forces.cc
  increment_model.cc
  increment_variables.cc
  model_structure.cc
  model_structure_writer.cc
  multiplier.cc
  natural_cubic_spline.cc
)
target_link_libraries(aeroid_model PUBLIC aeroid_core aeroid_io PRIVATE pugixml::pugixml)
aeroid_inline_string_ops(aeroid_model)  # cmake/string_ops.cmake
target_link_libraries(aeroid_model PRIVATE Ceres::ceres)  # Jet autodiff of the 6-DOF equations
