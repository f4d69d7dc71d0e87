// The synthetic identification case shared by the aerodynamic-mode tests:
// the twin-jet (workflows/aircraft/twinjet.toml, its DAVE-ML baseline is the
// a priori model) whose true aerodynamics differ from that baseline by a
// known increment (a CL(alpha) spline, CD0, Cm0, Cm_alpha, Cm_q, Cl_p,
// Cn_beta) and whose engine delivers K_e = 0.85 of the modelled thrust. The
// maneuvers come from `aeroid simulate` (support/simulated_archive.h): a
// continuous aircraft integrated finely, the twin-jet archive's sensor
// positions and noise, the demo's light turbulence, no instrument biases or
// scale factors (these tests run no kinematic stage).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/maneuver.h"
#include "estimation/increment_binding.h"
#include "model/aircraft_config.h"
#include "model/model_structure.h"
#include "support/simulated_archive.h"
#include "support/test_support.h"

namespace aeroid::testing_aero {

inline constexpr double kTruthEngineScale = 0.85;

inline const char* kStructureToml = R"(
format = "aeroid-model-structure-1"
name = "synthetic increment"
[reference]
wing_area = 50.0
span = 20.0
chord = 2.7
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

// The a priori aircraft: the twin-jet's DAVE-ML baseline, K_e = 1.
inline Aircraft Baseline() {
  return LoadAircraftConfig(testing::SourcePath("workflows/aircraft/twinjet.toml"));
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

// The simulate config of the case: the twin-jet test config
// (testing::TwinJetSimulateConfig: 4 maneuver types, light turbulence) with
// the truth increment `truth` (its current values), K_e = kTruthEngineScale,
// `count` maneuvers, no biases or scale factors. The truth increment file
// goes to `dir`.
inline toml::table ArchiveConfig(const IncrementModel& truth, int count, const std::string& dir) {
  toml::table c = testing::TwinJetSimulateConfig();
  testing::SetTruthIncrement(&c, WriteModelStructureToml(truth), dir);
  testing::SetConfig(&c, "truth", "engine_scale", toml::value<double>(kTruthEngineScale));
  testing::SetConfig(&c, "archive", "maneuvers", toml::value<int64_t>(count));
  testing::ClearConfig(&c, "bias");
  testing::ClearConfig(&c, "scale_factor");
  return c;
}

// `count` maneuvers of the case, each cut to its first `duration_s` seconds
// (0 = whole, 30 s), flown with the truth `truth`. `edit` may change the
// config first (calm air, ...).
template <typename Edit>
std::vector<Maneuver> SyntheticArchive(const IncrementModel& truth, int count, double duration_s,
                                       Edit edit) {
  const std::string dir = testing::FreshTemporaryFolder();
  toml::table c = ArchiveConfig(truth, count, dir);
  edit(&c);
  const testing::TestArchive a = testing::SimulateTestArchive(c, dir + "/simulated");
  std::vector<Maneuver> out = testing::LoadManeuvers(a, duration_s);
  std::filesystem::remove_all(dir);
  return out;
}
inline std::vector<Maneuver> SyntheticArchive(const IncrementModel& truth, int count,
                                              double duration_s = 0.0) {
  return SyntheticArchive(truth, count, duration_s, [](toml::table*) {});
}
// The same with this case's truth (TruthModel).
inline std::vector<Maneuver> SyntheticArchive(int count, double duration_s = 0.0) {
  return SyntheticArchive(TruthModel(), count, duration_s);
}

}  // namespace aeroid::testing_aero
