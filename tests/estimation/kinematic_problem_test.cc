// The kinematic problem's Jet Jacobians (through the whole EKF recursion,
// gain and covariance included) against central differences of its own
// residuals, for every kind of parameter: input and output biases and scale
// factors, a delay, sensor offsets, initial states and wind.
#include "estimation/kinematic_problem.h"

#include <gtest/gtest.h>

#include "core/numeric_diff.h"
#include "estimation/kinematic_data.h"
#include "estimation/kinematic_test_case.h"

namespace aeroid {
namespace {

const std::vector<std::string> kAllOutputs = {"airspeed", "alpha", "beta",    "phi",
                                              "theta",    "psi",   "altitude"};

KinematicNoise TestNoise() {
  KinematicNoise noise;
  noise.output_rms = {0.1, 0.001, 0.001, 0.001, 0.001, 0.001, 0.5};
  noise.input_rms = {0.02, 0.02, 0.02, 0.0005, 0.0005, 0.0005};
  noise.initial_sigma = {0.5, 0.5, 0.5, 0.01, 0.01, 0.01, 1.0};
  return noise;
}

void ExpectJetJacobiansMatchCentralDifferences(const KinematicNoise& noise) {
  toml::table c = testing_kin::Config(1);
  testing::SetConfig(&c, "bias", "az", toml::value<double>(0.1));
  testing::SetConfig(&c, "sensors", "air_data_delay", toml::value<double>(0.05));
  std::vector<KinematicData> data = {
      KinematicDataFromManeuver(testing_kin::Maneuvers(c, 6.0)[0], kAllOutputs, false)};
  KinematicLayout layout;
  layout.global = Eigen::VectorXd::Zero(kin::kNumGlobal);
  for (const char* name : {"b_ax", "b_az", "k_az", "b_q", "k_p", "b_V", "k_alpha", "b_alpha",
                           "b_beta", "b_theta", "tau_alpha", "dx_air", "dz_acc"})
    layout.free_global.push_back(FindKinematicGlobal(name));
  std::sort(layout.free_global.begin(), layout.free_global.end());
  layout.free_local = {0, 1, 2, 3, 4, 5, 6, 7, 8};
  Eigen::VectorXd l(kin::kNumLocal);
  l << KinematicStateFromMeasurements(data[0], 0), 3.0, -2.0, 0.0;
  layout.local = {l};
  std::array<double, kKinOutputs> w = {0.1, 0.001, 0.001, 0.001, 0.001, 0.001, 0.5};
  KinematicProblem problem(&data, layout, noise, w);
  if (noise.forces()) {  // the force innovations are among the residuals
    ASSERT_TRUE(data[0].has_force[0] && data[0].has_force[1]);
    ASSERT_EQ(problem.channels(0).back(), KinematicProblem::kForceY);
  }
  MultiManeuverEstimate est = problem.InitialEstimate();
  // Move away from zero so no derivative vanishes by symmetry; the delay sits
  // between samples (the interpolation is piecewise linear).
  for (int m = 0; m < problem.num_global(); ++m) est.global[m] = 0.003 * (m + 1);
  const int tau = static_cast<int>(std::find(layout.free_global.begin(), layout.free_global.end(),
                                             FindKinematicGlobal("tau_alpha")) -
                                   layout.free_global.begin());
  est.global[tau] = 0.05 + 0.011;

  ManeuverResiduals r;
  ASSERT_TRUE(problem.Evaluate(0, est.global, est.local[0], true, &r));
  ManeuverResiduals r_value;
  ASSERT_TRUE(problem.Evaluate(0, est.global, est.local[0], false, &r_value));
  EXPECT_LT((r.residuals - r_value.residuals).cwiseAbs().maxCoeff(), 1e-9);

  auto fg = [&](const Eigen::VectorXd& g) -> Eigen::VectorXd {
    ManeuverResiduals rr;
    EXPECT_TRUE(problem.Evaluate(0, g, est.local[0], false, &rr));
    return rr.residuals;
  };
  auto fl = [&](const Eigen::VectorXd& lv) -> Eigen::VectorXd {
    ManeuverResiduals rr;
    EXPECT_TRUE(problem.Evaluate(0, est.global, lv, false, &rr));
    return rr.residuals;
  };
  const Eigen::MatrixXd jg = CentralDifferenceJacobian(fg, est.global, 1e-6);
  const Eigen::MatrixXd jl = CentralDifferenceJacobian(fl, est.local[0], 1e-6);
  // Relative to the column scale: derivatives of residuals ~1..1e5.
  for (int c = 0; c < jg.cols(); ++c) {
    const double scale = std::max(1.0, jg.col(c).cwiseAbs().maxCoeff());
    EXPECT_LT((r.jac_global.col(c) - jg.col(c)).cwiseAbs().maxCoeff() / scale, 2e-5)
        << KinematicGlobalNames()[layout.free_global[c]];
  }
  for (int c = 0; c < jl.cols(); ++c) {
    const double scale = std::max(1.0, jl.col(c).cwiseAbs().maxCoeff());
    EXPECT_LT((r.jac_local.col(c) - jl.col(c)).cwiseAbs().maxCoeff() / scale, 2e-5)
        << KinematicLocalNames()[layout.free_local[c]];
  }
}

TEST(KinematicProblem, JetJacobiansMatchCentralDifferencesOfTheInnovations) {
  ExpectJetJacobiansMatchCentralDifferences(TestNoise());
}

TEST(KinematicProblem, JetJacobiansMatchCentralDifferencesWithGustStates) {
  KinematicNoise noise = TestNoise();
  noise.gust_length = 533.4;
  noise.gust_rms = {0.8, 1.2, 0.6};
  ExpectJetJacobiansMatchCentralDifferences(noise);
}

TEST(KinematicProblem, JetJacobiansMatchCentralDifferencesWithTheHeunStepAndGustStates) {
  KinematicNoise noise = TestNoise();  // the others take the default step, RK4
  noise.prediction = KinematicPrediction::kHeun;
  noise.gust_length = 533.4;
  noise.gust_rms = {0.8, 1.2, 0.6};
  ExpectJetJacobiansMatchCentralDifferences(noise);
}

TEST(KinematicProblem, JetJacobiansMatchCentralDifferencesWithForceStates) {
  // The force pseudo-measurements (kinematic_force_model.h) on: their
  // innovations are residuals too, and the coefficient states' updates go
  // through every later innovation.
  KinematicNoise noise = TestNoise();
  noise.gust_length = 533.4;
  noise.gust_rms = {0.8, 1.2, 0.6};
  noise.force_rms = {0.3, 0.2};
  noise.force_walk = {0.1, 0.05};
  ASSERT_TRUE(noise.forces());
  ExpectJetJacobiansMatchCentralDifferences(noise);
}

TEST(KinematicProblem, JacobiansDoNotDependOnHowTheColumnsArePassed) {
  // 13 free globals + 9 locals go through three Jet passes, 5 + 3 of them
  // through one, with other columns beside them: the columns they share must
  // come out equal, as every derivative lane is computed alone (the filter
  // skips terms that are constant zero in a whole pass, which must not matter).
  toml::table c = testing_kin::Config(1);
  testing::SetConfig(&c, "sensors", "air_data_delay", toml::value<double>(0.05));
  std::vector<KinematicData> data = {
      KinematicDataFromManeuver(testing_kin::Maneuvers(c, 4.0)[0], kAllOutputs, false)};
  Eigen::VectorXd l(kin::kNumLocal);
  l << KinematicStateFromMeasurements(data[0], 0), 3.0, -2.0, 0.0;
  const std::vector<std::string> all = {"b_ax",    "b_az",    "k_az",   "b_q",       "k_p",
                                        "b_V",     "k_alpha", "b_alpha", "b_beta",   "b_theta",
                                        "tau_alpha", "dx_air", "dz_acc"};
  const std::vector<std::string> few = {"b_az", "b_q", "k_alpha", "tau_alpha", "dz_acc"};
  auto jacobian = [&](const std::vector<std::string>& names, std::vector<int> locals,
                      ManeuverResiduals* r) {
    KinematicLayout layout;
    layout.global = Eigen::VectorXd::Zero(kin::kNumGlobal);
    for (int i = 0; i < kin::kNumGlobal; ++i) layout.global[i] = 0.002 * (i % 5 + 1);
    layout.global[FindKinematicGlobal("tau_alpha")] = 0.061;
    for (const std::string& n : names) layout.free_global.push_back(FindKinematicGlobal(n));
    std::sort(layout.free_global.begin(), layout.free_global.end());
    layout.free_local = locals;
    layout.local = {l};
    KinematicProblem problem(&data, layout, TestNoise(), {0.1, 0.001, 0.001, 0.001, 0.001, 0.001, 0.5});
    const MultiManeuverEstimate est = problem.InitialEstimate();
    ASSERT_TRUE(problem.Evaluate(0, est.global, est.local[0], true, r));
  };
  ManeuverResiduals wide, narrow;
  jacobian(all, {0, 1, 2, 3, 4, 5, 6, 7, 8}, &wide);
  jacobian(few, {1, 4, 7}, &narrow);
  EXPECT_EQ(wide.residuals, narrow.residuals);
  // Column positions: both free lists are sorted by parameter index.
  std::vector<int> all_idx, few_idx;
  for (const auto& n : all) all_idx.push_back(FindKinematicGlobal(n));
  for (const auto& n : few) few_idx.push_back(FindKinematicGlobal(n));
  std::sort(all_idx.begin(), all_idx.end());
  std::sort(few_idx.begin(), few_idx.end());
  for (size_t m = 0; m < few_idx.size(); ++m) {
    const int cw = static_cast<int>(std::find(all_idx.begin(), all_idx.end(), few_idx[m]) -
                                    all_idx.begin());
    EXPECT_EQ(wide.jac_global.col(cw), narrow.jac_global.col(m)) << KinematicGlobalNames()[few_idx[m]];
  }
  const std::vector<int> locals = {1, 4, 7};
  for (size_t m = 0; m < locals.size(); ++m)
    EXPECT_EQ(wide.jac_local.col(locals[m]), narrow.jac_local.col(m)) << locals[m];
}

TEST(KinematicProblem, ReportsDivergenceInsteadOfReturningGarbage) {
  std::vector<KinematicData> data = {KinematicDataFromManeuver(
      testing_kin::Maneuvers(testing_kin::Config(1), 4.0)[0], kAllOutputs, false)};
  KinematicLayout layout;
  layout.global = Eigen::VectorXd::Zero(kin::kNumGlobal);
  layout.free_global = {FindKinematicGlobal("b_ax")};
  Eigen::VectorXd l(kin::kNumLocal);
  l << KinematicStateFromMeasurements(data[0], 0), 0.0, 0.0, 0.0;
  layout.local = {l};
  KinematicProblem problem(&data, layout, TestNoise(), {1, 1, 1, 1, 1, 1, 1});
  ManeuverResiduals r;
  Eigen::VectorXd g(1);
  g << 1e6;  // a bias that drives the aircraft backwards within a sample
  EXPECT_FALSE(problem.Evaluate(0, g, Eigen::VectorXd(), false, &r));
}

}  // namespace
}  // namespace aeroid
