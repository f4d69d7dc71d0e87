// The calibration's uncertainty in the aerodynamic bounds: the square root
// of its covariance against the covariance formed directly, the data change
// of a calibration step against applying the stepped calibration to the raw
// data, and the propagated covariance of a regression against its closed
// form.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "estimation/aero_problem.h"
#include "estimation/calibration.h"
#include "estimation/multi_maneuver_lm.h"

namespace aeroid {
namespace {

Calibration SomeCalibration() {
  Calibration c;
  for (const char* name : {"b_alpha", "k_alpha", "b_V", "b_az", "tau_alpha", "b_q"})
    c.free[FindKinematicGlobal(name)] = 1;
  c.identifiable[FindKinematicGlobal("b_q")] = 0;  // not identifiable: not propagated
  const std::vector<std::pair<const char*, double>> values = {
      {"b_alpha", 0.007}, {"k_alpha", 0.04}, {"b_V", 0.8}, {"b_az", -0.08}, {"tau_alpha", 0.04}};
  for (const auto& [name, v] : values) c.value[FindKinematicGlobal(name)] = v;
  const std::vector<std::pair<const char*, double>> bounds = {{"b_alpha", 3e-4}, {"k_alpha", 4e-3},
                                                              {"b_V", 0.15},     {"b_az", 4e-4},
                                                              {"tau_alpha", 2e-3}, {"b_q", 1e-5}};
  for (const auto& [name, b] : bounds) c.crlb_colored[FindKinematicGlobal(name)] = b;
  c.correlation.setIdentity();
  const int a = FindKinematicGlobal("b_alpha"), k = FindKinematicGlobal("k_alpha"),
            v = FindKinematicGlobal("b_V");
  c.correlation(a, k) = c.correlation(k, a) = -0.8;
  c.correlation(a, v) = c.correlation(v, a) = 0.3;
  return c;
}

TEST(CalibrationCovarianceFactors, AddUpToTheCovarianceOfTheFreeIdentifiableParameters) {
  const Calibration c = SomeCalibration();
  const std::vector<Eigen::VectorXd> f = CalibrationCovarianceFactors(c);
  EXPECT_EQ(f.size(), 5u);
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(kin::kNumGlobal, kin::kNumGlobal);
  for (const Eigen::VectorXd& col : f) sum += col * col.transpose();
  for (int i = 0; i < kin::kNumGlobal; ++i)
    for (int j = 0; j < kin::kNumGlobal; ++j) {
      const bool in_i = c.free[i] && c.identifiable[i], in_j = c.free[j] && c.identifiable[j];
      const double want = in_i && in_j ? c.crlb_colored[i] * c.correlation(i, j) * c.crlb_colored[j] : 0.0;
      EXPECT_NEAR(sum(i, j), want, 1e-12 * (1.0 + std::abs(want))) << i << "," << j;
    }
}

TEST(CalibrationCovarianceFactors, GivesNoDirectionForACalibrationWithoutBounds) {
  Calibration c = SomeCalibration();
  c.crlb_colored.setConstant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(CalibrationCovarianceFactors(c).empty());
}

// Raw readings with instrument errors; the calibration applied, then moved
// by a step, must equal the stepped calibration applied to the raw readings.
TEST(PerturbationOfCalibration, MovesTheDataAsTheSteppedCalibrationWould) {
  const Calibration c = SomeCalibration();
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(kin::kNumGlobal);
  delta[FindKinematicGlobal("b_alpha")] = 3e-4;
  delta[FindKinematicGlobal("k_alpha")] = -4e-3;
  delta[FindKinematicGlobal("b_V")] = 0.15;
  delta[FindKinematicGlobal("b_az")] = 4e-4;
  delta[FindKinematicGlobal("tau_alpha")] = 2e-3;
  Calibration stepped = c;
  stepped.value += delta;

  Maneuver m;
  m.info.id = "raw";
  const int n = 50;
  m.time = Eigen::VectorXd::LinSpaced(n, 0.0, 2.45);
  std::mt19937 rng(4);
  std::normal_distribution<double> g(0.0, 1.0);
  for (const char* ch : {"airspeed", "alpha", "az", "q"}) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = g(rng);
    m.channels[ch] = v;
  }
  m.channels["airspeed"].array() += 120.0;
  const CalibrationUse use{false, false};  // the estimate stage's: sensors and delays modelled
  Maneuver a = m, b = m;
  ApplyCalibration(c, &a, use);
  ApplyCalibration(stepped, &b, use);
  const DataPerturbation p = PerturbationOfCalibration(c, delta);
  const std::vector<std::pair<const char*, AeroOutput>> map = {{"airspeed", AeroOutput::kAirspeed},
                                                               {"alpha", AeroOutput::kAlpha},
                                                               {"az", AeroOutput::kAz},
                                                               {"q", AeroOutput::kQ}};
  for (const auto& [ch, o] : map) {
    const int i = static_cast<int>(o);
    const Eigen::VectorXd moved = (p.gain[i] * a.at(ch).array() + p.offset[i]).matrix();
    EXPECT_LT((moved - b.at(ch)).cwiseAbs().maxCoeff(), 1e-12) << ch;
  }
  EXPECT_DOUBLE_EQ(p.air_data_delay_s[1], 2e-3);
  EXPECT_EQ(p.air_data_delay_s[0], 0.0);
}

// y_i = theta x_i + e_i, corrected with an estimated bias whose error has
// standard deviation sigma_b: one direction, the data shifted by sigma_b.
// The estimate moves by sigma_b sum x / sum x^2 along it, so its variance
// grows by (sigma_b sum x / sum x^2)^2, exactly for a linear problem.
class BiasCorrectedRegression final : public MultiManeuverProblem {
 public:
  Eigen::VectorXd x, y;
  double sigma_b = 0.0;
  int num_global() const override { return 1; }
  int num_maneuvers() const override { return 1; }
  int num_local(int) const override { return 0; }
  bool Evaluate(int, const Eigen::VectorXd& g, const Eigen::VectorXd&, bool jac,
                ManeuverResiduals* out) const override {
    out->residuals = g[0] * x - y;
    if (jac) out->jac_global = x, out->jac_local.resize(x.size(), 0);
    out->channels_per_sample = 1;
    out->measured.assign(x.size(), true);
    return true;
  }
  int num_data_perturbations() const override { return 1; }
  bool EvaluateWithDataPerturbation(int k, int, double sign, const Eigen::VectorXd& g,
                                    const Eigen::VectorXd& l, ManeuverResiduals* out) const override {
    Evaluate(k, g, l, false, out);
    out->residuals.array() -= sign * sigma_b;  // y + sign sigma_b
    return true;
  }
};

TEST(ComputeParameterStatistics, CountsTheCalibrationsCovarianceInTheColoredBound) {
  BiasCorrectedRegression problem;
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  const int n = 400;
  problem.x.resize(n), problem.y.resize(n);
  for (int i = 0; i < n; ++i) {
    problem.x[i] = 1.0 + 0.5 * std::sin(0.05 * i);  // not zero-mean: a bias error moves theta
    problem.y[i] = 0.7 * problem.x[i] + 0.01 * g(rng);
  }
  problem.sigma_b = 0.002;
  MultiManeuverEstimate est = ZeroEstimate(problem);
  SolveMultiManeuver(problem, LmOptions{}, &est);
  const ParameterStatistics st = ComputeParameterStatistics(problem, est, LmOptions{});
  const double want = problem.sigma_b * problem.x.sum() / problem.x.squaredNorm();
  EXPECT_NEAR(st.crlb_calibration[0], want, 1e-9 * want);
  EXPECT_NEAR(st.covariance_calibration(0, 0), want * want, 1e-9 * want * want);
  // Beside the residuals' own (coloured) variance, not instead of it.
  const double residual_share = st.crlb_colored[0] * st.crlb_colored[0] - want * want;
  EXPECT_GT(residual_share, 0.0);
  EXPECT_LT(residual_share, 2.0 * st.crlb_white[0] * st.crlb_white[0]);
}

// The steady-state Kalman gain of a scalar Gauss-Markov state x' = phi x + w
// (var q) measured as y = x + v (var r), in closed form: the prior variance
// P solves P^2 + P (r (1 - phi^2) - q) - q r = 0.
double ClosedFormTau(double sigma, double noise, double time_constant, double dt) {
  const double phi = std::exp(-dt / time_constant), q = sigma * sigma * (1 - phi * phi),
               r = noise * noise;
  const double b = r * (1 - phi * phi) - q;
  const double p = 0.5 * (-b + std::sqrt(b * b + 4 * q * r));
  return -dt / std::log(1.0 - p / (p + r));
}

TEST(VelocityTauFromGusts, IsTheSteadyStateKalmanGainOfTheStiffestAxis) {
  Calibration c;
  c.output_noise.fill(0.0);
  c.output_noise[0] = 0.25;     // airspeed, m/s
  c.output_noise[1] = 8.7e-4;   // alpha, rad
  c.output_noise[2] = 8.7e-4;   // beta, rad
  c.gust_scale_length = 533.4;  // m
  c.gust_rms = {0.84, 0.70, 0.69};
  const double v = 115.0, dt = 0.05, t = 533.4 / v;
  const double want = std::min({ClosedFormTau(0.84, 0.25, t, dt),
                                ClosedFormTau(0.70, v * 8.7e-4, 0.5 * t, dt),
                                ClosedFormTau(0.69, v * 8.7e-4, 0.5 * t, dt)});
  const double tau = VelocityTauFromGusts(c, v, dt);
  EXPECT_NEAR(tau, want, 1e-9 * want);
  EXPECT_LT(tau, 0.1);  // the demo's light turbulence: the air data lead
  // Calm air (the gust estimate at its floor): the states follow slowly.
  c.gust_rms = {0.027, 0.019, 0.023};
  EXPECT_GT(VelocityTauFromGusts(c, v, dt), 0.5);
  // No gust states: the case's tau.
  c.gust_scale_length = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isinf(VelocityTauFromGusts(c, v, dt)));
}

}  // namespace
}  // namespace aeroid
