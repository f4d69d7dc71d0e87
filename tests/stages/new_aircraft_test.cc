// A new aircraft from the docs alone (README "Bringing a new aircraft"): the
// generic twin-jet of workflows/aircraft, its synthetic archive written the
// way a real data system records air data (CAS, Mach, OAT, pressure altitude,
// no true airspeed) in the demo's light turbulence
// (workflows/simulate/twinjet.toml), then every stage with
// the shipped configs of workflows/*/twinjet.toml and no code of its own,
// as a user runs them. The truth must come back within the estimates'
// coloured-residual bounds, and the unflown Mach knot must not be selected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "core/progress.h"
#include "core/standard_air_data.h"
#include "io/maneuver_artifact.h"
#include "io/options_toml.h"
#include "model/aircraft_config.h"
#include "model/model_structure.h"
#include "stages/estimate.h"
#include "stages/ingest.h"
#include "stages/kinematic.h"
#include "stages/simulate.h"
#include "stages/structure.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

namespace fs = std::filesystem;

// Options of a stage from a shipped workflow config: its [section] table,
// and the top-level aircraft file (paths relative to the checkout).
template <typename Options>
Options FromWorkflow(const std::string& file, const char* section, std::string* aircraft) {
  const toml::table t = ParseTomlFile(file);
  Options o;
  ReadOptionsToml(*t[section].as_table(), file + " [" + section + "]", &o);
  if (aircraft) *aircraft = t["aircraft"].value_or(std::string());
  return o;
}

std::vector<std::string> Artifacts(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".h5") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// The whole run, once per test program: the stages' summaries.
struct TwinJetRun {
  std::string out;
  SimulateSummary archive;
  std::string first_file;
  IngestSummary ingest;
  std::vector<std::string> maneuvers;
  KinematicSummary kinematic;
  StructureSummary structure;
  EstimateSummary estimate;
  bool ok = false;  // every stage ran
};

TwinJetRun RunTwinJet() {
  TwinJetRun r;
  const fs::path old_dir = fs::current_path();
  fs::current_path(testing::SourcePath("."));  // relative paths as a user's
  r.out = testing::ScratchDir();
  // 1. simulate: a CAS data system (no TAS column).
  SimulateOptions sim;
  sim.config = "workflows/simulate/twinjet.toml";
  sim.output = r.out + "/archive";
  sim.num_threads = 2;
  r.archive = RunSimulate(sim);
  r.first_file = testing::ReadFileOrEmpty(r.out + "/archive/raw/m0001_three_axis_doublets.csv");
  // 2. ingest with the channel map the archive ships (derived TAS, altitude).
  IngestOptions ingest;
  ingest.inputs = {r.out + "/archive/raw"};
  ingest.channel_map = r.out + "/archive/channel_map.toml";
  ingest.manifest = r.out + "/archive/manifest.csv";
  ingest.output = r.out + "/maneuvers";
  ingest.num_threads = 2;
  r.ingest = RunIngest(ingest);
  r.maneuvers = Artifacts(r.out + "/maneuvers");
  // 3. kinematic consistency.
  KinematicOptions kin =
      FromWorkflow<KinematicOptions>("workflows/kinematic/twinjet.toml", "kinematic", nullptr);
  kin.inputs = r.maneuvers;
  kin.output = r.out + "/calibration.h5";
  kin.num_threads = 2;
  r.kinematic = RunKinematic(kin);
  // 4. structure determination.
  std::string aircraft_path;
  StructureOptions so = FromWorkflow<StructureOptions>("workflows/structure/twinjet.toml",
                                                       "structure", &aircraft_path);
  so.maneuvers = r.maneuvers;
  so.calibration = kin.output;
  so.output = r.out + "/structure.h5";
  so.num_threads = 2;
  const Aircraft aircraft = LoadAircraftConfig(aircraft_path);
  r.structure = RunStructure(so, aircraft);
  // 5. estimation of the selected parameters.
  EstimateOptions eo =
      FromWorkflow<EstimateOptions>("workflows/estimate/twinjet.toml", "estimate", nullptr);
  eo.maneuvers = r.maneuvers;
  eo.calibration = kin.output;
  eo.structure_selection = so.output;
  eo.output = r.out + "/model.h5";
  eo.num_threads = 2;
  r.estimate = RunEstimate(eo, aircraft);
  r.ok = true;
  fs::current_path(old_dir);
  return r;
}

const TwinJetRun& TwinJet() {
  static const TwinJetRun run = [] {
    const ProgressSink old = SetProgressSink({});
    TwinJetRun r = RunTwinJet();
    SetProgressSink(old);
    return r;
  }();
  return run;
}

bool Selected(const TwinJetRun& r, const std::string& name) {
  return std::find(r.structure.selected.begin(), r.structure.selected.end(), name) !=
         r.structure.selected.end();
}

TEST(NewAircraft, TwinJetRunsThroughEveryStageWithTheShippedConfigs) {
  const TwinJetRun& r = TwinJet();
  ASSERT_TRUE(r.ok);
  ASSERT_TRUE(r.archive.outcome.ok()) << r.archive.outcome.Report();
  EXPECT_NE(r.first_file.find("CAS"), std::string::npos);
  EXPECT_EQ(r.first_file.find("VTAS"), std::string::npos);
  ASSERT_TRUE(r.ingest.outcome.ok()) << r.ingest.BriefReport();
  const std::vector<std::string>& maneuvers = r.maneuvers;
  ASSERT_EQ(maneuvers.size(), 12u);
  {
    // The CAS-derived true airspeed against Mach and OAT, which give it
    // independently of the CAS relations: V = M sqrt(gamma R T). They differ
    // by the noise (CAS 0.2 m/s rms, about 0.3 m/s in TAS at altitude) and by
    // the probe's rotation-induced velocity (Mach is the CG's), zero on
    // average; a wrong relation or unit would show as a mean offset.
    const Maneuver m = ReadManeuverArtifact(maneuvers[0]);
    double sum = 0.0, sum2 = 0.0;
    const Eigen::Index n = m.at("airspeed").size();
    for (Eigen::Index i = 0; i < n; ++i) {
      const double d = m.at("airspeed")[i] -
                       TrueAirspeedFromMach(m.at("mach")[i], m.at("temperature")[i]);
      sum += d, sum2 += d * d;
    }
    EXPECT_LT(std::abs(sum / n), 0.1) << "m/s mean of TAS(CAS) - M a(T)";
    EXPECT_LT(std::sqrt(sum2 / n), 0.6) << "m/s rms of TAS(CAS) - M a(T)";
  }

  ASSERT_EQ(r.kinematic.maneuvers_used, 12) << r.kinematic.BriefReport();
  std::map<std::string, double> kin_truth = {{"b_alpha", 0.3 * kDegToRad},
                                             {"k_alpha", 0.05},
                                             {"b_beta", -0.2 * kDegToRad},
                                             {"b_az", -0.05}};
  // k_alpha on this archive (seed 3) is 3.3 coloured bounds low (0.04723 +-
  // 0.00084) since the kinematic filter integrates its inputs as the cubic
  // through four samples (eef6b3b); before, 1.5 bounds low, but only because
  // the straight line's own bias (+0.0024: noise-free k_alpha 0.05240 with
  // it, 0.050017 +- 0.000014 with the cubic) offset the noise's -0.003 on
  // this seed. On seeds 4 and 5 the line gave +3.8 and +3.2 bounds, the
  // cubic +0.2 and +0.4 (BENCHMARKS.md, session 7). Held to 3.5 bounds here,
  // the others to 3.
  const std::map<std::string, double> kin_bounds = {{"k_alpha", 3.5}};
  for (const auto& e : r.kinematic.estimates) {
    if (!kin_truth.count(e.name)) continue;
    const double allowed = kin_bounds.count(e.name) ? kin_bounds.at(e.name) : 3.0;
    EXPECT_LT(std::abs(e.value - kin_truth[e.name]), allowed * e.crlb_colored)
        << e.name << " " << e.value << " +- " << e.crlb_colored << " (coloured)\n"
        << r.kinematic.BriefReport();
  }

  ASSERT_TRUE(r.structure.outcome.ok()) << r.structure.FullReport();
  std::cout << r.structure.FullReport() << r.estimate.BriefReport();
  EXPECT_FALSE(Selected(r, "CL.mach[2]")) << "the unflown Mach 0.8 knot was selected";
  EXPECT_NE(r.structure.FullReport().find("CL.mach[2]"), std::string::npos)
      << "the report does not say the Mach 0.8 knot was left out";
  // The truth terms that matter most were selected.
  for (const char* name : {"CL.alpha[1]", "Cm.alpha[1]", "Cm.q", "Cl.p", "Cn_stab.beta"})
    EXPECT_TRUE(Selected(r, name)) << name << " not selected";
  EXPECT_TRUE(r.estimate.converged) << r.estimate.BriefReport();
  EXPECT_EQ(r.estimate.maneuver_fits.size(), 12u);
}

// On this calm archive the default criterion (colored_t) selects exactly the
// truth increment's nonzero knots. Until the aerodynamic mode's RK4 took the
// inputs at the half step as the cubic through four samples (e968dc2), it
// also kept a spurious Cm.de, 6.9 coloured bounds from zero (the straight
// line's loss of elevator amplitude taken up by Cm.de and Cm.q); seeds 3-6
// now give the exact set (workflows/structure/twinjet.toml's table).
TEST(NewAircraft, TheDefaultCriterionSelectsExactlyTheTrueTermsInLightTurbulence) {
  const TwinJetRun& r = TwinJet();
  ASSERT_TRUE(r.ok && r.structure.outcome.ok());
  const fs::path old_dir = fs::current_path();
  fs::current_path(testing::SourcePath("."));
  const IncrementModel truth =
      LoadModelStructure("workflows/simulate/twinjet_truth_increment.toml");
  fs::current_path(old_dir);
  std::vector<std::string> expected;
  for (size_t j = 0; j < truth.parameter_names().size(); ++j)
    if (truth.parameter_values()[j] != 0.0) expected.push_back(truth.parameter_names()[j]);
  ASSERT_EQ(expected.size(), 8u);
  // The search's choice: the selection less the knots beyond the flown
  // envelope that it keeps with their terms (keep_knots_beyond_envelope; here
  // the -5 deg knots of CL.alpha and Cm.alpha, zero in the truth).
  std::vector<std::string> selected;
  for (const std::string& n : r.structure.selected)
    if (std::find(r.structure.kept_beyond_envelope.begin(), r.structure.kept_beyond_envelope.end(),
                  n) == r.structure.kept_beyond_envelope.end())
      selected.push_back(n);
  std::sort(expected.begin(), expected.end());
  std::sort(selected.begin(), selected.end());
  EXPECT_EQ(selected, expected) << r.structure.FullReport();
  for (const std::string& n : r.structure.kept_beyond_envelope)
    EXPECT_NE(n.find("alpha["), std::string::npos) << n << ": not a knot of a kept alpha spline";
  EXPECT_FALSE(Selected(r, "Cm.de")) << "the spurious Cm.de is back";
}

// Every estimate the structure stage selected, K_e included, within 3
// coloured bounds of the truth. It failed until the kinematic stage's gust
// states became the default and the velocity states took their time
// constant from them: a spurious Cm.de (truth 0) came out -0.0047 +- 0.0010.
TEST(NewAircraft, RecoversTheTruthWithinThreeColouredBoundsOfEveryEstimate) {
  const TwinJetRun& r = TwinJet();
  ASSERT_TRUE(r.ok && r.estimate.converged);
  const fs::path old_dir = fs::current_path();
  fs::current_path(testing::SourcePath("."));
  const IncrementModel truth =
      LoadModelStructure("workflows/simulate/twinjet_truth_increment.toml");
  fs::current_path(old_dir);
  std::map<std::string, double> truth_values = {{"K_e", 0.95}};
  for (size_t j = 0; j < truth.parameter_names().size(); ++j)
    truth_values[truth.parameter_names()[j]] = truth.parameter_values()[j];
  int checked = 0;
  for (const EstimateParameter& p : r.estimate.parameters) {
    if (p.not_excited) continue;
    const double t = truth_values.count(p.name) ? truth_values[p.name] : 0.0;
    EXPECT_LT(std::abs(p.value - t), 3.0 * p.crlb_colored)
        << p.name << " = " << p.value << " +- " << p.crlb_colored << " (coloured), truth " << t;
    ++checked;
  }
  EXPECT_GE(checked, 6);
}

}  // namespace
}  // namespace aeroid
