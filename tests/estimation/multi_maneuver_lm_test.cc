// The multi-maneuver LM against an independent reference (Ceres on the same
// problem with all parameters joint), closed-form covariance of a linear
// problem, thread-count determinism, bounds, fixed parameters, divergence.
#include "estimation/multi_maneuver_lm.h"

#include <atomic>
#include <random>

#include <ceres/ceres.h>
#include <gtest/gtest.h>

namespace aeroid {
namespace {

// y_ki = A_k exp(-theta0 t_i) + theta1 sin(2 t_i) + c_k + noise: globals theta,
// locals (A_k, c_k) per maneuver.
struct DecayData {
  std::vector<Eigen::VectorXd> t, y;
};

DecayData MakeDecay(int maneuvers, int samples, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, noise);
  DecayData d;
  for (int k = 0; k < maneuvers; ++k) {
    Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(samples, 0.0, 5.0), y(samples);
    const double a = 1.0 + 0.3 * k, c = -0.2 + 0.1 * k;
    for (int i = 0; i < samples; ++i)
      y[i] = a * std::exp(-0.7 * t[i]) + 0.4 * std::sin(2 * t[i]) + c + n(rng);
    d.t.push_back(t);
    d.y.push_back(y);
  }
  return d;
}

class DecayProblem : public MultiManeuverProblem {
 public:
  explicit DecayProblem(DecayData d, double weight = 1.0) : d_(std::move(d)), w_(weight) {}
  int num_global() const override { return 2; }
  int num_maneuvers() const override { return static_cast<int>(d_.t.size()); }
  int num_local(int) const override { return 2; }
  bool Evaluate(int k, const Eigen::VectorXd& g, const Eigen::VectorXd& l, bool jac,
                ManeuverResiduals* out) const override {
    if (g[0] < -0.5) return false;  // "departure": the model blows up
    const auto& t = d_.t[k];
    const auto& y = d_.y[k];
    const int n = static_cast<int>(t.size());
    out->residuals.resize(n);
    if (jac) out->jac_global.resize(n, 2), out->jac_local.resize(n, 2);
    for (int i = 0; i < n; ++i) {
      const double e = std::exp(-g[0] * t[i]);
      out->residuals[i] = (l[0] * e + g[1] * std::sin(2 * t[i]) + l[1] - y[i]) / w_;
      if (!jac) continue;
      out->jac_global(i, 0) = -l[0] * t[i] * e / w_;
      out->jac_global(i, 1) = std::sin(2 * t[i]) / w_;
      out->jac_local(i, 0) = e / w_;
      out->jac_local(i, 1) = 1.0 / w_;
    }
    return true;
  }
  const DecayData& data() const { return d_; }

 private:
  DecayData d_;
  double w_;
};

struct CeresDecayResidual {
  double t, y;
  template <typename T>
  bool operator()(const T* g, const T* l, T* r) const {
    r[0] = l[0] * exp(-g[0] * t) + g[1] * sin(2.0 * t) + l[1] - y;
    return true;
  }
};

MultiManeuverEstimate StartPoint(const MultiManeuverProblem& p) {
  MultiManeuverEstimate e = ZeroEstimate(p);
  e.global << 0.2, 0.0;
  for (auto& l : e.local) l << 1.0, 0.0;
  return e;
}

TEST(SolveMultiManeuver, ReachesTheSameOptimumAsCeresOnTheJointProblem) {
  DecayProblem problem(MakeDecay(6, 120, 0.02, 1));
  MultiManeuverEstimate est = StartPoint(problem);
  LmOptions options;
  options.function_tolerance = 1e-14;
  LmSummary summary = SolveMultiManeuver(problem, options, &est);
  ASSERT_EQ(summary.termination, LmTermination::kConverged) << summary.BriefReport();

  double g[2] = {0.2, 0.0};
  std::vector<std::array<double, 2>> l(6, {1.0, 0.0});
  ceres::Problem cp;
  for (int k = 0; k < 6; ++k)
    for (int i = 0; i < problem.data().t[k].size(); ++i)
      cp.AddResidualBlock(
          new ceres::AutoDiffCostFunction<CeresDecayResidual, 1, 2, 2>(
              new CeresDecayResidual{problem.data().t[k][i], problem.data().y[k][i]}),
          nullptr, g, l[k].data());
  ceres::Solver::Options co;
  co.function_tolerance = 1e-15;
  co.gradient_tolerance = 1e-15;
  co.parameter_tolerance = 1e-15;
  co.max_num_iterations = 200;
  ceres::Solver::Summary cs;
  ceres::Solve(co, &cp, &cs);
  EXPECT_NEAR(est.global[0], g[0], 1e-8);
  EXPECT_NEAR(est.global[1], g[1], 1e-8);
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(est.local[k][0], l[k][0], 1e-7);
    EXPECT_NEAR(est.local[k][1], l[k][1], 1e-7);
  }
  EXPECT_NEAR(summary.final_cost, cs.final_cost, 1e-10 * cs.final_cost + 1e-14);
  EXPECT_NEAR(est.global[0], 0.7, 0.02);
}

TEST(SolveMultiManeuver, GivesBitwiseIdenticalResultsOnOneAndTwoThreads) {
  DecayProblem problem(MakeDecay(40, 200, 0.05, 2));
  MultiManeuverEstimate a = StartPoint(problem), b = StartPoint(problem);
  LmOptions options;
  options.num_threads = 1;
  LmSummary sa = SolveMultiManeuver(problem, options, &a);
  options.num_threads = 2;
  LmSummary sb = SolveMultiManeuver(problem, options, &b);
  EXPECT_EQ(sa.final_cost, sb.final_cost);
  EXPECT_EQ(sa.iterations, sb.iterations);
  for (int i = 0; i < 2; ++i) EXPECT_EQ(a.global[i], b.global[i]);
  for (int k = 0; k < 40; ++k) EXPECT_TRUE(a.local[k] == b.local[k]) << k;
}

TEST(SolveMultiManeuver, KeepsABoundedParameterInsideItsBoxAndFixedOnesUntouched) {
  DecayProblem problem(MakeDecay(4, 100, 0.01, 3));
  MultiManeuverEstimate est = StartPoint(problem);
  est.global_lower = Eigen::Vector2d(0.0, -INFINITY);
  est.global_upper = Eigen::Vector2d(0.5, INFINITY);  // truth 0.7 lies outside
  est.local_fixed.assign(4, {false, false});
  est.local_fixed[2][1] = true;
  est.local[2][1] = 0.123;
  LmSummary s = SolveMultiManeuver(problem, LmOptions{}, &est);
  EXPECT_NE(s.termination, LmTermination::kFailed) << s.BriefReport();
  EXPECT_DOUBLE_EQ(est.global[0], 0.5);
  EXPECT_EQ(est.local[2][1], 0.123);
}

// Wraps a problem so that its first `failures` trial (cost-only) evaluations
// of maneuver 0 diverge, as a simulation departing for a bad trial step would.
class FlakyProblem : public DecayProblem {
 public:
  FlakyProblem(DecayData d, int failures) : DecayProblem(std::move(d)), failures_(failures) {}
  bool Evaluate(int k, const Eigen::VectorXd& g, const Eigen::VectorXd& l, bool jac,
                ManeuverResiduals* out) const override {
    if (k == 0 && !jac && failures_ > 0) {
      --failures_;
      return false;
    }
    return DecayProblem::Evaluate(k, g, l, jac, out);
  }

 private:
  mutable std::atomic<int> failures_;
};

TEST(SolveMultiManeuver, RejectsTrialStepsWhoseSimulationDivergesAndStillConverges) {
  FlakyProblem problem(MakeDecay(3, 100, 0.01, 4), 3);
  MultiManeuverEstimate est = StartPoint(problem);
  LmSummary s = SolveMultiManeuver(problem, LmOptions{}, &est);
  EXPECT_EQ(s.termination, LmTermination::kConverged) << s.BriefReport();
  EXPECT_EQ(s.diverged_evaluations, 3);
  EXPECT_GE(s.history.at(0).rejected_steps, 3);
  EXPECT_NEAR(est.global[0], 0.7, 0.02);
}

TEST(SolveMultiManeuver, FailsWithAMessageWhenEveryManeuverDivergesAtTheStart) {
  DecayProblem problem(MakeDecay(3, 100, 0.01, 4));
  MultiManeuverEstimate bad = StartPoint(problem);
  bad.global[0] = -1.0;
  LmSummary s = SolveMultiManeuver(problem, LmOptions{}, &bad);
  EXPECT_EQ(s.termination, LmTermination::kFailed);
  EXPECT_EQ(s.failed_maneuvers.size(), 3u);
  EXPECT_NE(s.BriefReport().find("diverged"), std::string::npos);
}

// Counts the evaluations with Jacobians, the costly kind.
class CountingProblem : public DecayProblem {
 public:
  using DecayProblem::DecayProblem;
  bool Evaluate(int k, const Eigen::VectorXd& g, const Eigen::VectorXd& l, bool jac,
                ManeuverResiduals* out) const override {
    if (jac) ++jacobian_evaluations_;
    return DecayProblem::Evaluate(k, g, l, jac, out);
  }
  int jacobian_evaluations() const { return jacobian_evaluations_; }

 private:
  mutable std::atomic<int> jacobian_evaluations_{0};
};

TEST(SolveMultiManeuver, EvaluatesNoJacobiansAtThePointWhereTheCostStopsDecreasing) {
  // One Jacobian per maneuver at the start and after each accepted step but
  // the last: the step that meets the cost tolerance ends the search, and
  // the Jacobians there would be thrown away. The optimum is the same as
  // with them (against Ceres above), and the cost is the trial's.
  CountingProblem problem(MakeDecay(5, 100, 0.02, 5));
  MultiManeuverEstimate est = StartPoint(problem);
  const LmSummary s = SolveMultiManeuver(problem, LmOptions{}, &est);
  ASSERT_EQ(s.termination, LmTermination::kConverged) << s.BriefReport();
  ASSERT_EQ(s.message, "relative cost decrease below tolerance");
  ASSERT_GE(s.iterations, 2);
  EXPECT_EQ(problem.jacobian_evaluations(), 5 * s.iterations);
  double cost = 0.0;
  for (int k = 0; k < 5; ++k) {
    ManeuverResiduals r;
    ASSERT_TRUE(problem.Evaluate(k, est.global, est.local[k], false, &r));
    cost += 0.5 * r.residuals.squaredNorm();
  }
  EXPECT_DOUBLE_EQ(s.final_cost, cost);
  EXPECT_EQ(s.history.back().cost, s.final_cost);
  EXPECT_EQ(s.num_residuals, 500);
}

// Linear problem y = X theta + Z_k c_k: the bound must equal sqrt(diag((X'X - ...)^-1))
// computed densely on the joint design matrix.
class LinearProblem : public MultiManeuverProblem {
 public:
  LinearProblem(std::vector<Eigen::MatrixXd> xg, std::vector<Eigen::MatrixXd> xl,
                std::vector<Eigen::VectorXd> y)
      : xg_(std::move(xg)), xl_(std::move(xl)), y_(std::move(y)) {}
  int num_global() const override { return static_cast<int>(xg_[0].cols()); }
  int num_maneuvers() const override { return static_cast<int>(xg_.size()); }
  int num_local(int k) const override { return static_cast<int>(xl_[k].cols()); }
  bool Evaluate(int k, const Eigen::VectorXd& g, const Eigen::VectorXd& l, bool jac,
                ManeuverResiduals* out) const override {
    out->residuals = xg_[k] * g + xl_[k] * l - y_[k];
    if (jac) out->jac_global = xg_[k], out->jac_local = xl_[k];
    return true;
  }
  std::vector<Eigen::MatrixXd> xg_, xl_;
  std::vector<Eigen::VectorXd> y_;
};

TEST(ComputeParameterStatistics, MatchesTheDenseJointCovarianceOfALinearProblem) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Eigen::MatrixXd> xg, xl;
  std::vector<Eigen::VectorXd> y;
  for (int k = 0; k < 5; ++k) {
    Eigen::MatrixXd a(50, 3), b(50, 2);
    Eigen::VectorXd v(50);
    for (int i = 0; i < 50; ++i) {
      for (int j = 0; j < 3; ++j) a(i, j) = n(rng);
      b(i, 0) = 1.0, b(i, 1) = i / 50.0;
      v[i] = n(rng);
    }
    xg.push_back(a), xl.push_back(b), y.push_back(v);
  }
  LinearProblem problem(xg, xl, y);
  MultiManeuverEstimate est = ZeroEstimate(problem);
  SolveMultiManeuver(problem, LmOptions{}, &est);
  ParameterStatistics st = ComputeParameterStatistics(problem, est, LmOptions{});
  Eigen::MatrixXd joint = Eigen::MatrixXd::Zero(250, 3 + 10);
  for (int k = 0; k < 5; ++k) {
    joint.block(50 * k, 0, 50, 3) = xg[k];
    joint.block(50 * k, 3 + 2 * k, 50, 2) = xl[k];
  }
  Eigen::MatrixXd cov = (joint.transpose() * joint).inverse();
  EXPECT_GT(st.residual_variance, 0.5);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(st.crlb_white[i], std::sqrt(st.residual_variance * cov(i, i)), 1e-10);
  EXPECT_NEAR(st.correlation(0, 1), cov(0, 1) / std::sqrt(cov(0, 0) * cov(1, 1)), 1e-10);
  EXPECT_EQ(st.rank, 3);
  EXPECT_TRUE(st.unidentifiable.empty());
}

TEST(ComputeParameterStatistics, ReportsGlobalsTheDataCannotSeparateAsUnidentifiable) {
  std::mt19937 rng(6);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Eigen::MatrixXd> xg, xl;
  std::vector<Eigen::VectorXd> y;
  for (int k = 0; k < 3; ++k) {
    Eigen::MatrixXd a(40, 3), b(40, 0);
    Eigen::VectorXd v(40);
    for (int i = 0; i < 40; ++i) {
      a(i, 0) = n(rng);
      a(i, 1) = a(i, 0);  // columns 0 and 1 enter only as a sum
      a(i, 2) = n(rng);
      v[i] = n(rng);
    }
    xg.push_back(a), xl.push_back(b), y.push_back(v);
  }
  LinearProblem problem(xg, xl, y);
  MultiManeuverEstimate est = ZeroEstimate(problem);
  SolveMultiManeuver(problem, LmOptions{}, &est);
  ParameterStatistics st = ComputeParameterStatistics(problem, est, LmOptions{});
  EXPECT_EQ(st.rank, 2);
  EXPECT_EQ(st.unidentifiable, (std::vector<int>{0, 1}));
  EXPECT_TRUE(std::isinf(st.crlb_white[0]));
  EXPECT_TRUE(std::isinf(st.crlb_colored[0]));
  EXPECT_TRUE(std::isfinite(st.crlb_white[2]));
  EXPECT_TRUE(std::isfinite(st.crlb_colored[2]));
}

}  // namespace
}  // namespace aeroid
