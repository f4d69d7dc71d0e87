// Lower bounds on the RSS of every subset size below a node of the
// leaps-and-bounds tree, stronger than the node's own RSS (internal to the
// subset search; see leaps_tree.cc).
//
// A node holds a model M (its columns, with coefficients b from the fit on
// all of M) and may drop any q of its free columns. Dropping a set D costs
// exactly
//   RSS(M \ D) - RSS(M) = b_D' (V_DD)^-1 b_D,   V = (X_M' X_M)^-1,
// the F-test numerator. The bound used here is separable: for any diagonal
// Delta = diag(delta_j) >= 0 with Delta <= X_M' X_M (in the positive
// semidefinite order),
//   b_D' (V_DD)^-1 b_D >= sum_{j in D} delta_j b_j^2                 (*)
// Proof: L = X_M'X_M >= Delta > 0 gives V = L^-1 <= Delta^-1, hence the
// principal blocks V_DD <= (Delta^-1)_DD = Delta_DD^-1, and inverting reverses
// the order, (V_DD)^-1 >= Delta_DD. Columns with delta_j = 0 only weaken the
// bound: cost(D) >= cost(D minus those columns), as a model with more columns
// fits at least as well, and (*) holds on the rest with their positive
// deltas. So every subset of size k below the node has
//   RSS >= RSS(M) + (sum of the q smallest delta_j b_j^2 over the free
//                    columns),  q = |M| - k.
// Delta <= L also holds for every sub-model of M (principal submatrices keep
// the order), so a Delta computed for an ancestor's model stays valid below.
//
// Delta is written as delta_j = t_j / V_jj with t_j in [0, 1]; (*) then reads
// cost(D) >= sum t_j drop_j, drop_j = b_j^2 / V_jj the exact cost of dropping
// j alone, and Delta <= L is equivalent to lambda_max(T^1/2 C T^1/2) <= 1 with
// C the correlation matrix of V. Two choices of t:
//  - Schur test (no eigenvalues): t_j = 1 / sum_k |C_jk|.
//    For a symmetric A and any x > 0, lambda_max(A) <= max_j (1/x_j) sum_k
//    |A_jk| x_k; with A = T^1/2 C T^1/2 and x_k = t_k^-1/2 every row gives
//    t_j sum_k |C_jk| = 1.
//  - Refined (once, for the full model; what the search uses, as Schur
//    factors at every node cost more than they pruned on the F-14 CL
//    case): start from the Schur t, raise it by a
//    barrier ascent of sum_j log t_j, then divide by the computed
//    lambda_max(T^1/2 C T^1/2) times a safety factor, so the final t
//    satisfies the condition whatever the ascent did.
#pragma once

#include <Eigen/Core>

namespace aeroid::internal {

// Schur-test factors t (size m) from the row-major upper-triangular inverse
// R^-1 (m x m, rows hold R^-1's rows; entries left of the diagonal unread) of
// the node's R factor. Work O(m^3 / 2) for V; `v_scratch` holds m*m doubles.
void SchurTestFactors(const double* rinv, int m, double* v_scratch, double* t);

// delta (size m) for the model whose R factor is `r` (m x m upper
// triangular, nonsingular): delta_j = t_j / V_jj with the refined t above;
// diag(delta) <= R'R.
Eigen::VectorXd RefinedDropWeights(const Eigen::MatrixXd& r);

// lambda_max(T^1/2 C T^1/2) for correlation matrix C and factors t (a check
// used by the tests and by RefinedDropWeights).
double ScaledCorrelationLambdaMax(const Eigen::MatrixXd& c, const Eigen::VectorXd& t);

}  // namespace aeroid::internal
