// The kinematic model's state and output Jacobians against central
// differences, and the model plus filter against the true states of a
// flight from `aeroid simulate` (independent of the model's own integration).
#include "estimation/kinematic_model.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "core/numeric_diff.h"
#include "estimation/extended_kalman_filter.h"
#include "estimation/kinematic_data.h"
#include "estimation/kinematic_test_case.h"

namespace aeroid {
namespace {

KinematicData SomeData() {
  return KinematicDataFromManeuver(testing_kin::Maneuvers(testing_kin::Config(1), 4.0)[0],
                                   {"airspeed", "alpha", "beta", "phi", "theta", "psi", "altitude"},
                                   false);
}

Eigen::VectorXd SomeGlobals() {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(kin::kNumGlobal);
  for (int i = 0; i < kin::kNumGlobal; ++i) g[i] = 0.01 * std::sin(1.7 * i + 0.3);
  return g;
}

TEST(KinematicModel, StateAndInputJacobiansMatchCentralDifferences) {
  const KinInputs<double> u{Eigen::Vector3d(1.0, -0.4, -9.5), Eigen::Vector3d(0.2, -0.1, 0.15)};
  KinState<double> x;
  x << 95.0, 3.0, 7.0, 0.4, 0.2, 1.1, 2500.0;
  Eigen::Matrix<double, 7, 7> a;
  Eigen::Matrix<double, 7, 6> g;
  KinematicDerivative(x, u, &a, &g);
  auto fx = [&](const Eigen::VectorXd& xv) -> Eigen::VectorXd {
    return KinematicDerivative<double>(xv, u, nullptr, nullptr);
  };
  EXPECT_LT(MaxRelativeError(a, CentralDifferenceJacobian(fx, x)), 1e-7);
  auto fu = [&](const Eigen::VectorXd& uv) -> Eigen::VectorXd {
    const KinInputs<double> uu{uv.head<3>(), uv.tail<3>()};
    return KinematicDerivative<double>(x, uu, nullptr, nullptr);
  };
  Eigen::VectorXd u0(6);
  u0 << u.force_cg, u.omega;
  EXPECT_LT(MaxRelativeError(g, CentralDifferenceJacobian(fu, u0)), 1e-7);
}

TEST(KinematicModel, OutputJacobianMatchesCentralDifferencesWithWindAndOffsets) {
  const KinematicData d = SomeData();
  const Eigen::VectorXd g = SomeGlobals();
  const Eigen::Vector3d omega(0.3, -0.2, 0.25), wind(8.0, -5.0, 1.0);
  KinState<double> x;
  x << 95.0, 3.0, 7.0, 0.4, 0.2, 1.1, 2500.0;
  Eigen::Matrix<double, 7, 7> c;
  KinematicOutputs(d, x, omega, wind, g.data(), &c);
  auto h = [&](const Eigen::VectorXd& xv) -> Eigen::VectorXd {
    return KinematicOutputs<double>(d, xv, omega, wind, g.data(), nullptr);
  };
  EXPECT_LT(MaxRelativeError(c, CentralDifferenceJacobian(h, x)), 1e-7);
}

TEST(KinematicModel, RateOutputJacobianMatchesCentralDifferences) {
  // dy/d omega: the rate-induced flow at the vanes and the probe off the CG
  // (and at the air-data offset), which the delayed channels' output rate uses.
  const KinematicData d = SomeData();
  const Eigen::VectorXd g = SomeGlobals();
  const Eigen::Vector3d omega(0.3, -0.2, 0.25), wind(8.0, -5.0, 1.0), gust(1.5, -2.0, 3.0);
  KinState<double> x;
  x << 95.0, 3.0, 7.0, 0.4, 0.2, 1.1, 2500.0;
  Eigen::Matrix<double, 7, 3> cw;
  KinematicOutputs<double>(d, x, omega, wind, g.data(), nullptr, &gust, nullptr, &cw);
  auto h = [&](const Eigen::VectorXd& w) -> Eigen::VectorXd {
    return KinematicOutputs<double>(d, x, Eigen::Vector3d(w), wind, g.data(), nullptr, &gust);
  };
  const Eigen::MatrixXd fd = CentralDifferenceJacobian(h, omega);
  ASSERT_GT(fd.topRows<3>().cwiseAbs().maxCoeff(), 1e-3);  // the sensors are off the CG
  EXPECT_LT(MaxRelativeError(cw, fd), 1e-7);
}

TEST(KinematicModel, GustOutputJacobianMatchesCentralDifferences) {
  const KinematicData d = SomeData();
  const Eigen::VectorXd g = SomeGlobals();
  const Eigen::Vector3d omega(0.3, -0.2, 0.25), wind(8.0, -5.0, 1.0), gust(1.5, -2.0, 3.0);
  KinState<double> x;
  x << 95.0, 3.0, 7.0, 0.4, 0.2, 1.1, 2500.0;
  Eigen::Matrix<double, 7, 7> c;
  Eigen::Matrix<double, 7, 3> cg;
  const KinOutputVec<double> y = KinematicOutputs(d, x, omega, wind, g.data(), &c, &gust, &cg);
  auto h = [&](const Eigen::VectorXd& gv) -> Eigen::VectorXd {
    const Eigen::Vector3d gg = gv;
    return KinematicOutputs<double>(d, x, omega, wind, g.data(), nullptr, &gg, nullptr);
  };
  EXPECT_LT(MaxRelativeError(cg, CentralDifferenceJacobian(h, gust)), 1e-7);
  // The state Jacobian holds with a gust too, and a gust moves the air like a
  // body-axis wind: (v - gust) with no gust gives the same outputs.
  auto hx = [&](const Eigen::VectorXd& xv) -> Eigen::VectorXd {
    return KinematicOutputs<double>(d, xv, omega, wind, g.data(), nullptr, &gust, nullptr);
  };
  EXPECT_LT(MaxRelativeError(c, CentralDifferenceJacobian(hx, x)), 1e-7);
  KinState<double> x_minus = x;
  x_minus.head<3>() -= gust;
  const KinOutputVec<double> y2 =
      KinematicOutputs<double>(d, x_minus, omega, wind, g.data(), nullptr);
  EXPECT_LT((y - y2).head<3>().cwiseAbs().maxCoeff(), 1e-12);
}

TEST(KinematicModel, FilterReproducesASimulatedFlightWithTrueSensorErrors) {
  // A 30 s three-axis-doublet maneuver in calm air, noise-free, with sensor
  // errors and the twin-jet's sensor positions; the filter is given the true
  // errors and the true initial state (the same flight with perfect
  // instruments: same seed, same trajectory).
  toml::table c = testing_kin::Config(1);
  testing::ClearConfig(&c, "noise");
  testing::SetConfig(&c, "turbulence", "enabled", toml::value<bool>(false));
  testing::SetConfig(&c, "bias", "az", toml::value<double>(0.1));
  testing::SetConfig(&c, "bias", "alpha", toml::value<double>(0.01));
  testing::SetConfig(&c, "scale_factor", "alpha", toml::value<double>(0.05));
  testing::SetConfig(&c, "sensors", "air_data_delay", toml::value<double>(0.03));
  Eigen::VectorXd errors = Eigen::VectorXd::Zero(kin::kNumGlobal);
  errors[FindKinematicGlobal("b_az")] = 0.1;
  errors[FindKinematicGlobal("b_alpha")] = 0.01;
  errors[FindKinematicGlobal("k_alpha")] = 0.05;
  for (const char* tau : {"tau_V", "tau_alpha", "tau_beta"}) errors[FindKinematicGlobal(tau)] = 0.03;
  const Maneuver m = testing_kin::Maneuvers(c, 0.0)[0];
  const KinematicData d = KinematicDataFromManeuver(
      m, {"airspeed", "alpha", "beta", "phi", "theta", "psi", "altitude"}, false);
  const auto truth = testing_kin::TrueKinematicStates(
      testing_kin::Maneuvers(testing_kin::PerfectInstruments(c), 0.0)[0]);
  ASSERT_EQ(truth.rows(), d.n);
  Eigen::VectorXd l(kin::kNumLocal);
  l << truth.row(0).transpose(), Eigen::Vector3d::Zero();
  KinematicNoise noise;
  noise.output_rms = {0.1, 0.001, 0.001, 0.001, 0.001, 0.001, 0.5};
  noise.input_rms = {0.02, 0.02, 0.02, 0.0005, 0.0005, 0.0005};
  noise.initial_sigma = {0.1, 0.1, 0.1, 1e-3, 1e-3, 1e-3, 0.1};
  // Innovations well below the noise levels the filter assumes: the model,
  // its discretisation at 20 Hz (either step), the delay line and the
  // sensor equations agree with the simulated flight. (The angular
  // accelerations come from differentiated rates: 2nd order.) Largest
  // innovations measured at seed 1: Heun 0.0014 m/s, 9.2e-5 rad (alpha),
  // 2.5e-5 rad (beta), 0.0056 m; RK4 0.00061 m/s, 8.6e-5, 2.3e-5 rad,
  // 0.0025 m; theta within 1.6e-5 rad of the truth with both.
  for (KinematicPrediction step : {KinematicPrediction::kHeun, KinematicPrediction::kRk4}) {
    noise.prediction = step;
    KinematicFilterOutput<double> out;
    ASSERT_TRUE(RunKinematicFilter(d, errors.data(), l.data(), noise, true, &out));
    const auto inn = out.innovation;
    const double theta = (out.state - truth).cwiseAbs().col(4).maxCoeff();
    std::printf("%s: max |innovation| %.2g m/s, %.2g rad, %.2g rad, %.2g m; theta %.2g rad\n",
                step == KinematicPrediction::kHeun ? "Heun" : "RK4", inn.col(0).cwiseAbs().maxCoeff(),
                inn.col(1).cwiseAbs().maxCoeff(), inn.col(2).cwiseAbs().maxCoeff(),
                inn.col(6).cwiseAbs().maxCoeff(), theta);
    EXPECT_LT(inn.col(0).cwiseAbs().maxCoeff(), 0.02);  // m/s (filter: 0.1)
    EXPECT_LT(inn.col(1).cwiseAbs().maxCoeff(), 5e-4);  // rad (filter: 1e-3)
    EXPECT_LT(inn.col(2).cwiseAbs().maxCoeff(), 5e-4);  // rad
    EXPECT_LT(inn.col(6).cwiseAbs().maxCoeff(), 0.05);  // m (filter: 0.5)
    EXPECT_LT(theta, 2e-4);
  }
}

// Least-squares scale error of the innovations of output j of a noise-free
// filter run: sum v (y - mean y) / sum (y - mean y)^2 over compared samples.
double InnovationScaleError(const KinematicData& d, const KinematicFilterOutput<double>& out,
                            int j) {
  double mean = 0.0;
  int count = 0;
  for (int i = 0; i < d.n; ++i)
    if (out.variance(i, j) > 0.0) mean += d.outputs(i, j), ++count;
  mean /= count;
  double num = 0.0, den = 0.0;
  for (int i = 0; i < d.n; ++i) {
    if (!(out.variance(i, j) > 0.0)) continue;
    const double y = d.outputs(i, j) - mean;
    num += out.innovation(i, j) * y;
    den += y * y;
  }
  return num / den;
}

// The scale errors of alpha and beta (rad/rad) on a noise-free calm flight
// whose air data lag `delay_s`, the filter given the true delays.
std::array<double, 2> FlowAngleScaleErrors(double delay_s, KinematicPrediction step) {
  toml::table c = testing_kin::Config(1);
  testing::ClearConfig(&c, "noise");
  testing::SetConfig(&c, "turbulence", "enabled", toml::value<bool>(false));
  testing::SetConfig(&c, "sensors", "air_data_delay", toml::value<double>(delay_s));
  const Maneuver m = testing_kin::Maneuvers(c, 0.0)[0];
  const KinematicData d = KinematicDataFromManeuver(
      m, {"airspeed", "alpha", "beta", "phi", "theta", "psi", "altitude"}, false);
  Eigen::VectorXd errors = Eigen::VectorXd::Zero(kin::kNumGlobal);
  for (const char* tau : {"tau_V", "tau_alpha", "tau_beta"})
    errors[FindKinematicGlobal(tau)] = delay_s;
  const auto truth = testing_kin::TrueKinematicStates(
      testing_kin::Maneuvers(testing_kin::PerfectInstruments(c), 0.0)[0]);
  Eigen::VectorXd l(kin::kNumLocal);
  l << truth.row(0).transpose(), Eigen::Vector3d::Zero();
  KinematicNoise noise;
  noise.output_rms = {0.1, 0.001, 0.001, 0.001, 0.001, 0.001, 0.5};
  noise.input_rms = {0.02, 0.02, 0.02, 0.0005, 0.0005, 0.0005};
  noise.initial_sigma = {0.1, 0.1, 0.1, 1e-3, 1e-3, 1e-3, 0.1};
  noise.prediction = step;
  KinematicFilterOutput<double> out;
  EXPECT_TRUE(RunKinematicFilter(d, errors.data(), l.data(), noise, false, &out));
  EXPECT_NEAR(d.dt, 0.05, 1e-9);
  return {InnovationScaleError(d, out, 1), InnovationScaleError(d, out, 2)};
}

TEST(KinematicFilter, NeitherItsStepNorItsDelayLineScalesTheFlowAngles) {
  // Two approximations of the filter scaled the flow angles, and the flow
  // angles' scale factors came out biased by whole bounds on the calm demo
  // (20 Hz):
  // - the Heun step with the inputs on a straight line between two samples
  //   integrates a signal of frequency w to 1 - (w dt)^2 / 12 of its
  //   amplitude (k_beta +1.2 to +1.6 bounds); now the cubic through four;
  // - a delayed channel's model output carried between samples on a straight
  //   line through the two ends of the step scaled it by about
  //   1 - f (1 - f) (w dt)^2 / 2 back (f of a step) and 1 + f (1 + f)
  //   (w dt)^2 / 2 on (k_beta +3.7 bounds at 0.025 s, -1.3 at 0.04 s); now
  //   the cubic Hermite through both ends' output rates.
  // Noise-free flight, the filter given the true errors: the part of the
  // innovations proportional to the signal (the scale error a fit of k would
  // take from them) must be small at whole samples and between them. With
  // both straight lines, alpha's was 7.0e-4 and 6.5e-4 at 0 and 0.05 s and
  // 1.5e-3, -2.7e-3, -4.0e-4 at 0.0125, 0.025, 0.04 s (beta 4.7e-4 .. -2.0e-3);
  // with the Hermite alone 6.5e-4 .. 7.5e-4; with both cubics all within
  // 4e-5 (the demo's k_beta bound: 4e-4).
  // The same holds for the RK4 step, whose half step takes the inputs' cubic.
  for (KinematicPrediction step : {KinematicPrediction::kHeun, KinematicPrediction::kRk4}) {
    const char* name = step == KinematicPrediction::kHeun ? "Heun" : "RK4";
    for (double delay : {0.0, 0.0125, 0.025, 0.04, 0.05}) {
      const std::array<double, 2> e = FlowAngleScaleErrors(delay, step);
      for (int a = 0; a < 2; ++a) {
        std::printf("%s, delay %.4f s, %s: scale error %.3g\n", name, delay,
                    a == 0 ? "alpha" : "beta", e[a]);
        EXPECT_LT(std::abs(e[a]), 1e-4)
            << name << " delay " << delay << (a == 0 ? " alpha" : " beta");
      }
    }
  }
}

TEST(KinematicFilter, SparseCovariancePropagationEqualsTheDenseFormula) {
  // Dense reference: Phi P Phi' + dt^2 G diag(sigma^2) G', Phi = I + Ad + Ad^2/2,
  // with Ad structurally sparse (two zero columns, as the kinematics give) and
  // fully dense, and inputs with and without noise.
  const double dt = 0.04;
  std::array<double, kKinInputs> sigma = {0.1, 0.2, 0.0, 0.01, 0.03, 0.02};
  for (int dense = 0; dense < 2; ++dense) {
    Eigen::Matrix<double, 7, 7> ad = Eigen::Matrix<double, 7, 7>::Random() * dt;
    if (!dense) ad.col(5).setZero(), ad.col(6).setZero();
    const Eigen::Matrix<double, 7, 6> gm = Eigen::Matrix<double, 7, 6>::Random();
    const Eigen::Matrix<double, 7, 7> l = Eigen::Matrix<double, 7, 7>::Random();
    const Eigen::Matrix<double, 7, 7> p0 =
        l * l.transpose() + Eigen::Matrix<double, 7, 7>::Identity();
    const Eigen::Matrix<double, 7, 7> phi =
        Eigen::Matrix<double, 7, 7>::Identity() + ad + 0.5 * ad * ad;
    Eigen::Matrix<double, 6, 6> q = Eigen::Matrix<double, 6, 6>::Zero();
    for (int a = 0; a < 6; ++a) q(a, a) = sigma[a] * sigma[a];
    const Eigen::Matrix<double, 7, 7> expected =
        phi * p0 * phi.transpose() + dt * dt * gm * q * gm.transpose();
    Eigen::Matrix<double, 7, 7> p = p0;
    internal::PropagateCovariance<double>(ad, gm, sigma, dt, &p);
    EXPECT_LT((p - expected).cwiseAbs().maxCoeff(), 1e-13 * expected.cwiseAbs().maxCoeff())
        << (dense ? "dense" : "sparse") << " A";
    EXPECT_EQ(p, p.transpose());
  }
}

TEST(KinematicFilter, GustCovariancePropagationEqualsTheDenseFormula) {
  // Dense reference on the 10 filter states: Phi = blockdiag(I + Ad + Ad^2/2,
  // diag(phi_gust)), P <- Phi P Phi' + blockdiag(dt^2 G Q G', diag(q_gust)).
  const double dt = 0.05;
  const std::array<double, kKinInputs> sigma = {0.1, 0.2, 0.0, 0.01, 0.03, 0.02};
  const std::array<double, kKinGusts> phi = {0.97, 0.93, 0.95}, q = {0.04, 0.09, 0.02};
  Eigen::Matrix<double, 7, 7> ad = Eigen::Matrix<double, 7, 7>::Random() * dt;
  ad.col(5).setZero(), ad.col(6).setZero();
  const Eigen::Matrix<double, 7, 6> gm = Eigen::Matrix<double, 7, 6>::Random();
  using Mat10 = Eigen::Matrix<double, kKinFilterStates, kKinFilterStates>;
  const Mat10 l = Mat10::Random();
  const Mat10 ll = l * l.transpose() + Mat10::Identity();
  const Mat10 p0 = 0.5 * (ll + ll.transpose());  // exactly symmetric, as the filter keeps P
  Mat10 phi_full = Mat10::Zero(), q_full = Mat10::Zero();
  phi_full.topLeftCorner<7, 7>() = Eigen::Matrix<double, 7, 7>::Identity() + ad + 0.5 * ad * ad;
  Eigen::Matrix<double, 6, 6> qin = Eigen::Matrix<double, 6, 6>::Zero();
  for (int a = 0; a < 6; ++a) qin(a, a) = sigma[a] * sigma[a];
  q_full.topLeftCorner<7, 7>() = dt * dt * gm * qin * gm.transpose();
  for (int a = 0; a < kKinGusts; ++a) {
    phi_full(7 + a, 7 + a) = phi[a];
    q_full(7 + a, 7 + a) = q[a];
  }
  const Mat10 expected = phi_full * p0 * phi_full.transpose() + q_full;
  Mat10 p = p0;
  internal::PropagateCovariance<double, kKinFilterStates>(ad, gm, sigma, dt, &p);
  internal::PropagateGustCovariance(phi, q, &p);
  EXPECT_LT((p - expected).cwiseAbs().maxCoeff(), 1e-13 * expected.cwiseAbs().maxCoeff());
  EXPECT_EQ(p, p.transpose());
}

// The filter's prediction alone (no channel measured) over `seconds` of a
// coning flight (constant body rates and specific force, so the inputs'
// cubic is exact), against RK4 on 100 substeps per sample: the largest
// error of the Euler angles [rad].
double ConingAttitudeError(KinematicPrediction prediction, double dt, double seconds) {
  KinematicData d = SomeData();
  d.dt = dt;
  d.n = static_cast<int>(std::lround(seconds / dt)) + 1;
  const Eigen::Matrix<double, 1, kKinInputs> u{0.4, -0.3, -9.2, 0.35, 0.12, -0.08};
  d.inputs = u.replicate(d.n, 1);
  d.omega_dot_raw.setZero(d.n, 3);
  d.outputs.setConstant(d.n, kKinOutputs, std::numeric_limits<double>::quiet_NaN());
  d.has_output.fill(false);
  d.r_acc.setZero();
  d.controls.setZero(d.n, 2);
  d.force_scale.setConstant(d.n, 2, std::numeric_limits<double>::quiet_NaN());
  const Eigen::VectorXd g = Eigen::VectorXd::Zero(kin::kNumGlobal);
  Eigen::VectorXd l = Eigen::VectorXd::Zero(kin::kNumLocal);
  l.head<kKinStates>() << 150.0, 2.0, 10.0, 0.1, 0.05, 0.3, 3000.0;
  KinematicNoise noise;
  noise.output_rms.fill(1.0);
  noise.input_rms.fill(0.0);
  noise.initial_sigma.fill(1.0);
  noise.prediction = prediction;
  KinematicFilterOutput<double> out;
  EXPECT_TRUE(RunKinematicFilter(d, g.data(), l.data(), noise, true, &out));
  KinInputs<double> in;
  in.force_cg = u.head<3>().transpose();
  in.omega = u.tail<3>().transpose();
  KinState<double> x = l.head<kKinStates>();
  const int m = 100;
  const double h = dt / m;
  double worst = 0.0;
  for (int i = 1; i < d.n; ++i) {
    for (int s = 0; s < m; ++s) {
      auto f = [&](const KinState<double>& y) {
        return KinematicDerivative<double>(y, in, nullptr, nullptr);
      };
      const KinState<double> k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2),
                             k4 = f(x + h * k3);
      x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    worst = std::max(worst, (out.state.row(i).segment<3>(3).transpose() - x.segment<3>(3))
                                .cwiseAbs()
                                .maxCoeff());
  }
  return worst;
}

TEST(KinematicFilter, Rk4PredictionIsFourthOrderAndHeunSecond) {
  // Heun's error in the attitude of a coning flight (0.38 rad/s) falls by
  // about 4 per halving of the step, RK4's by about 16, against RK4 on a
  // 100 times finer grid; at the data's 20 Hz RK4 is far closer.
  const double heun_20 = ConingAttitudeError(KinematicPrediction::kHeun, 0.05, 20.0);
  const double heun_40 = ConingAttitudeError(KinematicPrediction::kHeun, 0.025, 20.0);
  const double rk4_20 = ConingAttitudeError(KinematicPrediction::kRk4, 0.05, 20.0);
  const double rk4_40 = ConingAttitudeError(KinematicPrediction::kRk4, 0.025, 20.0);
  std::printf("attitude error: Heun %.3g (20 Hz) %.3g (40 Hz), RK4 %.3g %.3g rad\n", heun_20,
              heun_40, rk4_20, rk4_40);
  EXPECT_NEAR(heun_20 / heun_40, 4.0, 0.6);
  EXPECT_NEAR(rk4_20 / rk4_40, 16.0, 3.0);
  EXPECT_LT(rk4_20, 0.01 * heun_20);
}

TEST(KinematicFilter, GustStatesKeepTheirStationaryRmsAndDrydenTimeConstants) {
  // Between updates each gust is a Gauss-Markov process whose variance stays
  // at rms^2, with the time constants L / V (u) and L / (2 V) (v, w), and whose
  // one-step transition is exp(-dt / T) to third order.
  KinematicData d = SomeData();
  d.mean_airspeed = 150.0;
  KinematicNoise noise;
  noise.gust_length = 600.0;
  noise.gust_rms = {1.0, 2.0, 0.5};
  const std::array<double, kKinGusts> tc = GustTimeConstants(d, noise);
  EXPECT_DOUBLE_EQ(tc[0], 4.0);
  EXPECT_DOUBLE_EQ(tc[1], 2.0);
  EXPECT_DOUBLE_EQ(tc[2], 2.0);
  std::array<double, kKinGusts> phi, q;
  GustTransition(d, noise, &phi, &q);
  using Mat10 = Eigen::Matrix<double, kKinFilterStates, kKinFilterStates>;
  Mat10 p = Mat10::Zero();
  for (int a = 0; a < kKinGusts; ++a) {
    const double h = d.dt / tc[a];
    EXPECT_NEAR(phi[a], std::exp(-h), 0.2 * h * h * h) << a;
    p(7 + a, 7 + a) = noise.gust_rms[a] * noise.gust_rms[a];
  }
  for (int i = 0; i < 500; ++i) internal::PropagateGustCovariance(phi, q, &p);
  for (int a = 0; a < kKinGusts; ++a)
    EXPECT_NEAR(p(7 + a, 7 + a), noise.gust_rms[a] * noise.gust_rms[a], 1e-12) << a;
}

}  // namespace
}  // namespace aeroid
