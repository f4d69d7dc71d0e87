// AeroProblem keeps each maneuver's last evaluation unweighted
// (estimation/evaluation_memo.h) and answers a second request at the same
// point from it: the answer must be the bits a fresh simulation gives under
// the weights of the time of asking, and any change of the values or of tau
// must simulate again. The first evaluation's residuals are kept too, for
// the stage's a priori fit at the start after the whole fit.
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include <gtest/gtest.h>

#include "estimation/aero_problem.h"
#include "estimation/aero_test_case.h"

namespace aeroid {
namespace {

bool SameBits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && (a.array() == b.array()).all();
}

struct Case {
  std::vector<Maneuver> maneuvers = testing_aero::SyntheticArchive(1, 4.0);
  AeroProblemConfig config;
  Case() {
    // qdot with a bias column: the filter's one row that adds a constant
    // before the weighting.
    config.outputs = {"airspeed", "alpha", "q", "theta", "qdot", "az"};
    config.output_biases = {"qdot", "alpha"};
    config.initial_states = {"w", "q"};
  }
  std::map<std::string, double> Weights(double scale) const {
    std::map<std::string, double> w = ChannelWeights(maneuvers, config, {});
    double f = scale;
    for (auto& [channel, rms] : w) rms *= (f *= 1.37);  // a different factor per channel
    return w;
  }
  std::unique_ptr<AeroProblem> Problem(const std::map<std::string, double>& weights) const {
    const Aircraft ac = testing_aero::Baseline();
    std::vector<FilterData> data = {MakeFilterData(maneuvers[0], ac, config, weights)};
    return std::make_unique<AeroProblem>(ac, testing_aero::StructureWithZeros(), std::move(data),
                                         config);
  }
};

void ExpectSameBits(const ManeuverResiduals& a, const ManeuverResiduals& b) {
  EXPECT_TRUE(SameBits(a.residuals, b.residuals));
  EXPECT_TRUE(SameBits(a.jac_global, b.jac_global));
  EXPECT_TRUE(SameBits(a.jac_local, b.jac_local));
  EXPECT_EQ(a.measured, b.measured);
  EXPECT_EQ(a.channels_per_sample, b.channels_per_sample);
}

TEST(AeroProblemMemo, AnswersTheSamePointUnderNewWeightsWithTheBitsOfAFreshSimulation) {
  const Case c;
  const auto before = c.Weights(1.0), after = c.Weights(0.5);
  auto kept = c.Problem(before);
  ASSERT_TRUE(kept->KeepsJacobians());
  MultiManeuverEstimate e = kept->InitialEstimate();
  e.global[0] = 0.01;  // a point of its own, not only zeros
  e.local[0] << 0.1, -0.002, 0.003, 0.001;
  ManeuverResiduals first;
  ASSERT_TRUE(kept->Evaluate(0, e.global, e.local[0], true, &first));
  kept->SetWeights(after);
  ManeuverResiduals again, residuals_only;
  ASSERT_TRUE(kept->Evaluate(0, e.global, e.local[0], true, &again));
  ASSERT_TRUE(kept->Evaluate(0, e.global, e.local[0], false, &residuals_only));

  // A fresh problem built with the new weights, simulating once. The
  // residual request is answered from the evaluation with Jacobians: its
  // residuals, which can differ in the last bits from a residual-only
  // simulation's (the dynamics round differently with autodiff).
  ManeuverResiduals fresh;
  ASSERT_TRUE(c.Problem(after)->Evaluate(0, e.global, e.local[0], true, &fresh));
  ExpectSameBits(again, fresh);
  EXPECT_TRUE(SameBits(residuals_only.residuals, fresh.residuals));
  EXPECT_EQ(residuals_only.jac_global.size(), 0);
  ManeuverResiduals fresh_residuals;
  ASSERT_TRUE(c.Problem(after)->Evaluate(0, e.global, e.local[0], false, &fresh_residuals));
  EXPECT_LT((residuals_only.residuals - fresh_residuals.residuals).cwiseAbs().maxCoeff(),
            1e-9 * fresh_residuals.residuals.cwiseAbs().maxCoeff());
  // And the weights did change the answer.
  EXPECT_FALSE(SameBits(first.residuals, again.residuals));
  EXPECT_FALSE(SameBits(first.jac_global, again.jac_global));
}

TEST(AeroProblemMemo, SimulatesAgainWhenAValueOrTheTauChanges) {
  const Case c;
  const auto w = c.Weights(1.0);
  auto kept = c.Problem(w);
  MultiManeuverEstimate e = kept->InitialEstimate();
  ManeuverResiduals at_start, moved, moved_local, other_tau;
  ASSERT_TRUE(kept->Evaluate(0, e.global, e.local[0], true, &at_start));
  Eigen::VectorXd g = e.global;
  g[3] += 1e-3;  // CD0
  ASSERT_TRUE(kept->Evaluate(0, g, e.local[0], true, &moved));
  Eigen::VectorXd l = e.local[0];
  l[0] += 0.05;
  ASSERT_TRUE(kept->Evaluate(0, g, l, false, &moved_local));
  kept->SetTau(0.5);
  ASSERT_TRUE(kept->Evaluate(0, g, l, true, &other_tau));

  ManeuverResiduals fresh_moved, fresh_local, fresh_tau;
  ASSERT_TRUE(c.Problem(w)->Evaluate(0, g, e.local[0], true, &fresh_moved));
  ASSERT_TRUE(c.Problem(w)->Evaluate(0, g, l, false, &fresh_local));
  auto at_tau = c.Problem(w);
  at_tau->SetTau(0.5);
  ASSERT_TRUE(at_tau->Evaluate(0, g, l, true, &fresh_tau));
  ExpectSameBits(moved, fresh_moved);
  ExpectSameBits(moved_local, fresh_local);
  ExpectSameBits(other_tau, fresh_tau);
  EXPECT_FALSE(SameBits(at_start.residuals, moved.residuals));
  EXPECT_FALSE(SameBits(moved.residuals.head(moved_local.residuals.size()), moved_local.residuals));
  EXPECT_FALSE(SameBits(fresh_local.residuals, other_tau.residuals));
}

TEST(AeroProblemMemo, AnswersTheStartAfterOtherPointsFromItsFirstEvaluation) {
  const Case c;
  const auto w = c.Weights(1.0), later = c.Weights(0.5);
  auto kept = c.Problem(w);
  MultiManeuverEstimate e = kept->InitialEstimate();
  ManeuverResiduals start, moved, start_again, start_with_jacobians, start_other_tau;
  ASSERT_TRUE(kept->Evaluate(0, e.global, e.local[0], true, &start));
  Eigen::VectorXd g = e.global;
  g[3] += 1e-3;  // CD0
  ASSERT_TRUE(kept->Evaluate(0, g, e.local[0], true, &moved));
  kept->SetWeights(later);
  // The start's residuals, under the weights of the time of asking: the
  // first evaluation's bits, with no filter run.
  const int64_t runs = kept->num_filter_runs();
  EXPECT_EQ(runs, 2);
  ASSERT_TRUE(kept->Evaluate(0, e.global, e.local[0], false, &start_again));
  EXPECT_EQ(kept->num_filter_runs(), runs);
  ManeuverResiduals fresh;
  ASSERT_TRUE(c.Problem(later)->Evaluate(0, e.global, e.local[0], true, &fresh));
  EXPECT_TRUE(SameBits(start_again.residuals, fresh.residuals));
  EXPECT_EQ(start_again.jac_global.size(), 0);
  EXPECT_EQ(start_again.measured, fresh.measured);
  // Jacobians at the start, or the start at another tau, are simulated.
  ASSERT_TRUE(kept->Evaluate(0, e.global, e.local[0], true, &start_with_jacobians));
  ExpectSameBits(start_with_jacobians, fresh);
  EXPECT_EQ(kept->num_filter_runs(), runs + 1);
  kept->SetTau(0.5);
  ASSERT_TRUE(kept->Evaluate(0, e.global, e.local[0], false, &start_other_tau));
  auto at_tau = c.Problem(later);
  at_tau->SetTau(0.5);
  ManeuverResiduals fresh_tau;
  ASSERT_TRUE(at_tau->Evaluate(0, e.global, e.local[0], false, &fresh_tau));
  EXPECT_TRUE(SameBits(start_other_tau.residuals, fresh_tau.residuals));
  EXPECT_FALSE(SameBits(start_other_tau.residuals, start_again.residuals));
}

}  // namespace
}  // namespace aeroid
