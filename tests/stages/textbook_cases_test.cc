// Conformance with the textbook output-error cases, run as the shipped
// workflows run them (the configs are read from workflows/estimate/):
//   - Jategaonkar, "Flight Vehicle System Identification", 2nd ed., test
//     case 4: FVSysID's ml_oem2 on the HFB-320 record (mDefCase04: start
//     values, x0 fixed, RK4, 5 Gauss-Newton iterations, diagonal R
//     estimated) gives the estimates and standard deviations below;
//   - SIDPAC's Twin Otter demonstration (Morelli, totter_demo.m): checked on
//     what can be checked independently (the same optimum from two starts,
//     the ML noise equal to the residuals', an output-error fit far better
//     than the equation-error start).
// Both read ../shared and skip, saying so, when it is absent.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <span>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/QR>

#include "core/numeric_diff.h"
#include "core/progress.h"
#include "estimation/aero_problem.h"
#include "estimation/increment_binding.h"
#include "io/maneuver_artifact.h"
#include "io/manifest.h"
#include "io/options_toml.h"
#include "model/aircraft_config.h"
#include "model/model_structure.h"
#include "stages/estimate.h"
#include "stages/ingest.h"
#include "stages/validate.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

struct Workflow {
  EstimateOptions options;
  Aircraft aircraft;
};

// The shipped estimate config, its paths made absolute, maneuvers given.
Workflow ReadWorkflow(const std::string& name, const std::vector<std::string>& maneuvers,
                      const std::string& output) {
  const std::string config = testing::SourcePath("workflows/estimate/" + name);
  const toml::table t = ParseTomlFile(config);
  Workflow w;
  ReadOptionsToml(*t["estimate"].as_table(), config, &w.options);
  w.options.structure = testing::SourcePath(w.options.structure);
  w.options.maneuvers = maneuvers;
  w.options.output = output;
  w.aircraft = LoadAircraftConfig(testing::SourcePath(*t["aircraft"].value<std::string>()));
  return w;
}

std::map<std::string, EstimateParameter> ByName(const EstimateSummary& s) {
  std::map<std::string, EstimateParameter> p;
  for (const EstimateParameter& e : s.parameters) p[e.name] = e;
  return p;
}

// FVSysID ml_oem2, test case 4 (iteration 5): estimates and standard
// deviations, in the order of mDefCase04's param vector. They need RK4 with
// the inputs interpolated linearly between samples (FVSysID's ruku4: u(k),
// the mean of u(k) and u(k+1), u(k+1)).
struct BookValue {
  const char* name;
  double value, std_dev;
};
constexpr BookValue kTestCase4Rk4[] = {
    {"CD.CD0", 0.117758, 0.00323},     {"CD.CDV", -0.0517459, 0.0028},
    {"CD.CDalpha", 0.234846, 0.00639}, {"CL.CL0", -0.20471, 0.0196},
    {"CL.CLV", 0.363549, 0.0173},      {"CL.CLalpha", 3.21232, 0.0394},
    {"Cm.Cm0", 0.134413, 0.00512},     {"Cm.CmV", -0.0139044, 0.00473},
    {"Cm.Cmalpha", -1.00241, 0.00867}, {"Cm.Cmq", -27.057, 0.681},
    {"Cm.Cmde", -1.43707, 0.0174}};

// The same case with Heun's prediction (inputs of the next sample at the
// end of the step): the book's equations restated independently (tools/hfb320_output_error_reference.py:
// plain Python, FVSysID's xdot/obs of test case 4, the same Gauss-Newton
// with diagonal R re-estimated each iteration, converged) give these. The
// integration scheme alone moves Cmalpha by 1.3 and Cmq by 1.0 standard
// deviations from the RK4 figures (and RK4 with the inputs held over the
// step by 8 and 3.5), so the test holds each scheme to its own reference.
constexpr BookValue kTestCase4Heun[] = {
    {"CD.CD0", 0.11764164, 0.0032207},      {"CD.CDV", -0.051715678, 0.0027952},
    {"CD.CDalpha", 0.23568539, 0.0063656},  {"CL.CL0", -0.20385637, 0.019627},
    {"CL.CLV", 0.36299871, 0.017256},       {"CL.CLalpha", 3.2096054, 0.039394},
    {"Cm.Cm0", 0.13472611, 0.0050629},      {"Cm.CmV", -0.015245778, 0.0046787},
    {"Cm.Cmalpha", -0.99124122, 0.0084752}, {"Cm.Cmq", -26.36223, 0.66941},
    {"Cm.Cmde", -1.4180276, 0.017191}};

// The record ingested as the shipped configs do, into `dir`/maneuvers.
void IngestHfb320(const std::string& record, const std::string& dir) {
  ProgressSink old = SetProgressSink({});
  const Manifest shipped =
      ReadManifest(testing::SourcePath("workflows/estimate/hfb320_manifest.toml"));
  ASSERT_EQ(shipped.entries.size(), 1u);
  std::ofstream(dir + "/manifest.toml")
      << "[[maneuver]]\nfile = \"" << record << "\"\naltitude = " << *shipped.entries[0].altitude
      << "\n";
  IngestOptions ingest;
  ingest.inputs = {record};
  ingest.channel_map = testing::SourcePath("workflows/channel_maps/hfb320.toml");
  ingest.manifest = dir + "/manifest.toml";
  ingest.output = dir + "/maneuvers";
  ingest.num_threads = 1;
  ASSERT_EQ(RunIngest(ingest).maneuvers, 1);
  SetProgressSink(old);
}

TEST(TextbookCases, Hfb320ProblemJacobianMatchesCentralDifferences) {
  AEROID_REQUIRE_SHARED_FILE(record, "data/flight/hfb320/hfb320_1_10.asc");
  const std::string dir = testing::ScratchDir();
  IngestHfb320(record, dir);
  Workflow w = ReadWorkflow("hfb320_output_error.toml", {dir + "/maneuvers/hfb320_1_10.h5"}, "");
  IncrementModel model = LoadModelStructure(w.options.structure);
  Aircraft ac = WithIncrement(w.aircraft, model, model.parameter_values());
  ac.increment = BoundModel{};
  AeroProblemConfig config;
  config.outputs = w.options.outputs;
  config.prediction = w.options.prediction;
  config.estimate_engine_scale = false;
  for (size_t i = 0; i < w.options.initial_channels.size(); ++i)
    config.initial_outputs.emplace_back(w.options.initial_channels[i], w.options.initial_values[i]);
  std::vector<Maneuver> ms = {ReadManeuverArtifact(w.options.maneuvers[0])};
  std::vector<FilterData> data = {
      MakeFilterData(ms[0], ac, config, ChannelWeights(ms, config, {}))};
  AeroProblem problem(ac, model, std::move(data), config);
  problem.SetTau(std::numeric_limits<double>::infinity());
  const MultiManeuverEstimate e = problem.InitialEstimate();
  ManeuverResiduals r;
  ASSERT_TRUE(problem.Evaluate(0, e.global, e.local[0], true, &r));
  const Eigen::MatrixXd numeric = CentralDifferenceJacobian(
      [&](const Eigen::VectorXd& g) {
        ManeuverResiduals rr;
        EXPECT_TRUE(problem.Evaluate(0, g, e.local[0], false, &rr));
        return Eigen::VectorXd(rr.residuals);
      },
      e.global);
  EXPECT_LT(MaxRelativeError(r.jac_global, numeric), 1e-5);
}

TEST(TextbookCases, Hfb320OutputErrorMatchesFvsysidTestCase4) {
  AEROID_REQUIRE_SHARED_FILE(record, "data/flight/hfb320/hfb320_1_10.asc");
  ProgressSink old = SetProgressSink({});
  const std::string dir = testing::ScratchDir();
  IngestHfb320(record, dir);
  // The shipped workflow (RK4) against FVSysID's figures, and the same run
  // with Heun's prediction against the Python restatement with Heun.
  for (const char* prediction : {"workflow", "heun"}) {
    Workflow w = ReadWorkflow("hfb320_output_error.toml", {dir + "/maneuvers/hfb320_1_10.h5"},
                              dir + "/model.h5");
    if (std::string(prediction) == "heun") w.options.prediction = "heun";
    const bool rk4 = w.options.prediction == "rk4";
    ASSERT_TRUE(rk4 || w.options.prediction == "heun") << w.options.prediction;
    const EstimateSummary s = RunEstimate(w.options, w.aircraft);
    const std::string report = w.options.prediction + ":\n" + s.BriefReport();
    EXPECT_TRUE(s.converged) << report;
    ASSERT_EQ(s.cases.size(), 1u) << report;
    EXPECT_TRUE(std::isinf(s.cases[0].tau_s));
    for (const EstimateWeight& wt : s.weights) EXPECT_EQ(wt.source, "ml") << wt.channel;
    const std::map<std::string, EstimateParameter> p = ByName(s);
    ASSERT_EQ(p.size(), 11u) << report;
    for (const BookValue& b : rk4 ? std::span<const BookValue>(kTestCase4Rk4)
                                  : std::span<const BookValue>(kTestCase4Heun)) {
      const EstimateParameter& e = p.at(b.name);
      EXPECT_NEAR(e.value, b.value, 0.1 * b.std_dev) << b.name << "\n" << report;
      // The white bound at the ML R is the ML Cramer-Rao bound times
      // sqrt(N / (N - p)) = 1.0013; the book prints 3 digits.
      EXPECT_NEAR(e.crlb_white / b.std_dev, 1.0, rk4 ? 0.02 : 0.01) << b.name << "\n" << report;
    }
    // The ML noise covariance is the residuals' own at the estimate.
    for (const EstimateWeight& wt : s.weights)
      for (const ChannelFit& f : s.cases[0].fit)
        if (f.channel == wt.channel) EXPECT_NEAR(wt.rms, f.rms, 1e-3 * f.rms) << f.channel;
  }
  SetProgressSink(old);
}

TEST(TextbookCases, ValidationOfTheTextbookModelSimulatesTheFitTheEstimationMade) {
  // The validation stage reads how the model was estimated from its artifact
  // and must pose the same problem: the book's x0 held (the lateral states at
  // 0, which this longitudinal model has no moments to hold), the fixed
  // density, RK4 with linear inputs, the qdot output. It took only the
  // outputs, prediction and clamped states once and the identified model
  // then diverged in validation.
  AEROID_REQUIRE_SHARED_FILE(record, "data/flight/hfb320/hfb320_1_10.asc");
  ProgressSink old = SetProgressSink({});
  const std::string dir = testing::ScratchDir();
  IngestHfb320(record, dir);
  Workflow w = ReadWorkflow("hfb320_output_error.toml", {dir + "/maneuvers/hfb320_1_10.h5"},
                            dir + "/model.h5");
  const EstimateSummary s = RunEstimate(w.options, w.aircraft);
  ASSERT_TRUE(s.converged) << s.BriefReport();
  ASSERT_EQ(s.maneuver_fits.size(), 1u);
  const ManeuverOutputFit& fit = s.maneuver_fits[0];
  ValidateOptions v;
  v.maneuvers = w.options.maneuvers;
  v.model = w.options.output;
  v.num_threads = 1;
  const ValidateSummary vs = RunValidate(v, w.aircraft);
  SetProgressSink(old);
  ASSERT_EQ(vs.maneuvers.size(), 1u) << vs.BriefReport();
  const ModelRun& run = vs.maneuvers[0].runs.at(1);
  ASSERT_FALSE(run.diverged) << vs.BriefReport();
  ASSERT_EQ(fit.channels.size(), 7u);
  for (size_t c = 0; c < fit.channels.size(); ++c) {
    const auto at = std::find(vs.channels.begin(), vs.channels.end(), fit.channels[c]);
    ASSERT_NE(at, vs.channels.end()) << fit.channels[c];
    EXPECT_NEAR(run.channels[at - vs.channels.begin()].rms, fit.rms[c], 1e-9 * fit.rms[c])
        << fit.channels[c] << "\n" << vs.BriefReport();
  }
}

// SIDPAC's Twin Otter demonstration (totter_demo.m, maneuver
// totter_lon_020213f1_018): input elevator, outputs alpha, q, az; CZ =
// CZ0 + CZalpha alpha + CZde de, Cm = Cm0 + Cmalpha alpha + Cmq qhat +
// Cmde de; output error with the noise covariance estimated (oe.m); the
// states other than alpha and q from their measurements (nldyn_psel.m's
// ims; aeroid clamps u, v, p, r, phi, theta, psi and integrates w, q).
// SIDPAC prints no figures to hold aeroid to, so this checks what holds
// independently of both programs.
TEST(TextbookCases, TwinOtterOutputErrorReachesOneOptimumThatTheDataConfirm) {
  AEROID_REQUIRE_SHARED_FILE(record, "data/flight/sidpac/totter_lon_020213f1_018.mat");
  ProgressSink old = SetProgressSink({});
  const std::string dir = testing::ScratchDir();
  const toml::table ingest_config =
      ParseTomlFile(testing::SourcePath("workflows/estimate/totter_ingest.toml"));
  IngestOptions ingest;
  ReadOptionsToml(*ingest_config["ingest"].as_table(), "totter_ingest.toml", &ingest);
  ingest.inputs = {record};
  ingest.channel_map = testing::SourcePath(ingest.channel_map);
  ingest.output = dir + "/maneuvers";
  ingest.num_threads = 1;
  ASSERT_EQ(RunIngest(ingest).maneuvers, 1);
  const std::string artifact = dir + "/maneuvers/totter_lon_020213f1_018.h5";
  Workflow w = ReadWorkflow("totter_output_error.toml", {artifact}, dir + "/model.h5");
  const EstimateSummary s = RunEstimate(w.options, w.aircraft);
  const std::string report = s.BriefReport();
  EXPECT_TRUE(s.converged) << report;
  ASSERT_EQ(s.cases.size(), 2u) << report;
  EXPECT_EQ(s.output_error_diverged_identified, 0) << report;
  const std::map<std::string, EstimateParameter> p = ByName(s);
  ASSERT_EQ(p.size(), 7u) << report;

  // 1. The same optimum from another start: output error alone, from every
  //    estimate moved by 30 % (no equation-error case first).
  Workflow again = ReadWorkflow("totter_output_error.toml", {artifact}, dir + "/again.h5");
  {
    std::string text = testing::ReadFileOrEmpty(again.options.structure);
    for (const auto& [name, e] : p) {
      const std::string term = name.substr(name.find('.') + 1);
      const std::string key = "name = \"" + term + "\"\n";
      const size_t at = text.find(key);
      ASSERT_NE(at, std::string::npos) << term;
      text.insert(at + key.size(), "initial = [" + std::to_string(1.3 * e.value) + "]\n");
    }
    again.options.structure = dir + "/moved_start.toml";
    std::ofstream(again.options.structure) << text;
  }
  again.options.taus_s = {std::numeric_limits<double>::infinity()};
  const EstimateSummary s2 = RunEstimate(again.options, again.aircraft);
  SetProgressSink(old);
  EXPECT_TRUE(s2.converged) << s2.BriefReport();
  for (const EstimateParameter& e : s2.parameters)
    EXPECT_NEAR(e.value, p.at(e.name).value, 0.05 * p.at(e.name).crlb_white) << e.name << "\n"
                                                                            << s2.BriefReport();

  // 2. The ML noise is the residuals' own.
  for (const EstimateWeight& wt : s.weights)
    for (const ChannelFit& f : s.cases.back().fit)
      if (f.channel == wt.channel) EXPECT_NEAR(wt.rms, f.rms, 1e-3 * f.rms) << f.channel;

  // 3. The data confirm it without either program's dynamics: equation
  //    error on the measured coefficients (SIDPAC's first step, compfc/compmc:
  //    CZ = m az / (qbar S), Cm from the measured qdot with the inertia
  //    coupling), by linear least squares. SIDPAC's demo finds the two "in
  //    statistical agreement"; the residuals are coloured, so the output-
  //    error bounds here are white ones, far too small to judge by: the
  //    test asks for agreement within 5 % on the well-excited derivatives
  //    (measured 2026-12-16: 0.6 % on CZalpha, 2.3 % on Cmalpha, 0.7 % on Cmde).
  const Maneuver m = ReadManeuverArtifact(artifact);
  const int n = m.num_samples();
  const Aircraft& ac = w.aircraft;
  const double sw = ac.geometry.wing_area_m2, c = ac.geometry.chord_m;
  const Eigen::Matrix3d inertia = ac.mass.inertia_body;
  Eigen::MatrixXd xz(n, 3), xm(n, 4);
  Eigen::VectorXd cz(n), cm(n);
  for (int i = 0; i < n; ++i) {
    const double v = m.at("airspeed")[i], rho = m.at("density")[i];
    const double qbar = 0.5 * rho * v * v;
    const Eigen::Vector3d w3(m.at("p")[i], m.at("q")[i], m.at("r")[i]);
    const Eigen::Vector3d wdot(m.at("pdot")[i], m.at("qdot")[i], m.at("rdot")[i]);
    const Eigen::Vector3d moment = inertia * wdot + w3.cross(inertia * w3);
    cz[i] = ac.mass.mass_kg * m.at("az")[i] / (qbar * sw);
    cm[i] = moment.y() / (qbar * sw * c);
    const double alpha = m.at("alpha")[i], de = m.at("delta_e")[i];
    xz.row(i) << 1.0, alpha, de;
    xm.row(i) << 1.0, alpha, m.at("q")[i] * c / (2.0 * v), de;
  }
  const Eigen::VectorXd pz = xz.colPivHouseholderQr().solve(cz);
  const Eigen::VectorXd pm = xm.colPivHouseholderQr().solve(cm);
  auto agree = [&](const char* name, double ee) {
    const double oe = p.at(name).value;
    EXPECT_NEAR(oe / ee, 1.0, 0.05)
        << name << ": output error " << oe << ", equation error " << ee << "\n"
        << report;
  };
  agree("CZ.CZalpha", pz[1]);
  agree("Cm.Cmalpha", pm[1]);
  agree("Cm.Cmde", pm[3]);
  // 4. Output error fits far better than no model, and the fit's residuals
  //    are small against the motion (alpha, q: under a tenth of their range).
  for (const ChannelFit& f : s.cases.back().fit) {
    const Eigen::VectorXd& y = m.at(f.channel);
    EXPECT_LT(f.rms, 0.1 * (y.maxCoeff() - y.minCoeff())) << f.channel << "\n" << report;
  }
  EXPECT_LT(s.output_error_cost_identified, 1e-3 * s.output_error_cost_apriori);
}

TEST(TextbookOptions, RejectBadWeightSourcesAndStartValuesWithAMessage) {
  EstimateOptions o;
  o.structure = "s.toml";
  std::string error;
  ASSERT_TRUE(o.IsValid(&error)) << error;
  o.weights = "mle";
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("weights"), std::string::npos) << error;
  o.weights = "ml";
  o.initial_channels = {"airspeed", "alpha"};
  o.initial_values = {106.0};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("initial_values"), std::string::npos) << error;
  o.initial_channels = {"qdot"};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("qdot"), std::string::npos) << error;
  o.initial_channels = {"alpha"};
  o.initial_values = {std::numeric_limits<double>::quiet_NaN()};
  EXPECT_FALSE(o.IsValid(&error));
  o.initial_values = {0.1};
  EXPECT_TRUE(o.IsValid(&error)) << error;
}

}  // namespace
}  // namespace aeroid
