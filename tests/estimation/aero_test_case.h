// The synthetic identification case shared by the aerodynamic-mode tests: a
// linear-baseline jet whose true aerodynamics differ from the a priori
// baseline by a known increment (a CL(alpha) spline, CD0, Cm0, Cm_alpha,
// Cm_q, Cl_p, Cn_beta) and whose engine delivers K_e = 0.85 of the measured
// thrust, flown through a few multistep maneuvers.
#pragma once

#include <string>
#include <vector>

#include "core/maneuver.h"
#include "estimation/aero_synthetic.h"
#include "estimation/increment_binding.h"
#include "model/model_structure.h"

namespace aeroid::testing_aero {

inline constexpr double kTruthEngineScale = 0.85;

inline const char* kStructureToml = R"(
format = "aeroid-model-structure-1"
name = "synthetic increment"
[reference]
wing_area = 30.0972
span = 14.49
chord = 1.215
reference_speed = 110.0
[knots]
alpha = {values = [0, 5, 10], unit = "deg"}
[[term]]
coefficient = "CL"
name = "alpha"
inputs = ["alpha"]
knots = ["alpha"]
[[term]]
coefficient = "CD"
name = "CD0"
[[term]]
coefficient = "Cm"
name = "Cm0"
[[term]]
coefficient = "Cm"
name = "Cmalpha"
multiplier = "alpha"
[[term]]
coefficient = "Cm"
name = "Cmq"
multiplier = "q_hat"
[[term]]
coefficient = "Cl_stab"
name = "Clp"
multiplier = "p_hat"
[[term]]
coefficient = "Cn_stab"
name = "Cnb"
multiplier = "beta"
)";

// CL.alpha[0..2], CD0, Cm0, Cmalpha, Cmq, Clp, Cnb.
inline std::vector<double> TruthValues() {
  return {0.03, 0.05, 0.02, 0.006, 0.01, -0.20, -4.0, -0.10, 0.03};
}

inline IncrementModel StructureWithZeros() {
  return LoadModelStructureString(kStructureToml, "synthetic increment");
}

inline IncrementModel TruthModel() {
  IncrementModel m = StructureWithZeros();
  const std::vector<double> v = TruthValues();
  m.SetParameterValues(v);
  return m;
}

// `count` maneuvers at different speeds, longitudinal and lateral inputs.
inline std::vector<Maneuver> SyntheticArchive(const IncrementModel& truth, int count,
                                              double duration_s = 20.0, double noise = 1.0,
                                              const std::string& integrator = "rk4") {
  Aircraft flown = WithIncrement(MakeLinearBaselineJet(), truth, truth.parameter_values());
  flown.engine_scale = kTruthEngineScale;
  std::vector<Maneuver> out;
  for (int k = 0; k < count; ++k) {
    SyntheticManeuverSpec s;
    s.id = "m" + std::to_string(k);
    s.airspeed_mps = 95.0 + 15.0 * (k % 4);
    s.altitude_m = 2000.0 + 700.0 * (k % 3);
    s.duration_s = duration_s;
    s.elevator_rad = 0.02;
    s.aileron_rad = 0.03;
    s.rudder_rad = 0.03;
    s.thrust_step = (k % 2 == 0) ? 0.3 : -0.3;
    s.noise_scale = noise;
    s.seed = 100 + k;
    s.integrator = integrator;
    out.push_back(SimulateManeuver(flown, s));
  }
  return out;
}

}  // namespace aeroid::testing_aero
