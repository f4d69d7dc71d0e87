// `aeroid model trim` as a library function: the flight condition from the
// units users have (Mach, CAS, pressure altitude), and the identified trim of
// a model artifact written here with a known increment and K_e, checked
// against the increment's forces and moment worked out by hand.
#include "stages/model_trim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/error.h"
#include "core/units.h"
#include "estimation/model_artifact.h"
#include "model/aircraft_config.h"
#include "model/equations_of_motion.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

using testing::ScratchDir;
using testing::SourcePath;

TEST(ModelTrim, TakesMachOrCasAtAPressureAltitudeOnAStandardDay) {
  ModelTrimOptions o;
  o.aircraft = "unused.toml";
  o.mach = 0.5;
  o.pressure_altitude_m = 25000 * kFtToM;
  std::string condition;
  TrimOptions t = TrimOptionsFor(o, &condition);
  // By hand: T = 288.15 - 0.0065 * 7620 = 238.62 K, a = sqrt(1.4 * 287.053 *
  // 238.62) = 309.670 m/s, V = 154.835 m/s; z = r0 H / (r0 - H) = 7629.15 m.
  EXPECT_NEAR(t.airspeed_mps, 154.835, 1e-3);
  EXPECT_NEAR(t.altitude_m, 7629.15, 0.01);
  EXPECT_NE(condition.find("(25000 ft)"), std::string::npos) << condition;
  o.mach = 0.0;
  o.calibrated_airspeed_mps = 250 * kKnotToMps;  // 250 KCAS at 10,000 ft is 288.7 KTAS
  o.pressure_altitude_m = 10000 * kFtToM;
  t = TrimOptionsFor(o, &condition);
  EXPECT_NEAR(t.airspeed_mps / kKnotToMps, 288.70, 0.01);
}

TEST(ModelTrim, RefusesTwoSpeedsOrNoAltitude) {
  ModelTrimOptions o;
  o.aircraft = "a.toml";
  o.mach = 0.5;
  o.true_airspeed_mps = 150.0;
  o.pressure_altitude_m = 1000.0;
  std::string e;
  EXPECT_FALSE(o.IsValid(&e));
  EXPECT_NE(e.find("exactly one speed"), std::string::npos) << e;
  o.true_airspeed_mps = 0.0;
  o.pressure_altitude_m = std::nan("");
  EXPECT_FALSE(o.IsValid(&e));
  EXPECT_NE(e.find("exactly one altitude"), std::string::npos) << e;
  EXPECT_THROW(RunModelTrim(o), InputError);
}

// The twin-jet of workflows/aircraft with its moment reference at the CG, so
// that the increment's moment is qbar S cbar dCm alone.
std::string TwinJetAtCg(const std::string& dir) {
  std::ifstream in(SourcePath("workflows/aircraft/twinjet.toml"));
  std::string text((std::istreambuf_iterator<char>(in)), {}), out;
  const std::string folder = SourcePath("workflows/aircraft") + "/";
  for (std::string line; !text.empty();) {
    const size_t nl = text.find('\n');
    line = text.substr(0, nl);
    text = nl == std::string::npos ? "" : text.substr(nl + 1);
    if (line.rfind("aero_reference_rel_cg_m", 0) == 0) continue;
    for (const char* f : {"twinjet_aero.dml", "twinjet_prop.dml"})
      if (const size_t p = line.find(std::string("\"") + f); p != std::string::npos)
        line.insert(p + 1, folder);
    out += line + "\n";
  }
  const std::string path = dir + "/twinjet_at_cg.toml";
  std::ofstream(path) << out;
  return path;
}

const char* kIncrement = R"(format = "aeroid-model-structure-1"
name = "known increment"
[reference]
wing_area = 50.0
span = 20.0
chord = 2.7
[[term]]
coefficient = "CL"
name = "bias"
initial = [0.05]
[[term]]
coefficient = "Cm"
name = "bias"
initial = [-0.01]
)";

std::string WriteModel(const std::string& dir, const std::string& aircraft, double k_e,
                       const Eigen::Vector2d& values) {
  ModelArtifact a;
  a.aircraft_name = "twin-jet";
  a.aircraft_source = aircraft;
  a.structure_toml = kIncrement;
  a.parameter_names = {"CL.bias", "Cm.bias"};
  a.parameter_values = values;
  a.parameter_free = {1, 1};
  a.engine_scale = k_e;
  const std::string path = dir + "/model.h5";
  WriteModelArtifact(path, a, Provenance{"test", {}, {}});
  return path;
}

TEST(ModelTrim, TrimsTheModelArtifactsIncrementAndEngineScaleAsWorkedOutByHand) {
  const std::string dir = ScratchDir();
  const std::string aircraft = TwinJetAtCg(dir);
  ModelTrimOptions o;
  o.model = WriteModel(dir, aircraft, 0.9, Eigen::Vector2d(0.05, -0.01));
  o.mach = 0.5;
  o.pressure_altitude_m = 25000 * kFtToM;
  const ModelTrimSummary s = RunModelTrim(o);  // the aircraft comes from the artifact
  ASSERT_TRUE(s.ok()) << s.FullReport();
  ASSERT_TRUE(s.has_identified);
  EXPECT_DOUBLE_EQ(s.identified.engine_scale, 0.9);
  const TrimResult& t = s.identified_trim;
  EXPECT_LT(t.max_residual, 1e-8);
  // Independently: the a priori aircraft with K_e = 0.9 and no increment, at
  // the identified trim, accelerates by minus the increment's force and
  // moment: dCL = 0.05 acts along (sin a, 0, -cos a) in body axes, dCm = -0.01
  // about y, so udot = -qbar S dCL sin(a)/m, wdot = +qbar S dCL cos(a)/m,
  // qdot = -qbar S cbar dCm / Iyy (p = r = 0).
  Aircraft bare = LoadAircraftConfig(aircraft);
  bare.engine_scale = 0.9;
  InputVector u = bare.DefaultInputs();
  for (int i = 0; i < bare.num_inputs(); ++i)
    u[i] = t.inputs[s.identified.InputIndex(bare.inputs[i])];
  const StateVector xdot = StateDerivative(bare, t.state.ToVector(), u);
  const double qbar = t.outputs.flight_condition[FlightVariable::kQbar];
  const double m = 18000.0, iyy = 250000.0, sw = 50.0, cbar = 2.7;
  EXPECT_NEAR(xdot[kStateU], -qbar * sw * 0.05 * std::sin(t.alpha) / m, 1e-8);
  EXPECT_NEAR(xdot[kStateW], qbar * sw * 0.05 * std::cos(t.alpha) / m, 1e-8);
  EXPECT_NEAR(xdot[kStateQ], qbar * sw * cbar * 0.01 / iyy, 1e-9);
  // More lift at the same weight: less alpha; nose-down dCm: more up elevator.
  EXPECT_LT(t.alpha, s.a_priori_trim.alpha);
  EXPECT_LT(t.inputs[s.identified.InputIndex("delta_e")],
            s.a_priori_trim.inputs[s.a_priori.InputIndex("delta_e")]);
  EXPECT_NE(s.BriefReport().find("identified"), std::string::npos);
}

TEST(ModelTrim, AZeroIncrementAtUnitEngineScaleTrimsLikeTheAPrioriAircraft) {
  const std::string dir = ScratchDir();
  ModelTrimOptions o;
  o.aircraft = TwinJetAtCg(dir);
  o.model = WriteModel(dir, o.aircraft, 1.0, Eigen::Vector2d::Zero());
  o.calibrated_airspeed_mps = 200 * kKnotToMps;
  o.pressure_altitude_m = 3000.0;
  const ModelTrimSummary s = RunModelTrim(o);
  ASSERT_TRUE(s.ok()) << s.FullReport();
  EXPECT_NEAR(s.identified_trim.alpha, s.a_priori_trim.alpha, 1e-10);
  EXPECT_NEAR(s.identified_trim.inputs[s.identified.InputIndex("power_lever")],
              s.a_priori_trim.inputs[s.a_priori.InputIndex("power_lever")], 1e-10);
}

TEST(ModelTrim, TrimsAStructureFilesInitialValuesWithAGivenEngineScale) {
  const std::string dir = ScratchDir();
  ModelTrimOptions o;
  o.aircraft = TwinJetAtCg(dir);
  o.increment = dir + "/increment.toml";
  std::ofstream(o.increment) << kIncrement;
  o.engine_scale = 0.9;
  o.mach = 0.5;
  o.pressure_altitude_m = 25000 * kFtToM;
  const ModelTrimSummary from_file = RunModelTrim(o);
  o.increment.clear();
  o.engine_scale = 0.0;
  o.model = WriteModel(dir, o.aircraft, 0.9, Eigen::Vector2d(0.05, -0.01));
  const ModelTrimSummary from_model = RunModelTrim(o);
  ASSERT_TRUE(from_file.ok() && from_model.ok());
  EXPECT_NEAR(from_file.identified_trim.alpha, from_model.identified_trim.alpha, 1e-12);
}

// A synthetic archive's truth folder (as aeroid simulate writes it): the
// truth aircraft is the baseline with increment.toml and truth.toml's K_e,
// trimmed like the same increment given as a structure file.
TEST(ModelTrim, TrimsAnArchivesTruthAircraftBesideTheIdentifiedModel) {
  const std::string dir = ScratchDir();
  const std::string aircraft = TwinJetAtCg(dir);
  std::ofstream(dir + "/increment.toml") << kIncrement;
  std::ofstream(dir + "/truth.toml") << "engine_scale = 0.9\nincrement = \"increment.toml\"\n";
  ModelTrimOptions o;
  o.model = WriteModel(dir, aircraft, 0.85, Eigen::Vector2d(0.04, -0.012));
  o.truth = dir;
  o.mach = 0.5;
  o.pressure_altitude_m = 25000 * kFtToM;
  const ModelTrimSummary s = RunModelTrim(o);
  ASSERT_TRUE(s.ok()) << s.FullReport();
  ASSERT_TRUE(s.has_truth && s.has_identified);
  EXPECT_DOUBLE_EQ(s.truth.engine_scale, 0.9);

  ModelTrimOptions by_file;
  by_file.aircraft = aircraft;
  by_file.increment = dir + "/increment.toml";
  by_file.engine_scale = 0.9;
  by_file.mach = o.mach;
  by_file.pressure_altitude_m = o.pressure_altitude_m;
  const ModelTrimSummary f = RunModelTrim(by_file);
  EXPECT_NEAR(s.truth_trim.alpha, f.identified_trim.alpha, 1e-12);
  EXPECT_NEAR(s.truth_trim.inputs[s.truth.InputIndex("delta_e")],
              f.identified_trim.inputs[f.identified.InputIndex("delta_e")], 1e-12);
  // The identified model (less lift, more nose-down) trims elsewhere.
  EXPECT_GT(std::abs(s.identified_trim.alpha - s.truth_trim.alpha), 1e-4);
  EXPECT_NE(s.BriefReport().find("ident. - truth"), std::string::npos);
}

TEST(ModelTrim, RefusesATruthFolderWithoutAnEngineScaleNamingItsFile) {
  const std::string dir = ScratchDir();
  ModelTrimOptions o;
  o.aircraft = TwinJetAtCg(dir);
  o.truth = dir;
  std::ofstream(dir + "/truth.toml") << "increment = \"increment.toml\"\n";
  o.mach = 0.5;
  o.pressure_altitude_m = 3000.0;
  try {
    RunModelTrim(o);
    FAIL() << "accepted a truth.toml without engine_scale";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truth.toml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace aeroid
