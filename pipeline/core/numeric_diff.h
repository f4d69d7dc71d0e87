// Central-difference Jacobians: the independent reference every analytic or
// automatic derivative in aeroid is tested against (and a fallback where no
// exact derivative exists).
//   auto f = [](const Eigen::VectorXd& x) { return Eigen::VectorXd(x.array().sin()); };
//   Eigen::MatrixXd J = CentralDifferenceJacobian(f, x0);
#pragma once

#include <cmath>
#include <functional>

#include <Eigen/Core>

namespace aeroid {

using VectorFunction = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;

// d f / d x at x by central differences with step h_i = rel_step * max(|x_i|, 1).
// Truncation error O(h^2); the default step balances it against rounding for
// smooth functions of order-one values.
Eigen::MatrixXd CentralDifferenceJacobian(const VectorFunction& f, const Eigen::VectorXd& x,
                                          double rel_step = 1e-6);

// max |A - B| / max(1, |B|) elementwise: the relative error measure used in
// derivative tests.
double MaxRelativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

}  // namespace aeroid
