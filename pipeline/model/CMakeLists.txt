# Layer 3, model: DAVE-ML models, atmosphere, frames, 6-DOF dynamics,
# measurement equations, trim, splines and the incremental model. Depends on
# core and io.
add_library(aeroid_model
  dryden_turbulence.cc
  frames.cc
  input_signals.cc
)
target_link_libraries(aeroid_model PUBLIC aeroid_core aeroid_io PRIVATE pugixml::pugixml)
