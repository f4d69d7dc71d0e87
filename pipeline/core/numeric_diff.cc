// Central-difference Jacobians (see numeric_diff.h).
#include "core/numeric_diff.h"

#include "core/error.h"

namespace aeroid {

Eigen::MatrixXd CentralDifferenceJacobian(const VectorFunction& f, const Eigen::VectorXd& x,
                                          double rel_step) {
  Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd jac(f0.size(), x.size());
  Eigen::VectorXd xp = x, xm = x;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double h = rel_step * std::max(std::abs(x[i]), 1.0);
    xp[i] = x[i] + h;
    xm[i] = x[i] - h;
    Eigen::VectorXd fp = f(xp), fm = f(xm);
    AEROID_CHECK(fp.size() == f0.size() && fm.size() == f0.size());
    jac.col(i) = (fp - fm) / (xp[i] - xm[i]);
    xp[i] = xm[i] = x[i];
  }
  return jac;
}

double MaxRelativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  AEROID_CHECK(a.rows() == b.rows() && a.cols() == b.cols());
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    worst =
        std::max(worst, std::abs(a.data()[i] - b.data()[i]) / std::max(1.0, std::abs(b.data()[i])));
  return worst;
}

}  // namespace aeroid
