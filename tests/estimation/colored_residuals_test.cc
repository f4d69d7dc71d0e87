// The coloured-residual (Morelli-Klein) bounds against independent
// references: the direct O(N^2) double sum over samples and lags, the dense
// joint formula with every local parameter in the matrix, and the closed-form
// covariance of least squares under AR(1) noise checked by Monte Carlo.
// Also: only real measurements count in N, and thread-count determinism.
#include "estimation/colored_residuals.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/LU>

#include "estimation/multi_maneuver_lm.h"

namespace aeroid {
namespace {

// The biased autocorrelation of one channel by the direct sum.
Eigen::VectorXd DirectAutocorrelation(const Eigen::VectorXd& v, int count) {
  const int n = static_cast<int>(v.size());
  Eigen::VectorXd r = Eigen::VectorXd::Zero(n);
  for (int tau = 0; tau < n; ++tau)
    for (int i = 0; i + tau < n; ++i) r[tau] += v[i] * v[i + tau] / count;
  return r;
}

// sum_c sum_d sum_i sum_j J(i,c)' R_cd(j - i) J(j,d) by the direct double
// sum, R_cd(tau) = 1/sqrt(n_c n_d) sum_s v_c(s) v_d(s + tau) for every lag.
Eigen::MatrixXd DirectMiddle(const Eigen::VectorXd& res, int channels,
                             const std::vector<bool>& measured, const Eigen::MatrixXd& jac) {
  const int n = static_cast<int>(res.size()) / channels, q = static_cast<int>(jac.cols());
  std::vector<Eigen::VectorXd> v(channels, Eigen::VectorXd::Zero(n));
  std::vector<Eigen::MatrixXd> jc(channels, Eigen::MatrixXd::Zero(n, q));
  std::vector<int> count(channels, 0);
  for (int c = 0; c < channels; ++c)
    for (int i = 0; i < n; ++i) {
      const int row = i * channels + c;
      if (!(measured.empty() || measured[row])) continue;
      ++count[c];
      v[c][i] = res[row];
      jc[c].row(i) = jac.row(row);
    }
  Eigen::MatrixXd mid = Eigen::MatrixXd::Zero(q, q);
  for (int c = 0; c < channels; ++c)
    for (int d = 0; d < channels; ++d) {
      if (count[c] == 0 || count[d] == 0) continue;
      const double norm = std::sqrt(static_cast<double>(count[c]) * count[d]);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          double r = 0.0;  // R_cd(j - i)
          for (int s = 0; s < n; ++s)
            if (s + j - i >= 0 && s + j - i < n) r += v[c][s] * v[d][s + j - i];
          mid += jc[c].row(i).transpose() * (r / norm) * jc[d].row(j);
        }
    }
  return mid;
}

TEST(ColoredResidualMiddle, EqualsTheDirectDoubleSumOverSamplesAndLags) {
  std::mt19937 rng(3);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int n : {1, 2, 7, 37, 50}) {
    const int channels = 3, q = 4;
    Eigen::VectorXd res(n * channels);
    Eigen::MatrixXd jac(n * channels, q);
    std::vector<bool> measured(n * channels, true);
    double ar = 0.0;
    for (int row = 0; row < n * channels; ++row) {
      ar = 0.7 * ar + gauss(rng);
      res[row] = ar;
      for (int j = 0; j < q; ++j) jac(row, j) = gauss(rng);
      if (row % 5 == 3) measured[row] = false, res[row] = 0.0;  // missing samples
    }
    const Eigen::MatrixXd fast = ColoredResidualMiddle(res, channels, measured, jac);
    const Eigen::MatrixXd direct = DirectMiddle(res, channels, measured, jac);
    EXPECT_LT((fast - direct).norm(), 1e-10 * (1.0 + direct.norm())) << "N = " << n;
    EXPECT_EQ(fast, fast.transpose());
  }
}

TEST(ResidualAutocorrelation, EqualsTheDirectBiasedSumAtEveryLag) {
  std::mt19937 rng(4);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::VectorXd v(41);
  for (int i = 0; i < v.size(); ++i) v[i] = gauss(rng);
  const Eigen::VectorXd fast = ResidualAutocorrelation(v, 41);
  const Eigen::VectorXd direct = DirectAutocorrelation(v, 41);
  EXPECT_LT((fast - direct).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(fast[0], v.squaredNorm() / 41, 1e-12);
}

TEST(ColoredFftLength, IsAFastSizeWithoutWrapAround) {
  for (int n : {1, 2, 3, 100, 1801, 4501}) {
    const int l = ColoredFftLength(n);
    EXPECT_GE(l, 2 * n - 1);
    EXPECT_EQ(l % 4, 0);
    EXPECT_LT(l, 2 * (2 * n - 1) + 8);
  }
}

// A linear multi-maneuver problem with `channels` outputs per sample, some
// samples missing: residual rows = X_g theta + X_l local - y (zero rows where
// missing, as the real problems give them).
class ChannelProblem : public MultiManeuverProblem {
 public:
  int channels = 2;
  std::vector<Eigen::MatrixXd> xg, xl;
  std::vector<Eigen::VectorXd> y;
  std::vector<std::vector<bool>> measured;
  int num_global() const override { return static_cast<int>(xg[0].cols()); }
  int num_maneuvers() const override { return static_cast<int>(xg.size()); }
  int num_local(int k) const override { return static_cast<int>(xl[k].cols()); }
  bool Evaluate(int k, const Eigen::VectorXd& g, const Eigen::VectorXd& l, bool jac,
                ManeuverResiduals* out) const override {
    out->residuals = xg[k] * g + xl[k] * l - y[k];
    if (jac) out->jac_global = xg[k], out->jac_local = xl[k];
    out->channels_per_sample = channels;
    out->measured = measured[k];
    for (Eigen::Index r = 0; r < out->residuals.size(); ++r) {
      if (measured[k][r]) continue;
      out->residuals[r] = 0.0;
      if (jac) out->jac_global.row(r).setZero(), out->jac_local.row(r).setZero();
    }
    return true;
  }
};

// Smooth random signal: AR(1) with coefficient rho, unit innovations.
Eigen::VectorXd Ar1(int n, double rho, std::mt19937* rng) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::VectorXd x(n);
  double s = gauss(*rng) / std::sqrt(1.0 - rho * rho);
  for (int i = 0; i < n; ++i) x[i] = s, s = rho * s + gauss(*rng);
  return x;
}

ChannelProblem MakeChannelProblem(int maneuvers, int samples, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  ChannelProblem p;
  for (int k = 0; k < maneuvers; ++k) {
    const int rows = samples * p.channels;
    Eigen::MatrixXd a(rows, 3), b(rows, 2);
    Eigen::VectorXd v(rows);
    std::vector<bool> m(rows, true);
    const Eigen::VectorXd s0 = Ar1(samples, 0.9, &rng), s1 = Ar1(samples, 0.6, &rng);
    const Eigen::VectorXd e0 = Ar1(samples, 0.8, &rng), e1 = Ar1(samples, 0.3, &rng);
    for (int i = 0; i < samples; ++i)
      for (int c = 0; c < p.channels; ++c) {
        const int r = i * p.channels + c;
        a(r, 0) = c == 0 ? s0[i] : 0.5 * s1[i];
        a(r, 1) = c == 0 ? s1[i] : s0[i];
        a(r, 2) = gauss(rng);
        b(r, 0) = c == 0 ? 1.0 : 0.0;  // a bias per channel and maneuver
        b(r, 1) = c == 1 ? 1.0 : 0.0;
        v[r] = 0.3 * a(r, 0) - 0.2 * a(r, 1) + 0.1 * (c == 0 ? e0[i] : e1[i]);
        if ((i * 7 + c) % 11 == 0) m[r] = false;
      }
    p.xg.push_back(a), p.xl.push_back(b), p.y.push_back(v), p.measured.push_back(m);
  }
  return p;
}

TEST(ComputeParameterStatistics, ColoredCovarianceEqualsTheDenseJointMorelliKleinFormula) {
  const ChannelProblem problem = MakeChannelProblem(3, 60, 8);
  MultiManeuverEstimate est = ZeroEstimate(problem);
  est.local_fixed.assign(3, {false, false});
  est.local_fixed[2][1] = true;  // one local held: not eliminated, not counted
  SolveMultiManeuver(problem, LmOptions{}, &est);
  const ParameterStatistics st = ComputeParameterStatistics(problem, est, LmOptions{});

  // Every free parameter in one dense Jacobian; the middle matrix from dense
  // Toeplitz blocks of each maneuver's and channel's residual autocorrelation.
  const int ng = 3, rows = 60 * problem.channels;
  std::vector<int> local_col;  // column of each (maneuver, local), -1 if fixed
  int cols = ng;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 2; ++j) local_col.push_back(est.local_fixed[k][j] ? -1 : cols++);
  Eigen::MatrixXd joint = Eigen::MatrixXd::Zero(3 * rows, cols);
  Eigen::MatrixXd mid = Eigen::MatrixXd::Zero(cols, cols);
  int n_meas = 0;
  for (int k = 0; k < 3; ++k) {
    ManeuverResiduals r;
    ASSERT_TRUE(problem.Evaluate(k, est.global, est.local[k], true, &r));
    Eigen::MatrixXd jk = Eigen::MatrixXd::Zero(rows, cols);
    jk.leftCols(ng) = r.jac_global;
    for (int j = 0; j < 2; ++j)
      if (local_col[2 * k + j] >= 0) jk.col(local_col[2 * k + j]) = r.jac_local.col(j);
    joint.middleRows(k * rows, rows) = jk;
    mid += DirectMiddle(r.residuals, problem.channels, r.measured, jk);
    n_meas += r.num_measured();
  }
  const Eigen::MatrixXd m_inv = (joint.transpose() * joint).inverse();
  const double dof = static_cast<double>(n_meas) / (n_meas - cols);
  const Eigen::MatrixXd cov = dof * m_inv * mid * m_inv;
  EXPECT_EQ(st.num_residuals, n_meas);
  EXPECT_EQ(st.num_parameters, cols);
  for (int a = 0; a < ng; ++a) {
    EXPECT_NEAR(st.crlb_colored[a], std::sqrt(cov(a, a)), 1e-9 * std::sqrt(cov(a, a))) << a;
    for (int b = 0; b < ng; ++b)
      EXPECT_NEAR(st.covariance_colored(a, b), cov(a, b), 1e-9 * cov.norm()) << a << "," << b;
  }
}

TEST(ComputeParameterStatistics, CountsOnlyRealMeasurementsInTheResidualVariance) {
  const ChannelProblem problem = MakeChannelProblem(2, 40, 9);
  MultiManeuverEstimate est = ZeroEstimate(problem);
  const LmSummary lm = SolveMultiManeuver(problem, LmOptions{}, &est);
  const ParameterStatistics st = ComputeParameterStatistics(problem, est, LmOptions{});
  int n = 0;
  double sum_sq = 0.0;
  for (int k = 0; k < 2; ++k) {
    for (bool m : problem.measured[k]) n += m;
    ManeuverResiduals r;
    problem.Evaluate(k, est.global, est.local[k], false, &r);
    sum_sq += r.residuals.squaredNorm();
  }
  ASSERT_LT(n, 2 * 40 * problem.channels);  // some samples are missing
  EXPECT_EQ(lm.num_residuals, n);
  EXPECT_EQ(st.num_residuals, n);
  EXPECT_EQ(st.num_parameters, 3 + 2 * 2);
  EXPECT_NEAR(st.residual_variance, sum_sq / (n - 7), 1e-12 * st.residual_variance);
}

TEST(ComputeParameterStatistics, GivesBitwiseIdenticalBoundsOnOneAndTwoThreads) {
  const ChannelProblem problem = MakeChannelProblem(11, 50, 10);  // more than one block of 8
  MultiManeuverEstimate est = ZeroEstimate(problem);
  SolveMultiManeuver(problem, LmOptions{}, &est);
  LmOptions one, two;
  one.num_threads = 1, two.num_threads = 2;
  const ParameterStatistics a = ComputeParameterStatistics(problem, est, one);
  const ParameterStatistics b = ComputeParameterStatistics(problem, est, two);
  EXPECT_EQ(a.crlb_colored, b.crlb_colored);
  EXPECT_EQ(a.crlb_white, b.crlb_white);
  EXPECT_EQ(a.covariance_colored, b.covariance_colored);
}

// y_i = theta0 x0_i + theta1 x1_i + bias_k + e_i over two maneuvers, e AR(1)
// (coefficient phi, stationary variance sigma_e^2), slow regressors. The
// covariance of the least-squares estimate is known in closed form:
//   Cov = S^-1 [sum_k Xt_k' Sigma_k Xt_k] S^-1,  Sigma(i,j) = sigma_e^2 phi^|i-j|,
// Xt the regressors with the bias projected out. The coloured bound of one
// noise realisation must estimate it; the white bound must not.
TEST(ComputeParameterStatistics, ColoredBoundMatchesTheClosedFormCovarianceUnderAr1Noise) {
  const int maneuvers = 2, n = 800;
  const double phi = 0.8, sigma_e = 0.05;
  std::mt19937 rng(21);
  ChannelProblem problem;
  problem.channels = 1;
  for (int k = 0; k < maneuvers; ++k) {
    Eigen::MatrixXd a(n, 2);
    a.col(0) = Ar1(n, 0.95, &rng);
    a.col(1) = Ar1(n, 0.9, &rng);
    problem.xg.push_back(a);
    problem.xl.push_back(Eigen::MatrixXd::Ones(n, 1));
    problem.y.push_back(Eigen::VectorXd::Zero(n));
    problem.measured.push_back(std::vector<bool>(n, true));
  }
  // The closed form.
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(2, 2), mid = Eigen::MatrixXd::Zero(2, 2);
  for (int k = 0; k < maneuvers; ++k) {
    Eigen::MatrixXd xt = problem.xg[k];
    xt.rowwise() -= xt.colwise().mean();  // projected off the bias column
    s += xt.transpose() * xt;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        mid += xt.row(i).transpose() * (sigma_e * sigma_e * std::pow(phi, std::abs(i - j))) *
               xt.row(j);
  }
  const Eigen::MatrixXd truth = s.inverse() * mid * s.inverse();

  // Monte Carlo over noise realisations.
  const Eigen::Vector2d theta(0.3, -0.2);
  const int runs = 150;
  Eigen::Vector2d mean_var_colored = Eigen::Vector2d::Zero(), mean_var_white = mean_var_colored;
  Eigen::Vector2d sum_sq_error = Eigen::Vector2d::Zero();
  int covered_colored = 0, covered_white = 0;
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int run = 0; run < runs; ++run) {
    for (int k = 0; k < maneuvers; ++k) {
      const Eigen::VectorXd e = sigma_e * std::sqrt(1.0 - phi * phi) * Ar1(n, phi, &rng);
      problem.y[k] = problem.xg[k] * theta + Eigen::VectorXd::Constant(n, 0.1 * k) + e;
    }
    MultiManeuverEstimate est = ZeroEstimate(problem);
    SolveMultiManeuver(problem, LmOptions{}, &est);
    const ParameterStatistics st = ComputeParameterStatistics(problem, est, LmOptions{});
    for (int a = 0; a < 2; ++a) {
      const double err = est.global[a] - theta[a];
      sum_sq_error[a] += err * err;
      mean_var_colored[a] += st.crlb_colored[a] * st.crlb_colored[a] / runs;
      mean_var_white[a] += st.crlb_white[a] * st.crlb_white[a] / runs;
      covered_colored += std::abs(err) < 2.0 * st.crlb_colored[a];
      covered_white += std::abs(err) < 2.0 * st.crlb_white[a];
    }
  }
  for (int a = 0; a < 2; ++a) {
    // The closed form is right (Monte Carlo over 150 runs: about +-12 % on a variance).
    EXPECT_NEAR(sum_sq_error[a] / runs / truth(a, a), 1.0, 0.3) << a;
    // The coloured variance estimates it; the white one is several times too small.
    EXPECT_NEAR(mean_var_colored[a] / truth(a, a), 1.0, 0.2) << a;
    EXPECT_LT(mean_var_white[a] / truth(a, a), 0.4) << a;
  }
  // Two coloured bounds cover about 95 % of the errors, two white ones far fewer.
  EXPECT_GT(covered_colored, 0.88 * 2 * runs);
  EXPECT_LT(covered_white, 0.75 * 2 * runs);
}


// Two channels measure the same slow regressor through one common AR(1)
// noise (as one gust moves alpha and the normal acceleration together) plus
// a little independent noise: y_c = theta x + e + w_c. The least-squares
// estimate's variance is that of one channel's, sum_ij x_i Sigma_ij x_j /
// (sum x^2)^2 with Sigma the common noise's covariance: taken channel by
// channel, as if the two noises were independent, the coloured bound would
// be sqrt(2) too small. The cross-channel terms make it right.
TEST(ComputeParameterStatistics, ColoredBoundCountsNoiseSharedByTwoChannels) {
  const int n = 600;
  const double phi = 0.85, sigma_e = 0.05, sigma_w = 0.005;
  std::mt19937 rng(33);
  std::normal_distribution<double> gauss(0.0, 1.0);
  ChannelProblem problem;
  problem.channels = 2;
  const Eigen::VectorXd x = Ar1(n, 0.95, &rng);
  Eigen::MatrixXd a(2 * n, 1);
  for (int i = 0; i < n; ++i) a(2 * i, 0) = a(2 * i + 1, 0) = x[i];
  problem.xg.push_back(a);
  problem.xl.push_back(Eigen::MatrixXd::Zero(2 * n, 0));
  problem.y.push_back(Eigen::VectorXd::Zero(2 * n));
  problem.measured.push_back(std::vector<bool>(2 * n, true));
  double quad = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      quad += x[i] * sigma_e * sigma_e * std::pow(phi, std::abs(i - j)) * x[j];
  const double truth = (quad + 0.5 * sigma_w * sigma_w * x.squaredNorm()) /
                       (x.squaredNorm() * x.squaredNorm());

  const double theta = 0.4;
  const int runs = 150;
  double sum_sq_error = 0.0, mean_var = 0.0;
  int covered = 0;
  for (int run = 0; run < runs; ++run) {
    const Eigen::VectorXd e = sigma_e * std::sqrt(1.0 - phi * phi) * Ar1(n, phi, &rng);
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < 2; ++c) problem.y[0][2 * i + c] = theta * x[i] + e[i] + sigma_w * gauss(rng);
    MultiManeuverEstimate est = ZeroEstimate(problem);
    SolveMultiManeuver(problem, LmOptions{}, &est);
    const ParameterStatistics st = ComputeParameterStatistics(problem, est, LmOptions{});
    const double err = est.global[0] - theta;
    sum_sq_error += err * err;
    mean_var += st.crlb_colored[0] * st.crlb_colored[0] / runs;
    covered += std::abs(err) < 2.0 * st.crlb_colored[0];
  }
  EXPECT_NEAR(sum_sq_error / runs / truth, 1.0, 0.3);  // the closed form is right
  EXPECT_NEAR(mean_var / truth, 1.0, 0.2);             // and the coloured bound holds it
  EXPECT_GT(covered, 0.88 * runs);
}

}  // namespace
}  // namespace aeroid
