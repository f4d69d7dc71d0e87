// Structured Householder folding of row blocks into R (see qr_accumulator.h).
#include "estimation/qr_accumulator.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/QR>

#include "core/error.h"

namespace aeroid {
namespace {
// Rows folded at a time: keeps the working copy of the block in cache.
constexpr Eigen::Index kChunkRows = 512;
}  // namespace

QrAccumulator::QrAccumulator(int num_columns)
    : r_factor_(Eigen::MatrixXd::Zero(num_columns, num_columns)),
      qt_residual_(Eigen::VectorXd::Zero(num_columns)) {
  AEROID_CHECK(num_columns >= 0);
}

void QrAccumulator::AddRows(const Eigen::Ref<const Eigen::MatrixXd>& jacobian,
                            const Eigen::Ref<const Eigen::VectorXd>& residual) {
  AEROID_CHECK_MSG(jacobian.cols() == num_columns(), "Jacobian block has the wrong column count");
  AEROID_CHECK_MSG(jacobian.rows() == residual.size(), "Jacobian and residual row counts differ");
  for (Eigen::Index i = 0; i < jacobian.rows(); ++i) {
    if (!std::isfinite(residual[i])) {
      throw InputError("least-squares block row " + std::to_string(i), "the residual is not finite",
                       "check the measured channels of this maneuver for NaN or Inf samples");
    }
  }
  for (Eigen::Index c = 0; c < jacobian.cols(); ++c) {
    for (Eigen::Index i = 0; i < jacobian.rows(); ++i) {
      if (!std::isfinite(jacobian(i, c))) {
        throw InputError(
            "least-squares block row " + std::to_string(i) + ", column " + std::to_string(c),
            "the Jacobian entry is not finite",
            "check the model inputs of this maneuver (NaN samples, a spline "
            "argument outside its table)");
      }
    }
  }
  for (Eigen::Index start = 0; start < jacobian.rows(); start += kChunkRows) {
    const Eigen::Index m = std::min(kChunkRows, jacobian.rows() - start);
    Eigen::MatrixXd a = jacobian.middleRows(start, m);
    Eigen::VectorXd b = residual.segment(start, m);
    FoldRows(a, b);
  }
  num_rows_ += jacobian.rows();
}

void QrAccumulator::Merge(const QrAccumulator& other) {
  AEROID_CHECK_MSG(other.num_columns() == num_columns(), "merging accumulators of different width");
  Eigen::MatrixXd a = other.r_factor_;
  Eigen::VectorXd b = other.qt_residual_;
  FoldRows(a, b);
  rss_ += other.rss_;
  num_rows_ += other.num_rows_;
}

// Householder reflection per column j acting on [R(j,:); A]: the rows of R
// below j are zero in columns <= j, so the reflector has only 1 + m nonzeros.
void QrAccumulator::FoldRows(Eigen::MatrixXd& a, Eigen::VectorXd& b) {
  const int p = num_columns();
  for (int j = 0; j < p; ++j) {
    auto aj = a.col(j);
    const double tail2 = aj.squaredNorm();
    if (tail2 == 0.0) continue;
    const double rjj = r_factor_(j, j);
    const double norm = std::sqrt(rjj * rjj + tail2);
    const double alpha = rjj > 0 ? -norm : norm;
    const double v0 = rjj - alpha;
    const double beta = 2.0 / (v0 * v0 + tail2);
    for (int c = j + 1; c < p; ++c) {
      auto ac = a.col(c);
      const double s = beta * (v0 * r_factor_(j, c) + aj.dot(ac));
      r_factor_(j, c) -= s * v0;
      ac.noalias() -= s * aj;
    }
    const double s = beta * (v0 * qt_residual_[j] + aj.dot(b));
    qt_residual_[j] -= s * v0;
    b.noalias() -= s * aj;
    r_factor_(j, j) = alpha;
    aj.setZero();
  }
  rss_ += b.squaredNorm();
}

double QrAccumulator::SumOfSquaresAt(const std::vector<int>& columns,
                                     const Eigen::VectorXd& coefficients) const {
  AEROID_CHECK(static_cast<Eigen::Index>(columns.size()) == coefficients.size());
  Eigen::VectorXd e = -qt_residual_;
  for (size_t i = 0; i < columns.size(); ++i) {
    AEROID_CHECK(columns[i] >= 0 && columns[i] < num_columns());
    e += r_factor_.col(columns[i]) * coefficients[i];
  }
  return e.squaredNorm() + rss_;
}

QrAccumulator QrAccumulator::ReducedTo(const std::vector<int>& columns) const {
  const int p = num_columns(), q = static_cast<int>(columns.size());
  AEROID_CHECK_MSG(q <= p, "more columns than the problem has");
  Eigen::MatrixXd a(p, q + 1);
  for (int j = 0; j < q; ++j) {
    AEROID_CHECK(columns[j] >= 0 && columns[j] < p);
    a.col(j) = r_factor_.col(columns[j]);
  }
  a.col(q) = qt_residual_;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  const Eigen::MatrixXd& h = qr.matrixQR();
  QrAccumulator out(q);
  out.r_factor_ = h.topLeftCorner(q, q).triangularView<Eigen::Upper>();
  out.qt_residual_ = h.col(q).head(q);
  const double leftover = p > q ? h(q, q) : 0.0;
  out.rss_ = rss_ + leftover * leftover;
  out.num_rows_ = num_rows_;
  return out;
}

QrAccumulator MergeAll(const std::vector<QrAccumulator>& parts) {
  AEROID_CHECK(!parts.empty());
  QrAccumulator total = parts.front();
  for (size_t g = 1; g < parts.size(); ++g) total.Merge(parts[g]);
  return total;
}

std::vector<QrAccumulator> LeaveOneOutMerges(const std::vector<QrAccumulator>& parts) {
  const size_t n = parts.size();
  AEROID_CHECK(n >= 2);
  const int p = parts.front().num_columns();
  // prefix[g] = parts 0..g-1, suffix[g] = parts g+1..n-1.
  std::vector<QrAccumulator> prefix(n, QrAccumulator(p)), suffix(n, QrAccumulator(p));
  for (size_t g = 1; g < n; ++g) {
    prefix[g] = prefix[g - 1];
    prefix[g].Merge(parts[g - 1]);
  }
  for (size_t g = n - 1; g-- > 0;) {
    suffix[g] = suffix[g + 1];
    suffix[g].Merge(parts[g + 1]);
  }
  std::vector<QrAccumulator> out;
  out.reserve(n);
  for (size_t g = 0; g < n; ++g) {
    QrAccumulator others = prefix[g];
    others.Merge(suffix[g]);
    out.push_back(std::move(others));
  }
  return out;
}

}  // namespace aeroid
