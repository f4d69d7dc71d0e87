// The kinematic filter's aerodynamic-force pseudo-measurements
// (estimation/kinematic_force_model.h): the force model's gradients against
// central differences and its least-squares start against a maneuver whose
// forces the model made exactly (the filter's Jet derivatives with the force
// states on: kinematic_problem_test.cc).
#include "estimation/kinematic_force_model.h"

#include <gtest/gtest.h>

#include "core/numeric_diff.h"
#include "estimation/extended_kalman_filter.h"
#include "estimation/kinematic_data.h"
#include "estimation/kinematic_test_case.h"

namespace aeroid {
namespace {

const std::vector<std::string> kAllOutputs = {"airspeed", "alpha", "beta",    "phi",
                                              "theta",    "psi",   "altitude"};

KinematicData SomeData() {
  return KinematicDataFromManeuver(testing_kin::Maneuvers(testing_kin::Config(1), 4.0)[0],
                                   kAllOutputs, false);
}

TEST(KinematicForceModel, GradientsMatchCentralDifferencesOnBothAxes) {
  const KinematicData d = SomeData();
  ASSERT_TRUE(d.has_force[0] && d.has_force[1]);
  const int i = d.n / 2;
  const double rate = 0.13;
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::Matrix<double, kKinForceSlots, 1> c;
    c << -0.3, -7.0, -2.0, 1.5;
    const Eigen::Vector3d va(120.0, 4.0, 9.0);
    Eigen::Vector3d gva;
    Eigen::Matrix<double, kKinForceSlots, 1> gc;
    ForceModel<double>(d, axis, i, va, c.data(), rate, &gva, &gc);
    auto fv = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
      Eigen::VectorXd r(1);
      r[0] = ForceModel<double>(d, axis, i, Eigen::Vector3d(v), c.data(), rate, nullptr, nullptr);
      return r;
    };
    auto fc = [&](const Eigen::VectorXd& cv) -> Eigen::VectorXd {
      Eigen::VectorXd r(1);
      r[0] = ForceModel<double>(d, axis, i, va, cv.data(), rate, nullptr, nullptr);
      return r;
    };
    EXPECT_LT(MaxRelativeError(gva.transpose(), CentralDifferenceJacobian(fv, va)), 1e-7) << axis;
    EXPECT_LT(MaxRelativeError(gc.transpose(), CentralDifferenceJacobian(fc, c)), 1e-7) << axis;
  }
}

TEST(KinematicForceModel, LeastSquaresStartRecoversCoefficientsTheModelMadeExactly) {
  // A simulated maneuver whose normal and side specific force are replaced
  // by the model's own values at its measured air data: the start must be
  // those coefficients (any error in the fit's regressors shows).
  Maneuver m = testing_kin::Maneuvers(testing_kin::Config(1), 6.0)[0];
  KinematicData d0 = KinematicDataFromManeuver(m, kAllOutputs, false);
  // Slots: constant, angle, control, rate.
  const std::array<double, 8> truth = {-0.4, -35.0, -6.0, -2.5, 0.05, -9.0, 1.7, 0.8};
  for (int axis = 0; axis < 2; ++axis) {
    const Eigen::VectorXd& ang = m.at(axis == 0 ? "alpha" : "beta");
    const Eigen::VectorXd& rate = m.at(axis == 0 ? "q" : "r");
    Eigen::VectorXd f(d0.n);
    for (int i = 0; i < d0.n; ++i) {
      const double q2 = d0.force_scale(i, 0), q1 = d0.force_scale(i, 1);
      const double* c = &truth[kKinForceSlots * axis];
      f[i] = q2 * (c[0] + c[1] * ang[i] + c[2] * d0.controls(i, axis)) + q1 * c[3] * rate[i];
    }
    m.channels[axis == 0 ? "az" : "ay"] = f;
  }
  const KinematicData d = KinematicDataFromManeuver(m, kAllOutputs, false);
  ASSERT_TRUE(d.has_force[0] && d.has_force[1]);
  for (int k = 0; k < kKinForceStates; ++k) {
    EXPECT_NEAR(d.force_start[k], truth[k], 1e-8 * std::max(1.0, std::abs(truth[k]))) << k;
    EXPECT_GT(d.force_sigma[k], 0.0) << k;
  }
  EXPECT_LT(d.force_fit_rms[0], 1e-8);
}

}  // namespace
}  // namespace aeroid
