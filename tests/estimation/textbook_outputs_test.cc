// What the textbook output-error cases need of the aerodynamic mode: the
// angular accelerations pdot, qdot, rdot as fitted outputs (model value the
// xdot of p, q, r; exact sensitivities, checked against central
// differences), initial states held at given values, and the
// maximum-likelihood noise covariance (estimation/ml_noise.h), checked by
// its defining properties on a synthetic archive with known noise.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/numeric_diff.h"
#include "estimation/aero_problem.h"
#include "estimation/aero_test_case.h"
#include "estimation/ml_noise.h"
#include "estimation/simple_filter.h"
#include "model/equations_of_motion.h"

namespace aeroid {
namespace {

using testing_aero::StructureWithZeros;

constexpr double kInf = std::numeric_limits<double>::infinity();

// One synthetic maneuver fitted on the outputs `outputs`; the angular
// accelerations are "measured" as the truth's xdot of p, q, r plus a ramp.
struct Case {
  Aircraft aircraft = testing_aero::Baseline();
  IncrementModel model = StructureWithZeros();
  FilterData data;
  FilterColumns columns;
  explicit Case(const std::vector<std::string>& outputs,
                std::vector<std::pair<std::string, double>> initial = {}) {
    // Sensors at the CG: the held outputs are then the filter's first state.
    std::vector<Maneuver> ms =
        testing_aero::SyntheticArchive(testing_aero::TruthModel(), 1, 3.0, [](toml::table* c) {
          for (const char* s : {"alpha_vane", "beta_vane", "airspeed_probe", "accelerometer"})
            testing::SetConfig(c, "sensors", s, toml::array{0.0, 0.0, 0.0});
        });
    Maneuver& m = ms[0];
    const int n = m.num_samples();
    for (const char* name : {"pdot", "qdot", "rdot"}) {
      Eigen::VectorXd v(n);
      for (int i = 0; i < n; ++i) v[i] = 0.01 * std::sin(0.7 * i) + 0.001 * i;
      m.channels[name] = v;
    }
    AeroProblemConfig config;
    config.outputs = outputs;
    config.initial_outputs = std::move(initial);
    data = MakeFilterData(m, aircraft, config, ChannelWeights(ms, config, {}));
    columns.increment_parameters = model.FreeParameters();
    columns.engine_scale = true;
    columns.initial_states = {kStateU, kStateW, kStateQ, kStateTheta};
    columns.output_biases = {AeroOutput::kQdot, AeroOutput::kPdot, AeroOutput::kAlpha,
                             AeroOutput::kAz, AeroOutput::kQ};
  }
  FilterValues Values(const Eigen::VectorXd& z, std::vector<double>* theta) const {
    const int ng = columns.num_global();
    theta->assign(z.data(), z.data() + model.parameter_count());
    return FilterValues{*theta, z[ng - 1], z.tail(columns.num_local()), {}};
  }
  Eigen::VectorXd Residuals(const FilterSettings& settings, const Eigen::VectorXd& z) const {
    std::vector<double> theta;
    ManeuverResiduals r;
    EXPECT_TRUE(
        RunSimpleFilter(aircraft, model, data, settings, columns, Values(z, &theta), false, &r));
    return r.residuals;
  }
};

Eigen::VectorXd TestPoint(const Case& c) {
  Eigen::VectorXd z(c.columns.num_global() + c.columns.num_local());
  z << 0.02, 0.04, 0.01, 0.004, 0.005, -0.1, -2.0, -0.05, 0.02, 0.9,  // globals
      0.3, -0.2, 0.001, 0.002,                                        // initial states
      0.003, -0.002, 0.001, 0.05, 0.0005;                             // biases
  return z;
}

void ExpectJacobianMatchesCentralDifferences(const Case& c, const FilterSettings& settings) {
  const Eigen::VectorXd z = TestPoint(c);
  std::vector<double> theta;
  ManeuverResiduals r;
  ASSERT_TRUE(RunSimpleFilter(c.aircraft, c.model, c.data, settings, c.columns, c.Values(z, &theta),
                              true, &r));
  Eigen::MatrixXd analytic(r.residuals.size(), r.jac_global.cols() + r.jac_local.cols());
  analytic << r.jac_global, r.jac_local;
  const Eigen::MatrixXd numeric = CentralDifferenceJacobian(
      [&](const Eigen::VectorXd& p) { return c.Residuals(settings, p); }, z);
  EXPECT_LT(MaxRelativeError(analytic, numeric), 2e-5);
  EXPECT_GT(analytic.cwiseAbs().maxCoeff(), 1.0);
}

const std::vector<std::string> kWithAccelerations = {"airspeed", "alpha", "q",    "theta", "ax",
                                                     "az",       "pdot",  "qdot", "rdot"};

TEST(AngularAccelerationOutputs, JacobianMatchesCentralDifferencesInOutputError) {
  ExpectJacobianMatchesCentralDifferences(Case(kWithAccelerations), FilterSettings());
}

TEST(AngularAccelerationOutputs, JacobianMatchesCentralDifferencesWithTheFilterUpdateAndHeun) {
  FilterSettings s = FilterSettings::Uniform(0.5);
  s.prediction = FilterPrediction::kHeun;
  ExpectJacobianMatchesCentralDifferences(Case(kWithAccelerations), s);
}

TEST(AngularAccelerationOutputs, JacobianMatchesCentralDifferencesWithRk4Prediction) {
  FilterSettings s;
  s.prediction = FilterPrediction::kRk4;
  ExpectJacobianMatchesCentralDifferences(Case(kWithAccelerations), s);
}

TEST(AngularAccelerationOutputs, ModelValueIsTheEquationsOfMotionsRateOfPQR) {
  Case c(kWithAccelerations);
  c.columns = FilterColumns();
  std::vector<double> theta = testing_aero::TruthValues();
  FilterValues v{theta, 0.85, {}, {}};
  ManeuverResiduals r;
  FilterTrace trace;
  ASSERT_TRUE(RunSimpleFilter(c.aircraft, c.model, c.data, FilterSettings(), c.columns, v, false,
                              &r, &trace));
  const Aircraft truth = WithIncrement(c.aircraft, c.model, theta);
  Aircraft scaled = truth;
  scaled.engine_scale = 0.85;
  for (int i : {0, 17, 40}) {
    const StateVector x = trace.states.col(i);
    const StateVector xdot = StateDerivative(scaled, x, c.data.inputs.col(i));
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(trace.outputs(kFirstAngularAccelerationOutput + a, i), xdot[kStateP + a],
                  1e-12 * (1.0 + std::abs(xdot[kStateP + a])));
  }
  // Not a trivially zero output: the maneuver pitches.
  EXPECT_GT(trace.outputs.row(static_cast<int>(AeroOutput::kQdot)).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(HeldInitialOutputs, StartTheFilterFromTheGivenValuesNotTheFirstSample) {
  Case c(kWithAccelerations, {{"airspeed", 101.5}, {"alpha", 0.07}, {"q", 0.0}, {"p", 0.0}});
  c.columns = FilterColumns();
  std::vector<double> theta(c.model.parameter_count(), 0.0);
  FilterValues v{theta, 1.0, {}, {}};
  ManeuverResiduals r;
  FilterTrace trace;
  ASSERT_TRUE(RunSimpleFilter(c.aircraft, c.model, c.data, FilterSettings(), c.columns, v, false,
                              &r, &trace));
  EXPECT_NEAR(trace.outputs(static_cast<int>(AeroOutput::kAirspeed), 0), 101.5, 1e-9);
  EXPECT_NEAR(trace.outputs(static_cast<int>(AeroOutput::kAlpha), 0), 0.07, 1e-12);
  EXPECT_EQ(trace.outputs(static_cast<int>(AeroOutput::kQ), 0), 0.0);
  EXPECT_EQ(trace.outputs(static_cast<int>(AeroOutput::kP), 0), 0.0);
  // theta is not held: it starts at its first sample.
  EXPECT_EQ(trace.outputs(static_cast<int>(AeroOutput::kTheta), 0),
            c.data.measured(static_cast<int>(AeroOutput::kTheta), 0));
}

TEST(HeldInitialOutputs, JacobianMatchesCentralDifferences) {
  // Biases on held channels (q, alpha) no longer move the start.
  ExpectJacobianMatchesCentralDifferences(
      Case(kWithAccelerations, {{"alpha", 0.07}, {"q", 0.01}, {"airspeed", 101.5}}),
      FilterSettings::Uniform(1.0));
}

TEST(HeldInitialOutputs, RejectsAChannelThatIsNotAStateOutput) {
  AeroProblemConfig config;
  config.initial_outputs = {{"qdot", 0.0}};
  EXPECT_THROW(ValidateAeroProblemConfig(config, "test"), InputError);
  config.initial_outputs = {{"alpha", std::nan("")}};
  EXPECT_THROW(ValidateAeroProblemConfig(config, "test"), InputError);
}

// A synthetic archive with known noise (the twin-jet config's, below), in
// calm air (turbulence would add process noise to the output-error
// residuals), fitted in output error with the noise covariance estimated.
struct MlArchive {
  std::vector<Maneuver> maneuvers =
      testing_aero::SyntheticArchive(testing_aero::TruthModel(), 2, 10.0, [](toml::table* c) {
        testing::SetConfig(c, "turbulence", "enabled", toml::value<bool>(false));
      });
  AeroProblemConfig config;
  MlArchive() {
    config.outputs = {"airspeed", "alpha", "beta", "p", "q", "r", "phi", "theta", "ax", "ay", "az"};
    config.initial_states = {"u", "v", "w", "p", "q", "r", "phi", "theta"};
  }
  std::unique_ptr<AeroProblem> Problem(double weight_scale) const {
    std::map<std::string, double> w;
    for (const std::string& name : config.outputs)
      w[name] = weight_scale * DefaultNoiseRms(*FindAeroOutput(name));
    std::vector<FilterData> data;
    const Aircraft ac = testing_aero::Baseline();
    for (const Maneuver& m : maneuvers) data.push_back(MakeFilterData(m, ac, config, w));
    auto p = std::make_unique<AeroProblem>(ac, StructureWithZeros(), std::move(data), config);
    p->SetTau(kInf);
    return p;
  }
};

// ln det R at an estimate: sum over channels of ln(mean squared residual),
// from the simulation alone (no weights involved).
double LogDetR(const AeroProblem& problem, const MultiManeuverEstimate& e) {
  double s = 0.0;
  for (const ChannelFit& c : ComputeArchiveFit(problem, e, 1).channels) s += 2.0 * std::log(c.rms);
  return s;
}

TEST(MlNoise, EstimatesTheNoiseItWasGivenAndMinimisesDetR) {
  MlArchive archive;
  // Start from weights far off (x 20): the relaxation must find the noise.
  auto problem = archive.Problem(20.0);
  MultiManeuverEstimate estimate = problem->InitialEstimate();
  LmOptions lm;
  lm.max_iterations = 100;
  lm.num_threads = 1;
  MlNoiseSummary ml;
  const LmSummary s = SolveWithMlNoise(problem.get(), lm, MlNoiseOptions(), &estimate, &ml);
  EXPECT_EQ(s.termination, LmTermination::kConverged) << s.message;
  EXPECT_TRUE(ml.converged);
  EXPECT_GT(ml.relaxations, 2);
  // R is the residuals' own covariance at the estimate ...
  const std::map<std::string, double> w = problem->Weights();
  for (const ChannelFit& c : ComputeArchiveFit(*problem, estimate, 1).channels)
    EXPECT_NEAR(w.at(c.channel), c.rms, 1e-3 * c.rms) << c.channel;
  // ... and close to the noise the data were made with, on the channels the
  // model fits down to the noise (2 maneuvers x 201 samples: +-10 %).
  // The [noise] of testing::TwinJetSimulateConfig, SI.
  const double deg = M_PI / 180.0;
  const std::map<std::string, double> noise = {
      {"alpha", 0.05 * deg}, {"beta", 0.05 * deg}, {"q", 0.05 * deg}, {"theta", 0.05 * deg},
      {"az", 0.03}};
  for (const auto& [name, rms] : noise) EXPECT_NEAR(w.at(name) / rms, 1.0, 0.15) << name;
  // The estimate minimises ln det R: every parameter moved by a fifth of its
  // bound either way raises it (an independent check of the optimum: det R
  // is computed from the simulation, not from the weighted cost).
  const ParameterStatistics st = ComputeParameterStatistics(*problem, estimate, lm);
  const double best = LogDetR(*problem, estimate);
  for (int j = 0; j < problem->num_global(); ++j) {
    for (double sign : {-1.0, 1.0}) {
      MultiManeuverEstimate moved = estimate;
      moved.global[j] += sign * 0.2 * st.crlb_white[j];
      EXPECT_GT(LogDetR(*problem, moved), best) << problem->GlobalNames()[j];
    }
  }
}

TEST(MlNoise, DoesNotDependOnTheStartWeights) {
  MlArchive archive;
  LmOptions lm;
  lm.max_iterations = 40;
  lm.num_threads = 1;
  Eigen::VectorXd first;
  for (double scale : {0.2, 5.0}) {
    auto problem = archive.Problem(scale);
    MultiManeuverEstimate estimate = problem->InitialEstimate();
    SolveWithMlNoise(problem.get(), lm, MlNoiseOptions(), &estimate);
    const ParameterStatistics st = ComputeParameterStatistics(*problem, estimate, lm);
    if (first.size() == 0) {
      first = estimate.global;
      continue;
    }
    for (int j = 0; j < problem->num_global(); ++j)
      EXPECT_NEAR(estimate.global[j], first[j], 0.02 * st.crlb_white[j]) << j;
  }
}

TEST(MlNoise, GivesTheSameNumbersOnOneAndTwoThreads) {
  MlArchive archive;
  Eigen::VectorXd first;
  std::map<std::string, double> first_weights;
  for (int threads : {1, 2}) {
    auto problem = archive.Problem(3.0);
    MultiManeuverEstimate estimate = problem->InitialEstimate();
    LmOptions lm;
    lm.max_iterations = 40;
    lm.num_threads = threads;
    SolveWithMlNoise(problem.get(), lm, MlNoiseOptions(), &estimate);
    if (threads == 1) {
      first = estimate.global;
      first_weights = problem->Weights();
      continue;
    }
    EXPECT_EQ(estimate.global, first);  // bitwise
    EXPECT_EQ(problem->Weights(), first_weights);
  }
}

}  // namespace
}  // namespace aeroid
