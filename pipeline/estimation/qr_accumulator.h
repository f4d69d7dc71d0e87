// Streaming least-squares reduction: rows of a Jacobian J and residual r are
// folded block by block into an upper-triangular factor R (p x p), z = Q'r and
// the residual sum of squares of the full fit, by Householder reflections that
// touch only R and the new block. J is never held whole and J'J is never
// formed (its condition number is the square of J's).
//
//   QrAccumulator acc(num_params);
//   for (const auto& block : blocks) acc.AddRows(block.jacobian, block.residual);
//   // min_b ||J b - r||^2 over any column subset S is
//   //   ||R(:,S) b_S - z||^2 + acc.residual_sum_of_squares().
//
// One accumulator per maneuver gives cross-validation across maneuvers
// (Merge combines them exactly).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace aeroid {

class QrAccumulator {
 public:
  explicit QrAccumulator(int num_columns = 0);

  // Folds rows [J r] in. J has num_columns() columns, r as many rows as J.
  // Throws InputError naming the row and column of any non-finite value.
  void AddRows(const Eigen::Ref<const Eigen::MatrixXd>& jacobian,
               const Eigen::Ref<const Eigen::VectorXd>& residual);
  // Folds in the rows another accumulator (same column count) has seen.
  void Merge(const QrAccumulator& other);

  int num_columns() const { return static_cast<int>(r_factor_.cols()); }
  int64_t num_rows() const { return num_rows_; }
  // Upper triangular, p x p; Q'J = [R; 0].
  const Eigen::MatrixXd& r_factor() const { return r_factor_; }
  // First p elements of Q'r.
  const Eigen::VectorXd& qt_residual() const { return qt_residual_; }
  // min_b ||J b - r||^2 over all columns (rss0).
  double residual_sum_of_squares() const { return rss_; }
  // sum r_i^2 (the fit with no columns).
  double total_sum_of_squares() const { return rss_ + qt_residual_.squaredNorm(); }

  // The exact accumulator of the problem on `columns` only, in that order
  // (a QR of [R(:,columns) z]; the lost part of z moves into the RSS).
  QrAccumulator ReducedTo(const std::vector<int>& columns) const;

  // ||J(:,columns) b - r||^2 for the given coefficients of those columns,
  // evaluated exactly from the reduced form.
  double SumOfSquaresAt(const std::vector<int>& columns, const Eigen::VectorXd& coefficients) const;

 private:
  // Folds rows [A b] (A with p columns) into the factor, destroying A and b.
  void FoldRows(Eigen::MatrixXd& a, Eigen::VectorXd& b);

  Eigen::MatrixXd r_factor_;
  Eigen::VectorXd qt_residual_;
  double rss_ = 0.0;
  int64_t num_rows_ = 0;
};

// The exact merge of all accumulators (same column count), in index order.
QrAccumulator MergeAll(const std::vector<QrAccumulator>& parts);

// For each part g, the merge of all parts but g (prefix/suffix merges:
// O(G p^3) in all). Used for leave-one-maneuver-out cross-validation.
std::vector<QrAccumulator> LeaveOneOutMerges(const std::vector<QrAccumulator>& parts);

}  // namespace aeroid
