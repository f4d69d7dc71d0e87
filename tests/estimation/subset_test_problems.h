// Synthetic least-squares problems for the subset-regression tests: random,
// ill-conditioned (prescribed singular values, near-collinear columns) and an
// exhaustive-search reference that fits every subset from scratch.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include <Eigen/Core>

#include "estimation/qr_accumulator.h"

namespace aeroid::testing {

struct DenseProblem {
  Eigen::MatrixXd x;
  Eigen::VectorXd y;
};

// n x p Gaussian design, y = X b + noise with a few large coefficients.
DenseProblem RandomProblem(int n, int p, uint32_t seed);
// n x p design with singular values log-spaced from 1 down to 1/condition
// plus pairs of nearly collinear columns.
DenseProblem IllConditionedProblem(int n, int p, double condition, uint32_t seed);

// n x p design whose neighbouring columns correlate like neighbouring
// spline knots (corr(x_i, x_j) = rho^|i-j|), a sparse truth on a few
// columns and noise, so that most sizes sit in the flat part of the RSS
// curve where many subsets come close (the hard case for the bounds).
DenseProblem CorrelatedProblem(int n, int p, double rho, uint32_t seed);

QrAccumulator AccumulateInBlocks(const DenseProblem& problem, int block_rows);

// For every size k, the num_best smallest RSS with their subsets (candidate
// columns ascending): a Householder QR of the dense [X y], then an inclusion
// tree over every subset, each node one more Householder reflection (an
// algorithm independent of the leaps tree's column deletions and Givens
// rotations). p <= 20.
struct ExhaustiveEntry {
  double rss;
  std::vector<int> columns;
};
std::vector<std::vector<ExhaustiveEntry>> ExhaustiveBestSubsets(const DenseProblem& problem,
                                                                const std::vector<int>& candidates,
                                                                const std::vector<int>& forced,
                                                                int num_best);

}  // namespace aeroid::testing
