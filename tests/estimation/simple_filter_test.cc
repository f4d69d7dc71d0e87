// The simple filter: kappa, initial conditions, and its Jacobian against
// central differences on the whole residual vector.
#include "estimation/simple_filter.h"

#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "core/numeric_diff.h"
#include "estimation/aero_problem.h"
#include "estimation/aero_test_case.h"
#include "estimation/increment_binding.h"
#include "model/aircraft_config.h"
#include "model/equations_of_motion.h"
#include "model/integrator.h"
#include "model/model_structure.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

using testing_aero::StructureWithZeros;

struct Case {
  Aircraft aircraft = testing_aero::Baseline();
  IncrementModel model;
  FilterData data;
  FilterColumns columns;
  explicit Case(IncrementModel m = StructureWithZeros()) : model(std::move(m)) {
    const std::vector<Maneuver> ms = testing_aero::SyntheticArchive(1, 4.0);
    AeroProblemConfig config;
    data = MakeFilterData(ms[0], aircraft, config, ChannelWeights(ms, config, {}));
    columns.increment_parameters = model.FreeParameters();
    columns.engine_scale = true;
    columns.initial_states = {kStateU, kStateW, kStateQ, kStateTheta, kStatePsi};
    columns.output_biases = {AeroOutput::kAlpha, AeroOutput::kAirspeed, AeroOutput::kAz,
                             AeroOutput::kTheta};
  }
  // Residuals at a stacked vector [global; local].
  Eigen::VectorXd Residuals(const FilterSettings& settings, const Eigen::VectorXd& z) const {
    const int ng = columns.num_global();
    std::vector<double> theta(z.data(), z.data() + model.parameter_count());
    FilterValues v{theta, z[ng - 1], z.tail(columns.num_local()), {}};
    ManeuverResiduals r;
    EXPECT_TRUE(RunSimpleFilter(aircraft, model, data, settings, columns, v, false, &r));
    return r.residuals;
  }
};

Eigen::VectorXd TestPoint(const Case& c) {
  Eigen::VectorXd z(c.columns.num_global() + c.columns.num_local());
  z << 0.02, 0.04, 0.01, 0.004, 0.005, -0.1, -2.0, -0.05, 0.02, 0.9,  // globals
      0.3, -0.2, 0.001, 0.002, 0.01,                                  // initial states
      0.001, 0.2, 0.05, -0.002;                                       // biases
  return z;
}

void ExpectJacobianMatchesCentralDifferences(const FilterSettings& settings, const Case& c) {
  const Eigen::VectorXd z = TestPoint(c);
  const int ng = c.columns.num_global(), nl = c.columns.num_local();
  std::vector<double> theta(z.data(), z.data() + c.model.parameter_count());
  FilterValues v{theta, z[ng - 1], z.tail(nl), {}};
  ManeuverResiduals r;
  ASSERT_TRUE(RunSimpleFilter(c.aircraft, c.model, c.data, settings, c.columns, v, true, &r));
  Eigen::MatrixXd analytic(r.residuals.size(), ng + nl);
  analytic << r.jac_global, r.jac_local;
  const Eigen::MatrixXd numeric = CentralDifferenceJacobian(
      [&](const Eigen::VectorXd& p) { return c.Residuals(settings, p); }, z);
  EXPECT_LT(MaxRelativeError(analytic, numeric), 2e-5);
  EXPECT_GT(analytic.cwiseAbs().maxCoeff(), 1.0);  // the test has teeth
}

void ExpectJacobianMatchesCentralDifferences(const FilterSettings& settings) {
  ExpectJacobianMatchesCentralDifferences(settings, Case());
}

TEST(SimpleFilter, JacobianMatchesCentralDifferencesInOutputError) {
  ExpectJacobianMatchesCentralDifferences(FilterSettings());
}

TEST(SimpleFilter, JacobianMatchesCentralDifferencesWithTheFilterUpdate) {
  ExpectJacobianMatchesCentralDifferences(FilterSettings::Uniform(0.5));
}

TEST(SimpleFilter, JacobianMatchesCentralDifferencesWithHeunPrediction) {
  FilterSettings s = FilterSettings::Uniform(1.0);
  s.prediction = FilterPrediction::kHeun;
  ExpectJacobianMatchesCentralDifferences(s);
}

TEST(SimpleFilter, JacobianMatchesCentralDifferencesWithRk4Prediction) {
  FilterSettings s = FilterSettings::Uniform(1.0);
  s.prediction = FilterPrediction::kRk4;
  ExpectJacobianMatchesCentralDifferences(s);
}

// 42 increment parameters over five coefficients, K_e, 5 initial states and
// 4 biases: 52 columns, enough for RK4 to propagate the sensitivities by
// the step's transition (rk4_transition.h; from 2 (10 + 2 nd) = 44 columns
// with nd = 6 directions) instead of stage by stage.
TEST(SimpleFilter, JacobianMatchesCentralDifferencesWithRk4PredictionOnManyColumns) {
  const IncrementModel model = LoadModelStructureString(R"(
format = "aeroid-model-structure-1"
name = "many columns"
[reference]
wing_area = 50.0
span = 20.0
chord = 2.7
[knots]
alpha = {values = [-2, 2, 6, 10, 14], unit = "deg"}
mach = {values = [0.3, 0.4, 0.5, 0.6, 0.7]}
[[term]]
coefficient = "CL"
name = "alpha_mach"
inputs = ["alpha", "mach"]
knots = ["alpha", "mach"]
[[term]]
coefficient = "CD"
name = "alpha"
inputs = ["alpha"]
knots = ["alpha"]
[[term]]
coefficient = "Cm"
name = "alpha"
inputs = ["alpha"]
knots = ["alpha"]
[[term]]
coefficient = "Cm"
name = "q"
inputs = ["alpha"]
knots = ["alpha"]
multiplier = "q_hat"
[[term]]
coefficient = "Cl_stab"
name = "Clp"
multiplier = "p_hat"
[[term]]
coefficient = "Cn_stab"
name = "Cnb"
multiplier = "beta"
)",
                                                        "many columns");
  const Case c(model);
  ASSERT_EQ(c.columns.num_global() + c.columns.num_local(), 52);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(52);
  for (int j = 0; j < 25; ++j) z[j] = 0.01 * ((j * 7) % 5 - 2);  // CL.alpha_mach
  for (int j = 25; j < 30; ++j) z[j] = 0.002 * (j - 27);         // CD.alpha
  z[32] = -0.02;                                                 // Cm.alpha[2]
  for (int j = 35; j < 40; ++j) z[j] = -3.0;                     // Cm.q
  z[40] = -0.3;                                                  // Clp
  z[41] = 0.05;                                                  // Cnb
  z[42] = 0.9;                                                   // K_e
  z.tail(9) << 0.3, -0.2, 0.001, 0.002, 0.01, 0.001, 0.2, 0.05, -0.002;
  FilterSettings s = FilterSettings::Uniform(1.0);
  s.prediction = FilterPrediction::kRk4;
  const int ng = c.columns.num_global(), nl = c.columns.num_local();
  std::vector<double> theta(z.data(), z.data() + c.model.parameter_count());
  FilterValues v{theta, z[ng - 1], z.tail(nl), {}};
  ManeuverResiduals r;
  ASSERT_TRUE(RunSimpleFilter(c.aircraft, c.model, c.data, s, c.columns, v, true, &r));
  Eigen::MatrixXd analytic(r.residuals.size(), ng + nl);
  analytic << r.jac_global, r.jac_local;
  const Eigen::MatrixXd numeric =
      CentralDifferenceJacobian([&](const Eigen::VectorXd& p) { return c.Residuals(s, p); }, z);
  EXPECT_LT(MaxRelativeError(analytic, numeric), 2e-5);
  EXPECT_GT(analytic.leftCols(25).cwiseAbs().maxCoeff(), 1.0);  // the spline columns move
}

// The RK4 filter's states on the test case (theta[4] = 0.004, K_e 0.9) with
// the inputs between samples cubic or linear, and the aircraft they fly.
struct Rk4Run {
  Case c;
  FilterTrace trace;
  Aircraft ac;
  bool default_cubic = false, ran = false;
};
Rk4Run RunRk4Filter(bool cubic_inputs) {
  Rk4Run run;
  Case& c = run.c;
  c.columns = FilterColumns();
  std::vector<double> theta(c.model.parameter_count(), 0.0);
  theta[4] = 0.004;
  FilterValues v{theta, 0.9, {}, {}};
  FilterSettings s;
  s.prediction = FilterPrediction::kRk4;
  run.default_cubic = s.cubic_inputs;
  s.cubic_inputs = cubic_inputs;
  ManeuverResiduals r;
  run.ran = RunSimpleFilter(c.aircraft, c.model, c.data, s, c.columns, v, false, &r, &run.trace);
  run.ac = WithIncrement(c.aircraft, c.model, theta);
  run.ac.engine_scale = 0.9;
  return run;
}

TEST(SimpleFilter, Rk4PredictionWithTheCubicInputsIsTheGenericRk4OnTheLagrangeCubic) {
  // The independent reference: model/integrator.h's generic RK4 of the
  // equations of motion with the inputs u(t) the Lagrange cubic through the
  // samples i-1 .. i+2 (the first and last steps: linear).
  const Rk4Run run = RunRk4Filter(true);
  ASSERT_TRUE(run.default_cubic);  // the default
  ASSERT_TRUE(run.ran);
  const Case& c = run.c;
  const FilterTrace& trace = run.trace;
  const Aircraft& ac = run.ac;
  const int n = static_cast<int>(c.data.inputs.cols());
  const double dt = c.data.dt;
  StateVector x = trace.states.col(0);
  double largest_change = 0.0;
  for (int i = 0; i + 1 < 20 && i + 1 < n; ++i) {
    const bool cubic = i >= 1 && i + 2 < n;
    auto u_at = [&](double t) -> InputVector {  // t in [0, dt] from sample i
      if (!cubic)
        return c.data.inputs.col(i) + (t / dt) * (c.data.inputs.col(i + 1) - c.data.inputs.col(i));
      InputVector u = InputVector::Zero(c.data.inputs.rows());
      const double s = t / dt;  // nodes at -1, 0, 1, 2
      const std::array<double, 4> nodes = {-1.0, 0.0, 1.0, 2.0};
      for (int a = 0; a < 4; ++a) {
        double l = 1.0;
        for (int b = 0; b < 4; ++b)
          if (b != a) l *= (s - nodes[b]) / (nodes[a] - nodes[b]);
        u += l * c.data.inputs.col(i - 1 + a);
      }
      return u;
    };
    auto f = [&](double t, const StateVector& xs) { return StateDerivative(ac, xs, u_at(t)); };
    x = Rk4Step(f, 0.0, x, dt);
    const StateVector xf = trace.states.col(i + 1);
    EXPECT_LT((x - xf).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + x.cwiseAbs().maxCoeff())) << i;
    const StateVector x_linear =
        Rk4Step(ac, trace.states.col(i), c.data.inputs.col(i), c.data.inputs.col(i + 1), dt);
    largest_change = std::max(largest_change, (x_linear - xf).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(largest_change, 1e-12);  // the inputs vary: the cubic is not the line
}

TEST(SimpleFilter, Rk4PredictionWithLinearInputsIsTheIntegratorsRk4Step) {
  // The independent reference: model/integrator.h's RK4 step of the same
  // aircraft, inputs linear between the samples (input_interpolation =
  // "linear", FVSysID's).
  const Rk4Run run = RunRk4Filter(false);
  ASSERT_TRUE(run.ran);
  const Case& c = run.c;
  const FilterTrace& trace = run.trace;
  const Aircraft& ac = run.ac;
  StateVector x = trace.states.col(0);
  for (int i = 0; i + 1 < 20; ++i) {
    x = Rk4Step(ac, x, c.data.inputs.col(i), c.data.inputs.col(i + 1), c.data.dt);
    const StateVector xf = trace.states.col(i + 1);
    EXPECT_LT((x - xf).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + x.cwiseAbs().maxCoeff())) << i;
  }
}

TEST(SimpleFilter, JacobianMatchesCentralDifferencesWithSensorsAwayFromTheCgAndDelays) {
  // Noseboom air data 40 and 70 ms late, an accelerometer off the CG: the
  // measurement model of aero_sensors.h inside the filter.
  Case c;
  c.data.sensors.airspeed_probe = Eigen::Vector3d(5.0, 0.0, -0.3);
  c.data.sensors.alpha_vane = Eigen::Vector3d(4.6, 0.1, -0.3);
  c.data.sensors.beta_vane = Eigen::Vector3d(4.4, 0.0, -0.5);
  c.data.sensors.accelerometer = Eigen::Vector3d(0.4, 0.1, 0.15);
  c.data.sensors.air_data_delay_s = {0.04, 0.07, 0.0};
  c.data.to_cg = MeasurementToCgCorrection(c.data.measured, c.data.dt, c.data.sensors);
  for (FilterPrediction prediction : {FilterPrediction::kEuler, FilterPrediction::kRk4}) {
    FilterSettings settings = FilterSettings::Uniform(0.5);
    settings.prediction = prediction;
    ExpectJacobianMatchesCentralDifferences(settings, c);
  }
}

TEST(SimpleFilter, DelayedAirDataAreTheUndelayedOutputsReadTauEarlier) {
  // Output error: the delayed alpha at sample i is the undelayed alpha
  // interpolated at t_i - tau (70 ms = 1.4 samples at 20 Hz): cubic through
  // samples i .. i-3 once there are four, linear before.
  Case c;
  c.columns = FilterColumns();
  std::vector<double> theta(c.model.parameter_count(), 0.0);
  FilterValues v{theta, 1.0, {}, {}};
  ManeuverResiduals r;
  FilterTrace plain, late;
  ASSERT_TRUE(RunSimpleFilter(c.aircraft, c.model, c.data, FilterSettings(), c.columns, v, false,
                              &r, &plain));
  c.data.sensors.air_data_delay_s = {0.0, 0.07, 0.0};
  // Same start: the delay must not move the initial state.
  ASSERT_TRUE(RunSimpleFilter(c.aircraft, c.model, c.data, FilterSettings(), c.columns, v, false,
                              &r, &late));
  const double s = 0.07 / c.data.dt;
  const int whole = static_cast<int>(s);
  const double f = s - whole;
  const int a = static_cast<int>(AeroOutput::kAlpha);
  const std::array<double, 4> w = CubicLagrangeWeights(s);
  for (int i = whole + 1; i < 40; ++i) {
    double expected = (1 - f) * plain.outputs(a, i - whole) + f * plain.outputs(a, i - whole - 1);
    if (i >= 3) {
      expected = 0.0;
      for (int n = 0; n < 4; ++n) expected += w[n] * plain.outputs(a, i - n);
    }
    EXPECT_NEAR(late.outputs(a, i), expected, 1e-12) << i;
  }
  EXPECT_GT(std::abs(late.outputs(a, 30) - plain.outputs(a, 30)), 1e-6);  // the test has teeth
}

TEST(SimpleFilter, JacobianMatchesCentralDifferencesWithClampedStates) {
  FilterSettings s = FilterSettings::Uniform(0.05);
  s.clamped[kStateP] = s.clamped[kStateR] = true;
  ExpectJacobianMatchesCentralDifferences(s);
}

TEST(SimpleFilter, SmallTauTracksTheMeasurementsAndInfiniteTauDoesNot) {
  // A grossly wrong model (a large nose-up Cm0): the output-error simulation
  // pitches away from the data, the high-gain filter stays near it.
  Case c;
  c.columns = FilterColumns();
  std::vector<double> theta(c.model.parameter_count(), 0.0);
  theta[4] = 0.03;  // Cm0
  FilterValues v{theta, 1.0, {}, {}};
  ManeuverResiduals tight, free;
  ASSERT_TRUE(RunSimpleFilter(c.aircraft, c.model, c.data, FilterSettings::Uniform(0.05), c.columns,
                              v, false, &tight));
  ASSERT_TRUE(
      RunSimpleFilter(c.aircraft, c.model, c.data, FilterSettings(), c.columns, v, false, &free));
  EXPECT_LT(tight.residuals.squaredNorm(), 0.2 * free.residuals.squaredNorm());
}

TEST(SimpleFilter, StartsFromTheMeasuredStateAndUsesKappaExpMinusDtOverTau) {
  // One sample of an update by hand: with tau = dt the predicted state moves
  // (1 - 1/e) of the way to the measurement.
  Case c;
  c.columns = FilterColumns();
  std::vector<double> theta(c.model.parameter_count(), 0.0);
  FilterValues v{theta, 1.0, {}, {}};
  ManeuverResiduals r0, r1;
  FilterTrace out_err, filt;
  ASSERT_TRUE(RunSimpleFilter(c.aircraft, c.model, c.data, FilterSettings(), c.columns, v, false,
                              &r0, &out_err));
  ASSERT_TRUE(RunSimpleFilter(c.aircraft, c.model, c.data, FilterSettings::Uniform(c.data.dt),
                              c.columns, v, false, &r1, &filt));
  // Sample 0: the state is h^-1(y0).
  EXPECT_NEAR(out_err.outputs(static_cast<int>(AeroOutput::kQ), 0),
              c.data.measured(static_cast<int>(AeroOutput::kQ), 0), 1e-12);
  // Sample 1 of the filter: updated q = kappa q_pred + (1 - kappa) q_meas,
  // where q_pred is the output-error prediction (same start, same step).
  const double kappa = std::exp(-1.0);
  const double q_pred = out_err.outputs(static_cast<int>(AeroOutput::kQ), 1);
  const double q_meas = c.data.measured(static_cast<int>(AeroOutput::kQ), 1);
  EXPECT_NEAR(filt.states(kStateQ, 1), kappa * q_pred + (1 - kappa) * q_meas, 1e-12);
}

TEST(SimpleFilter, ReportsDivergenceInsteadOfCrashing) {
  Case c;
  c.columns = FilterColumns();
  std::vector<double> theta(c.model.parameter_count(), 0.0);
  theta[6] = 400.0;  // Cmq of the wrong sign and huge: the pitch motion explodes
  FilterValues v{theta, 1.0, {}, {}};
  ManeuverResiduals r;
  EXPECT_FALSE(
      RunSimpleFilter(c.aircraft, c.model, c.data, FilterSettings(), c.columns, v, false, &r));
}

// The filter's one-pass state Jacobian (K_e and coefficient columns in closed
// form) against the general all-variables Jacobian, at random states.
void ExpectStateJacobianMatchesTheFullOne(const Aircraft& ac, const StateVector& x0,
                                          const InputVector& u) {
  std::srand(5);
  for (int trial = 0; trial < 20; ++trial) {
    StateVector x = x0;
    x.head<6>() += 0.2 * x0.head<6>().cwiseAbs().cwiseMax(1.0).cwiseProduct(
                             Eigen::Matrix<double, 6, 1>::Random());
    x.segment<3>(kStatePhi) += 0.3 * Eigen::Vector3d::Random();
    x[kStateDown] += 300.0 * Eigen::Matrix<double, 1, 1>::Random()[0];
    DynamicsJacobian full, fast;
    DynamicsOutputs of, os;
    const StateVector a = StateDerivativeWithJacobian(ac, x, u, &full, &of);
    const StateVector b = StateDerivativeWithStateJacobian(ac, x, u, &fast, &os);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + a.cwiseAbs().maxCoeff()));
    const int nu = ac.num_inputs();
    ASSERT_EQ(fast.matrix.cols(), full.matrix.cols());
    EXPECT_TRUE(fast.d_inputs().isZero());  // documented: not computed
    // The coefficients move no Euler angle or position rate: the filter
    // skips those rows of d_increment (StateJacobian).
    EXPECT_TRUE((fast.d_increment().middleRows<6>(kStatePhi).array() == 0.0).all());
    for (int c = 0; c < full.matrix.cols(); ++c) {
      if (c >= kStateSize && c < kStateSize + nu) continue;
      const double scale = 1.0 + full.matrix.col(c).cwiseAbs().maxCoeff();
      EXPECT_LT((full.matrix.col(c) - fast.matrix.col(c)).cwiseAbs().maxCoeff(), 1e-12 * scale)
          << "column " << c;
    }
    EXPECT_LT((of.specific_force_body - os.specific_force_body).norm(), 1e-12);
    EXPECT_LT((of.engine_force_body - os.engine_force_body).norm(), 1e-9);
    for (int v = 0; v < kFlightVariableCount; ++v)
      EXPECT_NEAR(of.flight_condition.value[v], os.flight_condition.value[v],
                  1e-12 * (1.0 + std::abs(of.flight_condition.value[v])));
  }
}

TEST(StateJacobian, EqualsTheFullJacobianOnTheTwinJetWithItsIncrement) {
  const IncrementModel truth = testing_aero::TruthModel();
  Aircraft ac = WithIncrement(testing_aero::Baseline(), truth, truth.parameter_values());
  ac.engine_scale = 0.85;
  ac.geometry.aero_reference_rel_cg_m = Eigen::Vector3d(0.3, 0.0, -0.1);  // exercises r x F
  StateVector x = StateVector::Zero();
  x[kStateU] = 110.0;
  x[kStateW] = 6.0;
  x[kStateQ] = 0.05;
  x[kStateTheta] = 0.05;
  x[kStateDown] = -3000.0;
  InputVector u = ac.DefaultInputs();
  u[ac.InputIndex("delta_e")] = -0.02;
  u[ac.InputIndex("power_lever")] = 0.5;
  ExpectStateJacobianMatchesTheFullOne(ac, x, u);
}

TEST(StateJacobian, EqualsTheFullJacobianOnTheF16DaveMlModels) {
  AEROID_REQUIRE_SHARED_FILE(dml, "data/daveml/F16_aero.dml");
  const Aircraft ac = LoadAircraftConfig(testing::SourcePath("workflows/aircraft/f16.toml"));
  StateVector x = StateVector::Zero();
  x[kStateU] = 150.0;
  x[kStateW] = 10.0;
  x[kStateP] = 0.1;
  x[kStateR] = -0.05;
  x[kStateTheta] = 0.06;
  x[kStateDown] = -3000.0;
  InputVector u = ac.DefaultInputs();
  u[ac.InputIndex("delta_e")] = -0.03;
  ExpectStateJacobianMatchesTheFullOne(ac, x, u);
}

}  // namespace
}  // namespace aeroid
