// The input-noise share of the bounds (ComputeParameterStatistics with
// MultiManeuverProblem::num_input_noise_draws) against an independent
// reference: a regression y_i = a_i theta + e_i whose regressors a_i are
// measured with white noise of rms s scatters its estimate by
//   var = theta^2 s^2 / sum a_i^2   (weights 1),
// the errors-in-variables variance to first order; and the aerodynamic
// problem's estimate of the input noise levels from the data.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "estimation/aero_problem.h"
#include "estimation/aero_test_case.h"
#include "estimation/multi_maneuver_lm.h"
#include "model/aircraft_config.h"

namespace aeroid {
namespace {

class NoisyRegressor final : public MultiManeuverProblem {
 public:
  NoisyRegressor(double theta, double input_rms, int draws) : rms_(input_rms), draws_(draws) {
    std::mt19937_64 rng(3);
    std::normal_distribution<double> normal(0.0, 1.0);
    for (int k = 0; k < 2; ++k) {
      Eigen::VectorXd a(400), y(400);
      for (int i = 0; i < 400; ++i) {
        a[i] = std::sin(0.05 * i + k) + 0.3 * k;
        y[i] = a[i] * theta + 0.01 * normal(rng);
      }
      a_.push_back(a);
      y_.push_back(y);
    }
  }
  int num_global() const override { return 1; }
  int num_maneuvers() const override { return 2; }
  int num_local(int) const override { return 0; }
  bool Evaluate(int k, const Eigen::VectorXd& g, const Eigen::VectorXd&, bool jac,
                ManeuverResiduals* out) const override {
    return Residuals(a_[k], k, g, jac, out);
  }
  int num_input_noise_draws() const override { return draws_; }
  bool EvaluateWithInputNoise(int k, int draw, const Eigen::VectorXd& g, const Eigen::VectorXd&,
                              ManeuverResiduals* out) const override {
    std::mt19937_64 rng(1000 * draw + k);
    std::normal_distribution<double> normal(0.0, 1.0);
    Eigen::VectorXd a = a_[k];
    for (int i = 0; i < a.size(); ++i) a[i] += rms_ * normal(rng);
    return Residuals(a, k, g, false, out);
  }
  double SumSquares() const { return a_[0].squaredNorm() + a_[1].squaredNorm(); }

 private:
  bool Residuals(const Eigen::VectorXd& a, int k, const Eigen::VectorXd& g, bool jac,
                 ManeuverResiduals* out) const {
    out->residuals = a * g[0] - y_[k];
    out->jac_global = a;
    out->jac_local.resize(a.size(), 0);
    (void)jac;
    return true;
  }
  double rms_;
  int draws_;
  std::vector<Eigen::VectorXd> a_, y_;
};

TEST(InputNoiseBounds, MatchTheErrorsInVariablesVarianceOfARegression) {
  const double theta = 2.0, s = 0.05;
  NoisyRegressor problem(theta, s, 400);
  MultiManeuverEstimate e = ZeroEstimate(problem);
  LmOptions lm;
  SolveMultiManeuver(problem, lm, &e);
  ASSERT_NEAR(e.global[0], theta, 1e-3);
  const ParameterStatistics st = ComputeParameterStatistics(problem, e, lm);
  const double expected = std::abs(theta) * s / std::sqrt(problem.SumSquares());
  EXPECT_NEAR(st.crlb_input[0], expected, 0.15 * expected);  // 400 draws: ~4 % scatter
  // The coloured bound holds both shares.
  EXPECT_GT(st.crlb_colored[0], st.crlb_input[0]);
  NoisyRegressor exact(theta, s, 0);
  const ParameterStatistics st0 = ComputeParameterStatistics(exact, e, lm);
  EXPECT_EQ(st0.crlb_input[0], 0.0);
  EXPECT_NEAR(st.crlb_colored[0] * st.crlb_colored[0],
              st0.crlb_colored[0] * st0.crlb_colored[0] + st.crlb_input[0] * st.crlb_input[0],
              1e-9 * st.crlb_colored[0] * st.crlb_colored[0]);
}

TEST(InputNoiseBounds, TheAerodynamicProblemFindsTheInputsNoiseLevelInTheData) {
  // The generator records the elevator with 0.03 deg rms noise (its other
  // surfaces as configured): the problem must find that level in the data.
  const double rms = 0.03 * M_PI / 180.0;
  std::vector<Maneuver> ms =
      testing_aero::SyntheticArchive(testing_aero::TruthModel(), 3, 10.0, [&](toml::table* c) {
        testing::SetConfig(c, "noise", "delta_e", toml::value<double>(rms));
      });
  AeroProblemConfig config;
  config.input_noise_draws = 4;
  const Aircraft aircraft = testing_aero::Baseline();
  std::vector<FilterData> data;
  const auto w = ChannelWeights(ms, config, {});
  for (const Maneuver& m : ms) data.push_back(MakeFilterData(m, aircraft, config, w));
  AeroProblem problem(aircraft, testing_aero::StructureWithZeros(), std::move(data), config);
  const int de = aircraft.InputIndex("delta_e");
  EXPECT_NEAR(problem.input_noise_rms()[de], rms, 0.15 * rms);
  EXPECT_EQ(problem.num_input_noise_draws(), 4);
  // A draw is the same every time, and differs from the noise-free residuals.
  const MultiManeuverEstimate e = problem.InitialEstimate();
  ManeuverResiduals r0, r1, r2;
  ASSERT_TRUE(problem.Evaluate(0, e.global, e.local[0], false, &r0));
  ASSERT_TRUE(problem.EvaluateWithInputNoise(0, 2, e.global, e.local[0], &r1));
  ASSERT_TRUE(problem.EvaluateWithInputNoise(0, 2, e.global, e.local[0], &r2));
  EXPECT_EQ(r1.residuals, r2.residuals);
  EXPECT_GT((r1.residuals - r0.residuals).cwiseAbs().maxCoeff(), 1e-6);
}

}  // namespace
}  // namespace aeroid
