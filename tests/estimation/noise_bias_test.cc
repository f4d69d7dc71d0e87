// The noise bias (estimation/noise_bias.h) on a regression with a noisy
// regressor and an intercept per maneuver, where each refit on the data
// with noise added has a closed form: the estimated bias against those
// refits, its covariance against the pairs' scatter, and the attenuation it
// removes against the errors-in-variables formula.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "estimation/multi_maneuver_lm.h"
#include "estimation/noise_bias.h"

namespace aeroid {
namespace {

// y_ki = a_k + theta x_ki + e, the regressor measured as x_meas = x + u:
// one global theta, one local a_k per maneuver. Added noise: draw `draw`
// of rms sigma_u on x_meas and sigma_e on y, times `sign`.
class NoisyRegressor final : public MultiManeuverProblem {
 public:
  std::vector<Eigen::VectorXd> x_meas, y;
  double sigma_u = 0.0, sigma_e = 0.0;
  int num_global() const override { return 1; }
  int num_maneuvers() const override { return static_cast<int>(y.size()); }
  int num_local(int) const override { return 1; }
  bool Evaluate(int k, const Eigen::VectorXd& g, const Eigen::VectorXd& l, bool jac,
                ManeuverResiduals* out) const override {
    return Residuals(x_meas[k], y[k], g, l, jac, out);
  }
  bool has_added_noise() const override { return true; }
  bool EvaluateWithAddedNoise(int k, int draw, double sign, bool jac, const Eigen::VectorXd& g,
                              const Eigen::VectorXd& l, ManeuverResiduals* out) const override {
    Eigen::VectorXd x, yy;
    Noisy(k, draw, sign, &x, &yy);
    return Residuals(x, yy, g, l, jac, out);
  }
  // The data of maneuver k with that draw added.
  void Noisy(int k, int draw, double sign, Eigen::VectorXd* x, Eigen::VectorXd* yy) const {
    std::mt19937_64 rng(1000 * draw + k);
    std::normal_distribution<double> n(0.0, 1.0);
    *x = x_meas[k];
    *yy = y[k];
    for (Eigen::Index i = 0; i < x->size(); ++i) {
      (*x)[i] += sign * sigma_u * n(rng);
      (*yy)[i] += sign * sigma_e * n(rng);
    }
  }

 private:
  static bool Residuals(const Eigen::VectorXd& x, const Eigen::VectorXd& yy,
                        const Eigen::VectorXd& g, const Eigen::VectorXd& l, bool jac,
                        ManeuverResiduals* out) {
    out->residuals = (l[0] + g[0] * x.array() - yy.array()).matrix();
    if (jac) {
      out->jac_global = x;
      out->jac_local = Eigen::MatrixXd::Ones(x.size(), 1);
    }
    out->channels_per_sample = 1;
    out->measured.assign(x.size(), true);
    return true;
  }
};

// The least-squares theta of the regression with an intercept per maneuver
// (each maneuver's means removed): the independent reference.
double ClosedFormTheta(const std::vector<Eigen::VectorXd>& x, const std::vector<Eigen::VectorXd>& y) {
  double sxy = 0.0, sxx = 0.0;
  for (size_t k = 0; k < x.size(); ++k) {
    const Eigen::ArrayXd dx = x[k].array() - x[k].mean(), dy = y[k].array() - y[k].mean();
    sxy += (dx * dy).sum();
    sxx += (dx * dx).sum();
  }
  return sxy / sxx;
}

NoisyRegressor MakeProblem(double theta, double sigma_x, double sigma_u, int maneuvers, int n) {
  NoisyRegressor p;
  p.sigma_u = sigma_u;
  p.sigma_e = 0.05;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> z(0.0, 1.0);
  for (int k = 0; k < maneuvers; ++k) {
    Eigen::VectorXd x(n), xm(n), y(n);
    for (int i = 0; i < n; ++i) {
      x[i] = sigma_x * z(rng);
      xm[i] = x[i] + sigma_u * z(rng);
      y[i] = 0.3 * k + theta * x[i] + p.sigma_e * z(rng);
    }
    p.x_meas.push_back(xm);
    p.y.push_back(y);
  }
  return p;
}

MultiManeuverEstimate Fitted(const NoisyRegressor& p) {
  MultiManeuverEstimate e;
  const double theta = ClosedFormTheta(p.x_meas, p.y);
  e.global = Eigen::VectorXd::Constant(1, theta);
  for (int k = 0; k < p.num_maneuvers(); ++k)
    e.local.push_back(Eigen::VectorXd::Constant(1, p.y[k].mean() - theta * p.x_meas[k].mean()));
  return e;
}

TEST(NoiseBias, IsTheMeanMoveOfRefitsOnTheDataWithTheNoiseAddedInAntitheticPairs) {
  const NoisyRegressor p = MakeProblem(2.0, 1.0, 0.3, 4, 200);
  const MultiManeuverEstimate e = Fitted(p);
  const int pairs = 3;
  const NoiseBias b = EstimateNoiseBias(p, e, pairs, 1);
  ASSERT_EQ(b.pairs, pairs) << b.message;
  // Each refit is linear least squares, so one Gauss-Newton step reaches it.
  std::vector<double> pair_move(pairs, 0.0);
  std::vector<std::vector<double>> pair_local(pairs, std::vector<double>(4, 0.0));
  for (int j = 0; j < pairs; ++j)
    for (double sign : {+1.0, -1.0}) {
      std::vector<Eigen::VectorXd> x(4), y(4);
      for (int k = 0; k < 4; ++k) p.Noisy(k, j, sign, &x[k], &y[k]);
      const double theta = ClosedFormTheta(x, y);
      pair_move[j] += 0.5 * (theta - e.global[0]);
      for (int k = 0; k < 4; ++k)
        pair_local[j][k] += 0.5 * ((y[k].mean() - theta * x[k].mean()) - e.local[k][0]);
    }
  double mean = 0.0;
  for (double d : pair_move) mean += d / pairs;
  EXPECT_NEAR(b.global[0], mean, 1e-12);
  for (int k = 0; k < 4; ++k) {
    double ml = 0.0;
    for (int j = 0; j < pairs; ++j) ml += pair_local[j][k] / pairs;
    EXPECT_NEAR(b.local[k][0], ml, 1e-12) << "maneuver " << k;
  }
  double scatter = 0.0;
  for (double d : pair_move) scatter += (d - mean) * (d - mean);
  EXPECT_NEAR(b.covariance(0, 0), scatter / ((pairs - 1) * pairs), 1e-15);
  // The refits attenuate theta further (noisier regressor): the bias is
  // negative, as the estimate's own.
  EXPECT_LT(b.global[0], 0.0);
}

TEST(NoiseBias, RemovesMostOfTheAttenuationOfANoisyRegressor) {
  // Errors in variables: theta_hat ~ theta sx^2 / (sx^2 + su^2), 9 % low
  // here; the linear extrapolation leaves theta (sx^2 + 3 su^2) sx^2 /
  // ((sx^2 + su^2)(sx^2 + 2 su^2)), 1.5 % low.
  const double theta = 2.0, sx = 1.0, su = std::sqrt(0.1);
  const NoisyRegressor p = MakeProblem(theta, sx, su, 20, 2000);
  const MultiManeuverEstimate e = Fitted(p);
  const double s = sx * sx, u = su * su;
  EXPECT_NEAR(e.global[0], theta * s / (s + u), 0.01);
  const NoiseBias b = EstimateNoiseBias(p, e, 4, 2);
  ASSERT_EQ(b.pairs, 4);
  const double corrected = e.global[0] - b.global[0];
  EXPECT_NEAR(corrected, theta * (s + 3 * u) * s / ((s + u) * (s + 2 * u)), 0.01);
  EXPECT_LT(std::abs(corrected - theta), std::abs(e.global[0] - theta) / 4);
}

TEST(NoiseBias, EstimatesNothingWithoutPairsOrWithoutAWayToAddNoise) {
  NoisyRegressor p = MakeProblem(2.0, 1.0, 0.3, 2, 50);
  const MultiManeuverEstimate e = Fitted(p);
  const NoiseBias none = EstimateNoiseBias(p, e, 0, 1);
  EXPECT_EQ(none.pairs, 0);
  EXPECT_EQ(none.global[0], 0.0);
  EXPECT_TRUE(none.message.empty());

  // A problem that cannot add noise (the base class's default).
  class Plain final : public MultiManeuverProblem {
   public:
    explicit Plain(const NoisyRegressor& p) : p_(p) {}
    int num_global() const override { return 1; }
    int num_maneuvers() const override { return p_.num_maneuvers(); }
    int num_local(int) const override { return 1; }
    bool Evaluate(int k, const Eigen::VectorXd& g, const Eigen::VectorXd& l, bool jac,
                  ManeuverResiduals* out) const override {
      return p_.Evaluate(k, g, l, jac, out);
    }

   private:
    const NoisyRegressor& p_;
  } plain(p);
  const NoiseBias b = EstimateNoiseBias(plain, e, 2, 1);
  EXPECT_EQ(b.pairs, 0);
  EXPECT_EQ(b.global[0], 0.0);
  EXPECT_NE(b.message.find("cannot add noise"), std::string::npos) << b.message;

  // A fixed global gets no bias.
  MultiManeuverEstimate fixed = e;
  fixed.global_fixed = {true};
  EXPECT_EQ(EstimateNoiseBias(p, fixed, 2, 1).global[0], 0.0);
}

}  // namespace
}  // namespace aeroid
