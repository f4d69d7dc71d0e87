// The estimate stage on a small synthetic archive: it writes a model
// artifact that conforms to schemas/model.schema.toml and reads back, holds
// knots the maneuvers never reach, and reports an a priori model that
// diverges as such. On the real HFB-320 record (skipped when the shared data
// are absent) it converges from an all-zero start through the shipped
// workflow config.
#include "stages/estimate.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "core/error.h"
#include "estimation/aero_test_case.h"
#include "estimation/calibration.h"
#include "estimation/model_artifact.h"
#include "io/maneuver_artifact.h"
#include "io/manifest.h"
#include "io/options_toml.h"
#include "io/schema_check.h"
#include "model/aircraft_config.h"
#include "stages/ingest.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

// The synthetic case's structure written to `dir`, the initial states
// free, two threads.
EstimateOptions SyntheticCaseOptions(const std::string& dir) {
  const std::string structure = dir + "/structure.toml";
  std::ofstream(structure) << testing_aero::kStructureToml;
  EstimateOptions options;
  options.structure = structure;
  options.initial_states = {"u", "w", "q", "theta"};
  options.num_threads = 2;
  return options;
}

TEST(Estimate, WritesAModelArtifactThatFollowsItsSchemaAndReadsBack) {
  const std::string dir = testing::ScratchDir();
  EstimateOptions options = SyntheticCaseOptions(dir);
  options.output = dir + "/model.h5";
  options.taus_s = {0.05, 0.2};
  options.output_biases = {"alpha"};
  std::string error;
  ASSERT_TRUE(options.IsValid(&error)) << error;
  std::vector<Maneuver> archive =
      testing_aero::SyntheticArchive(2, 10.0);
  const EstimateSummary s =
      RunEstimateOnManeuvers(options, testing_aero::Baseline(), std::move(archive));
  EXPECT_EQ(s.maneuvers, 2);
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_LT(s.output_error_cost_identified, 0.2 * s.output_error_cost_apriori);
  EXPECT_NE(s.BriefReport().find("K_e"), std::string::npos);

  EXPECT_TRUE(
      CheckArtifactAgainstSchema(options.output, testing::SourcePath("schemas/model.schema.toml"))
          .empty());
  const ModelArtifact a = ReadModelArtifact(options.output);
  ASSERT_EQ(a.schedule.size(), 2u);
  EXPECT_EQ(a.estimate_names.size(), s.parameters.size());
  EXPECT_EQ(a.local_values.rows(), 2);
  EXPECT_EQ(a.local_values.cols(), 5);
  const IncrementModel back = LoadModelStructureString(a.structure_toml, a.path);
  for (int j = 0; j < back.parameter_count(); ++j)
    EXPECT_DOUBLE_EQ(back.parameter_values()[j], a.parameter_values[j]);
  EXPECT_NEAR(a.engine_scale, s.parameters.back().value, 0.0);
  // Each estimate's move between the two cases, in coloured bounds, in the
  // summary; the tau-sensitive ones (more than one bound) in the artifact.
  EXPECT_NE(s.BriefReport().find("tau move = change from the tau = 0.05 s case to the tau = 0.2 s "
                                 "case"),
            std::string::npos)
      << s.BriefReport();
  // The move is the last case's own values' (before the noise bias is
  // removed from them).
  std::vector<int> sensitive;
  for (size_t j = 0; j < s.parameters.size(); ++j) {
    const double move = std::abs(a.schedule[1].values[j] - a.schedule[0].values[j]) /
                        a.crlb_colored[j];
    EXPECT_NEAR(s.parameters[j].tau_shift, move, 1e-12 * (1.0 + move)) << a.estimate_names[j];
    if (move > 1.0) sensitive.push_back(static_cast<int>(j));
  }
  EXPECT_EQ(a.tau_sensitive, sensitive);
  // The noise bias (four antithetic pairs by default) is removed from the
  // last case's values, stored, and shown in bounds.
  EXPECT_EQ(a.noise_bias_pairs, EstimateOptions{}.noise_bias_pairs);
  ASSERT_EQ(a.noise_bias.size(), a.estimate_values.size());
  EXPECT_GT(a.noise_bias.cwiseAbs().maxCoeff(), 0.0);
  for (size_t j = 0; j + 1 < s.parameters.size(); ++j) {  // K_e last, clamped at 1 maybe
    EXPECT_NEAR(a.estimate_values[j], a.schedule[1].values[j] - a.noise_bias[j],
                1e-14 * (1.0 + std::abs(a.estimate_values[j])))
        << a.estimate_names[j];
    EXPECT_EQ(s.parameters[j].noise_bias, a.noise_bias[j]);
  }
  EXPECT_NE(s.BriefReport().find("noise bias removed"), std::string::npos) << s.BriefReport();
  EXPECT_NE(s.BriefReport().find("noise bias\n"), std::string::npos);  // the column

  // Without pairs the estimates are the last case's values.
  options.noise_bias_pairs = 0;
  options.output = dir + "/model0.h5";
  const EstimateSummary s0 = RunEstimateOnManeuvers(options, testing_aero::Baseline(),
                                                    testing_aero::SyntheticArchive(2, 10.0));
  const ModelArtifact a0 = ReadModelArtifact(options.output);
  EXPECT_EQ(a0.noise_bias_pairs, 0);
  EXPECT_EQ(a0.noise_bias.cwiseAbs().maxCoeff(), 0.0);
  for (Eigen::Index j = 0; j < a0.estimate_values.size(); ++j)
    EXPECT_EQ(a0.estimate_values[j], a0.schedule[1].values[j]) << a0.estimate_names[j];
  EXPECT_EQ(s0.BriefReport().find("noise bias"), std::string::npos);
}

TEST(Estimate, RemovesNoNoiseBiasAfterAnOutputErrorCaseOrInTurbulence) {
  EstimateOptions options = SyntheticCaseOptions(testing::ScratchDir());
  options.taus_s = {0.05, std::numeric_limits<double>::infinity()};
  const EstimateSummary s = RunEstimateOnManeuvers(options, testing_aero::Baseline(),
                                                   testing_aero::SyntheticArchive(2, 10.0));
  EXPECT_NE(s.BriefReport().find("noise bias not removed: output error"), std::string::npos)
      << s.BriefReport();
  for (const EstimateParameter& p : s.parameters) EXPECT_EQ(p.noise_bias, 0.0) << p.name;

  // The velocity states following the gusts (their tau below the case's).
  options.taus_s = {0.05, 0.2};
  options.velocity_tau_s = 0.05;
  const EstimateSummary t = RunEstimateOnManeuvers(options, testing_aero::Baseline(),
                                                   testing_aero::SyntheticArchive(2, 10.0));
  EXPECT_NE(t.BriefReport().find("noise bias not removed: turbulence"), std::string::npos)
      << t.BriefReport();
  for (const EstimateParameter& p : t.parameters) EXPECT_EQ(p.noise_bias, 0.0) << p.name;
}

TEST(Estimate, RejectsANoiseBiasPairCountOutsideZeroToAHundred) {
  EstimateOptions options;
  options.structure = "x.toml";
  std::string error;
  for (int bad : {-1, 101}) {
    options.noise_bias_pairs = bad;
    EXPECT_FALSE(options.IsValid(&error)) << bad;
    EXPECT_NE(error.find("noise_bias_pairs"), std::string::npos) << error;
  }
  options.noise_bias_pairs = 0;
  EXPECT_TRUE(options.IsValid(&error)) << error;
}

TEST(Estimate, RejectsANonPositiveTauAndAnUnknownChannel) {
  EstimateOptions options;
  options.structure = "x.toml";
  std::string error;
  options.taus_s = {0.05, -1.0};
  EXPECT_FALSE(options.IsValid(&error));
  options.taus_s = {0.05};
  options.outputs = {"alpha", "nz"};
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("nz"), std::string::npos);
}

TEST(Estimate, ReadsTheMlToleranceAndRejectsOneOutsideZeroToOne) {
  EstimateOptions options;
  options.structure = "x.toml";
  EXPECT_EQ(options.ml_tolerance, 1e-7);  // the default of every workflow that does not set it
  ReadOptionsToml(toml::parse("ml_tolerance = 1e-4\n"), "test.toml", &options);
  EXPECT_EQ(options.ml_tolerance, 1e-4);
  std::string error;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  for (double bad : {0.0, 1.0, -1e-4, std::numeric_limits<double>::quiet_NaN()}) {
    options.ml_tolerance = bad;
    EXPECT_FALSE(options.IsValid(&error)) << bad;
    EXPECT_NE(error.find("ml_tolerance"), std::string::npos) << error;
  }
}

TEST(AircraftConfig, ReadsTheHfb320WithANullBaselineAndAMeasuredThrust) {
  const Aircraft ac = LoadAircraftConfig(testing::SourcePath("workflows/aircraft/hfb320.toml"));
  EXPECT_EQ(ac.mass.mass_kg, 7472.0);
  // The README's S/m and S cbar / Iy.
  EXPECT_NEAR(ac.geometry.wing_area_m2 / ac.mass.mass_kg, 4.0280e-3, 1e-9);
  EXPECT_NEAR(ac.geometry.wing_area_m2 * ac.geometry.chord_m / ac.mass.inertia_body(1, 1),
              8.0027e-4, 1e-9);
  ASSERT_TRUE(ac.baseline.bound());
  EXPECT_EQ(ac.baseline.model->num_inputs(), 0);
  double c[6] = {1, 1, 1, 1, 1, 1};
  ac.baseline.model->Evaluate(nullptr, c);
  for (double v : c) EXPECT_EQ(v, 0.0);
  EXPECT_EQ(ac.engine.kind, EngineModel::Kind::kMeasuredThrust);
  EXPECT_GE(ac.InputIndex("thrust"), 0);
  EXPECT_GE(ac.InputIndex("delta_e"), 0);
  // The README's pitch term FEIYLT = -7.0153e-6 1/(kg m): q_dot per newton.
  const Eigen::Vector3d m = ac.engine.thrust_point_rel_cg_m.cross(ac.engine.thrust_axis_body);
  EXPECT_NEAR(m[1] / ac.mass.inertia_body(1, 1), -7.0153e-6, 1e-10);

  const std::string dir = testing::ScratchDir();
  std::ofstream(dir + "/bad.toml") << "[geometry]\nwing_area_m2 = 30\nspan_m = 14\nchord_m = 1.2\n"
                                      "[mass]\nmass_kg = 7000\nixx_kg_m2 = 1\niyy_kg_m2 = 1\n"
                                      "izz_kg_m2 = 1\n[baseline]\nkind = \"none\"\n"
                                      "daveml = \"x.dml\"\n";
  try {
    LoadAircraftConfig(dir + "/bad.toml");
    ADD_FAILURE() << "a null baseline with a model file was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml:12"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("daveml"), std::string::npos) << e.what();
  }
}

// W_j: noise_rms where given, else the calibration's noise level, else the
// level the data show.
TEST(Estimate, WeighsChannelsByTheCalibrationsNoiseLevelsUnlessGiven) {
  const std::string dir = testing::ScratchDir();
  const std::string structure = dir + "/structure.toml";
  std::ofstream(structure) << testing_aero::kStructureToml;
  EstimateOptions options;
  options.structure = structure;
  options.taus_s = {0.05};
  options.max_iterations = 2;
  options.num_threads = 2;
  options.noise_channels = {"alpha"};
  options.noise_rms = {0.002};
  const std::vector<Maneuver> archive =
      testing_aero::SyntheticArchive(2, 6.0);
  for (const Maneuver& m : archive) {
    const std::string path = dir + "/" + m.info.id + ".h5";
    WriteManeuverArtifact(path, m, Provenance{"test", {}, {}});
    options.maneuvers.push_back(path);
  }
  Calibration cal;  // no instrument errors, only noise levels
  cal.output_noise = {0.37, 0.0011, 0.0012, 0.0013, 0.0014, 0.0, 0.9};  // psi: not estimated
  cal.input_noise = {0.031, 0.032, 0.033, 0.0007, 0.0008, 0.0009};
  options.calibration = dir + "/calibration.h5";
  WriteCalibrationArtifact(options.calibration, cal, Provenance{"test", {}, {}});
  const EstimateSummary s = RunEstimate(options, testing_aero::Baseline());
  std::map<std::string, EstimateWeight> w;
  for (const EstimateWeight& e : s.weights) w[e.channel] = e;
  ASSERT_EQ(w.size(), options.outputs.size());
  EXPECT_EQ(w["alpha"].rms, 0.002);
  EXPECT_EQ(w["alpha"].source, "given");
  EXPECT_EQ(w["airspeed"].rms, 0.37);
  EXPECT_EQ(w["airspeed"].source, "calibration");
  EXPECT_EQ(w["altitude"].rms, 0.9);
  // The kinematic mode's input levels are process-noise intensities, not
  // sensor noise: rates and accelerations keep their estimate from the data.
  EXPECT_EQ(w["q"].source, "data");
  EXPECT_NE(w["q"].rms, 0.0008);
  EXPECT_EQ(w["az"].source, "data");
  EXPECT_NE(w["az"].rms, 0.033);
  EXPECT_NE(w["psi"].source, "calibration");  // a zero level is not a weight
  EXPECT_GT(w["psi"].rms, 0.0);
  EXPECT_NE(s.BriefReport().find("airspeed 0.37 (calibration)"), std::string::npos)
      << s.BriefReport();
}

// The a priori output-error cost printed 0 on a run whose a priori model
// departed in every maneuver: the departed maneuvers were silently left out.
// After a turbulent calibration whose delays the stage cannot use, a delay
// it neither estimates nor ties is held at 0: the summary says which, and
// what a real one does.
TEST(Estimate, SaysWhichAirDataDelaysItHoldsAtZeroAfterATurbulentCalibration) {
  const std::string dir = testing::ScratchDir();
  const std::string structure = dir + "/structure.toml";
  std::ofstream(structure) << testing_aero::kStructureToml;
  EstimateOptions options;
  options.structure = structure;
  options.taus_s = {0.05};
  options.max_iterations = 1;
  options.num_threads = 2;
  for (const Maneuver& m : testing_aero::SyntheticArchive(1, 6.0)) {
    const std::string path = dir + "/" + m.info.id + ".h5";
    WriteManeuverArtifact(path, m, Provenance{"test", {}, {}});
    options.maneuvers.push_back(path);
  }
  Calibration cal;  // turbulent, its delays estimated: late, not used
  cal.gust_rms = {0.8, 0.8, 0.8};
  cal.gust_scale_length = 533.4;
  for (const char* name : {"tau_V", "tau_alpha", "tau_beta"}) {
    cal.free[FindKinematicGlobal(name)] = 1;
    cal.value[FindKinematicGlobal(name)] = 0.06;
  }
  options.calibration = dir + "/calibration.h5";
  WriteCalibrationArtifact(options.calibration, cal, Provenance{"test", {}, {}});
  ASSERT_FALSE(AirDataDelaysTrusted(ReadCalibrationArtifact(options.calibration)));
  options.instrument_delays = {"alpha", "beta"};
  const std::string apart = RunEstimate(options, testing_aero::Baseline()).BriefReport();
  EXPECT_NE(apart.find("HELD AT 0: the airspeed delay, which the data do not give here"),
            std::string::npos)
      << apart;
  options.instrument_delays = {"air_data"};
  const std::string tied = RunEstimate(options, testing_aero::Baseline()).BriefReport();
  EXPECT_EQ(tied.find("HELD AT 0"), std::string::npos) << tied;
  options.instrument_delays = {};
  const std::string none = RunEstimate(options, testing_aero::Baseline()).BriefReport();
  EXPECT_NE(none.find("HELD AT 0: the airspeed, alpha, beta delays"), std::string::npos) << none;

  // The second calibration holds a first model's delays: the airspeed's,
  // which that model held at 0 too, is still unknown; the vanes' are not.
  for (const char* name : {"tau_V", "tau_alpha", "tau_beta"}) {
    const int g = FindKinematicGlobal(name);
    cal.free[g] = 0;
    cal.from_model[g] = 1;
    cal.value[g] = std::string(name) == "tau_V" ? 0.0 : 0.04;
    cal.crlb_colored[g] = std::string(name) == "tau_V" ? 0.0 : 0.001;
  }
  cal.delays_model = dir + "/model_first.h5";
  WriteCalibrationArtifact(options.calibration, cal, Provenance{"test", {}, {}});
  options.instrument_delays = {"alpha", "beta"};
  const std::string second = RunEstimate(options, testing_aero::Baseline()).BriefReport();
  EXPECT_NE(second.find("held there at the aerodynamic mode's of model_first.h5"),
            std::string::npos)
      << second;
  EXPECT_NE(second.find("HELD AT 0: the airspeed delay,"), std::string::npos) << second;
  options.instrument_delays = {};
  const std::string held = RunEstimate(options, testing_aero::Baseline()).BriefReport();
  EXPECT_NE(held.find("HELD AT 0: the airspeed delay,"), std::string::npos) << held;

  // Delays given in the options are the ones used, and the summary says so
  // (it named the calibration's).
  options.air_data_delays_s = {0.04, 0.04, 0.04};
  const std::string given = RunEstimate(options, testing_aero::Baseline()).BriefReport();
  EXPECT_NE(given.find("given (air_data_delays_s): airspeed 0.04 s, alpha 0.04 s, beta 0.04 s, "
                       "held"),
            std::string::npos)
      << given;
  EXPECT_EQ(given.find("held there at the aerodynamic mode's"), std::string::npos) << given;
}

TEST(Estimate, ReportsAnAprioriModelThatDivergesInsteadOfACostOfZero) {
  const std::string dir = testing::ScratchDir();
  const std::string structure = dir + "/structure.toml";
  // Start with a strongly unstable pitch stiffness: output error departs.
  std::string text = testing_aero::kStructureToml;
  const std::string key = "name = \"Cmalpha\"\n";
  text.insert(text.find(key) + key.size(), "initial = [4.0]\n");
  std::ofstream(structure) << text;
  EstimateOptions options;
  options.structure = structure;
  options.taus_s = {0.05};
  options.num_threads = 2;
  std::vector<Maneuver> archive =
      testing_aero::SyntheticArchive(2, 10.0);
  const EstimateSummary s =
      RunEstimateOnManeuvers(options, testing_aero::Baseline(), std::move(archive));
  EXPECT_EQ(s.output_error_diverged_apriori, 2);
  EXPECT_EQ(s.output_error_diverged_identified, 0);
  EXPECT_GT(s.output_error_cost_identified, 0.0);
  EXPECT_NE(s.BriefReport().find("a priori diverged in all 2 maneuvers"), std::string::npos)
      << s.BriefReport();
}

// A knot at 30 deg, which the maneuvers never reach, of a term whose other
// knots they do excite: estimated as the spline's extrapolation and marked
// beyond the envelope (held at zero it bent the flown knots). A term the
// data never excite at all (a speed brake never deployed) is held at its
// start, and the summary says so.
TEST(Estimate, EstimatesAnUnreachedKnotOfAFlownSplineAndHoldsATermNeverExcited) {
  const std::string dir = testing::ScratchDir();
  const std::string structure = dir + "/structure.toml";
  std::string text = testing_aero::kStructureToml;
  const std::string knots = "values = [0, 5, 10]";
  text.replace(text.find(knots), knots.size(), "values = [0, 5, 10, 30]");
  text += "[[term]]\ncoefficient = \"CD\"\nname = \"dsb\"\nmultiplier = \"delta_sb\"\n";
  std::ofstream(structure) << text;
  EstimateOptions options;
  options.structure = structure;
  options.output = dir + "/model.h5";
  options.taus_s = {0.05};
  options.num_threads = 2;
  std::vector<Maneuver> archive =
      testing_aero::SyntheticArchive(2, 10.0);
  const EstimateSummary s =
      RunEstimateOnManeuvers(options, testing_aero::Baseline(), std::move(archive));
  int held = -1, unreached = -1;
  for (size_t j = 0; j < s.parameters.size(); ++j) {
    const EstimateParameter& p = s.parameters[j];
    if (p.name == "CD.dsb") {
      held = static_cast<int>(j);
      EXPECT_TRUE(p.not_excited);
      EXPECT_EQ(p.exciting_samples, 0);
      EXPECT_EQ(p.value, 0.0);  // its start value
      EXPECT_EQ(p.crlb_colored, 0.0);
      EXPECT_EQ(p.crlb_white, 0.0);
    } else if (p.name == "CL.alpha[3]") {
      unreached = static_cast<int>(j);
      EXPECT_FALSE(p.not_excited);
      EXPECT_EQ(p.exciting_samples, 0);
      EXPECT_TRUE(p.beyond_envelope);
      EXPECT_GT(p.crlb_colored, 0.0);
    } else {
      EXPECT_FALSE(p.not_excited) << p.name;
      EXPECT_GT(p.exciting_samples, 0) << p.name;
    }
  }
  ASSERT_GE(held, 0);
  ASSERT_GE(unreached, 0);
  const std::string report = s.BriefReport();
  EXPECT_NE(report.find("not excited by the data"), std::string::npos) << report;
  EXPECT_NE(report.find("beyond the flown envelope"), std::string::npos) << report;
  const ModelArtifact a = ReadModelArtifact(options.output);
  ASSERT_EQ(a.not_excited.size(), 1u);
  EXPECT_EQ(a.not_excited[0], held);
  EXPECT_NE(std::find(a.beyond_envelope.begin(), a.beyond_envelope.end(), unreached),
            a.beyond_envelope.end());
  EXPECT_EQ(a.exciting_samples.size(), s.parameters.size());
  EXPECT_EQ(a.exciting_samples[held], 0);
}

// The real HFB-320 record (Jategaonkar's test case 4) with the linear-
// derivative preset on a null baseline, run as the shipped workflow
// (workflows/estimate/hfb320.toml) does, from all derivatives 0.
TEST(EstimateRealData, ConvergesOnTheHfb320RecordFromAllZeroDerivatives) {
  AEROID_REQUIRE_SHARED_FILE(record, "data/flight/hfb320/hfb320_1_10.asc");
  const std::string dir = testing::ScratchDir();
  // The shipped manifest names the record relative to the checkout; name it
  // where this test finds it, with the manifest's nominal altitude.
  const Manifest shipped =
      ReadManifest(testing::SourcePath("workflows/estimate/hfb320_manifest.toml"));
  ASSERT_EQ(shipped.entries.size(), 1u);
  ASSERT_TRUE(shipped.entries[0].altitude.has_value());
  std::ofstream(dir + "/manifest.toml")
      << "[[maneuver]]\nfile = \"" << record << "\"\naltitude = " << *shipped.entries[0].altitude
      << "\n";
  IngestOptions ingest;
  ingest.inputs = {record};
  ingest.channel_map = testing::SourcePath("workflows/channel_maps/hfb320.toml");
  ingest.manifest = dir + "/manifest.toml";
  ingest.output = dir + "/maneuvers";
  ingest.num_threads = 2;
  ASSERT_EQ(RunIngest(ingest).maneuvers, 1);

  const std::string config = testing::SourcePath("workflows/estimate/hfb320.toml");
  const toml::table t = ParseTomlFile(config);
  EstimateOptions options;
  ReadOptionsToml(*t["estimate"].as_table(), config, &options);
  options.structure = testing::SourcePath(options.structure);
  options.maneuvers = {dir + "/maneuvers/hfb320_1_10.h5"};
  options.output = dir + "/model.h5";
  options.num_threads = 2;
  const Aircraft aircraft =
      LoadAircraftConfig(testing::SourcePath(*t["aircraft"].value<std::string>()));
  const EstimateSummary s = RunEstimate(options, aircraft);
  const std::string report = s.BriefReport();
  EXPECT_TRUE(s.converged) << report;
  EXPECT_EQ(s.maneuvers, 1);
  EXPECT_EQ(s.samples, 601);
  ASSERT_EQ(s.cases.size(), 4u);
  // A null model cannot fly: the a priori output error departs; the
  // identified one flies the whole record.
  EXPECT_EQ(s.output_error_diverged_apriori, 1) << report;
  EXPECT_EQ(s.output_error_diverged_identified, 0) << report;
  for (const EstimateCase& c : s.cases) {
    for (const ChannelFit& f : c.fit) {
      const bool angle = f.channel == "alpha" || f.channel == "theta" || f.channel == "q";
      const double limit = angle ? 0.005 : f.channel == "airspeed" ? 1.0 : 1e300;
      EXPECT_LT(f.rms, limit) << f.channel << "\n" << report;
    }
  }
  std::map<std::string, EstimateParameter> p;
  for (const EstimateParameter& e : s.parameters) {
    EXPECT_TRUE(std::isfinite(e.crlb_colored) && e.crlb_colored > 0.0) << e.name;
    EXPECT_FALSE(e.not_excited) << e.name;
    p[e.name] = e;
  }
  ASSERT_EQ(p.size(), 11u);
  // Signs and sizes of a conventional, statically stable jet (the book's
  // estimates: CLalpha about 4.3, Cmalpha -0.97, Cmq -35, Cmde -1.5), each
  // well determined.
  auto within = [&](const std::string& name, double lo, double hi) {
    const EstimateParameter& e = p.at(name);
    EXPECT_GT(e.value, lo) << name << "\n" << report;
    EXPECT_LT(e.value, hi) << name << "\n" << report;
    // The white bound is a tenth of the value; the coloured one, which sees
    // the slow model error in the residuals of one 30 s record (2-10 x the
    // white one here, as Morelli and Klein found on flight data), a half.
    EXPECT_LT(e.crlb_white, 0.1 * std::abs(e.value)) << name << "\n" << report;
    EXPECT_LT(e.crlb_colored, 0.5 * std::abs(e.value)) << name << "\n" << report;
    EXPECT_FALSE(e.flagged) << name;
  };
  within("CL.CLalpha", 3.0, 6.0);
  within("CD.CDalpha", 0.1, 0.8);
  within("Cm.Cmalpha", -1.5, -0.5);
  within("Cm.Cmq", -45.0, -15.0);
  within("Cm.Cmde", -2.0, -1.0);
  // Flagged exactly where the reported (coloured) bound exceeds the value.
  for (const EstimateParameter& e : s.parameters)
    EXPECT_EQ(e.flagged, e.crlb_colored > std::abs(e.value)) << e.name << "\n" << report;
  // Drag and lift at V0 and zero alpha (CD0 and CDV, CL0 and CLV are
  // strongly correlated; their sums are what the record determines).
  const double cd_v0 = p.at("CD.CD0").value + p.at("CD.CDV").value;
  EXPECT_GT(cd_v0, 0.0);
  EXPECT_LT(cd_v0, 0.1);
  const ModelArtifact a = ReadModelArtifact(options.output);
  EXPECT_EQ(a.estimate_names.size(), 11u);
  EXPECT_FALSE(a.engine_scale_estimated);
}

}  // namespace
}  // namespace aeroid
