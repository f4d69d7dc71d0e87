// Per-maneuver normal equations of the multi-maneuver least-squares problem
// and their Schur reduction onto the global parameters (internal to
// multi_maneuver_lm.cc and parameter statistics; see multi_maneuver_lm.h).
//
// For maneuver k with weighted residuals r, Jacobians Jg (globals), Jl (locals):
//   H_gg = Jg'Jg, H_gl = Jg'Jl, H_ll = Jl'Jl, g_g = Jg'r, g_l = Jl'r.
// With damping D (Marquardt: lambda * diag) the local block is eliminated:
//   S = sum_k (H_gg + Dg) - H_gl (H_ll + Dl)^-1 H_lg
//   b = sum_k -g_g + H_gl (H_ll + Dl)^-1 g_l
// Sums run over fixed blocks of maneuvers in index order, so they are
// bitwise identical for any thread count.
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "estimation/multi_maneuver_lm.h"

namespace aeroid::internal {

struct ManeuverNormals {
  bool ok = false;        // evaluation succeeded
  double cost = 0.0;      // 1/2 r'r
  int num_residuals = 0;  // real measurements (ManeuverResiduals::num_measured)
  Eigen::MatrixXd h_gg, h_gl, h_ll;
  Eigen::VectorXd g_g, g_l;
};

// Called for each maneuver evaluated successfully, with its residuals and
// Jacobians and its normals, on the worker thread that evaluated it.
using ManeuverVisitor =
    std::function<void(int k, const ManeuverResiduals& residuals, const ManeuverNormals& normals)>;

// Evaluates every maneuver (in parallel) with Jacobians and forms its normals.
// Fixed parameters get zero rows/columns (and a unit diagonal), so their step is 0.
// `visit`, if given, sees each maneuver's Jacobians before they are dropped.
void EvaluateNormals(const MultiManeuverProblem& problem, const MultiManeuverEstimate& estimate,
                     const std::vector<bool>& skip, int num_threads,
                     std::vector<ManeuverNormals>* normals, const ManeuverVisitor& visit = {});

// Cost only (in parallel, ordered sum); false if any used maneuver diverged.
bool EvaluateCost(const MultiManeuverProblem& problem, const MultiManeuverEstimate& estimate,
                  const std::vector<bool>& skip, int num_threads, double* cost, int* num_residuals);

struct ReducedSystem {
  Eigen::MatrixXd s;  // num_global x num_global
  Eigen::VectorXd b;
};

// Marquardt-damped Schur reduction; `global_active` marks globals clamped at a
// bound for this step (treated as fixed). lambda = 0 gives the undamped
// information matrix.
ReducedSystem ReduceToGlobals(const std::vector<ManeuverNormals>& normals,
                              const std::vector<bool>& skip, const std::vector<bool>& global_fixed,
                              double lambda, int num_threads);

// Local step of maneuver k given the global step.
Eigen::VectorXd BackSubstituteLocal(const ManeuverNormals& n, const Eigen::VectorXd& global_step,
                                    double lambda);

// X = H_ll^-1 H_lg (num_local x num_global) of the undamped local block, as
// ReduceToGlobals eliminates it at lambda = 0 (pseudo-inverse if singular;
// zero rows for fixed locals): S_k = H_gg - H_gl X, and the global Jacobian
// projected off the local columns is Jg - Jl X.
Eigen::MatrixXd LocalEliminationGain(const ManeuverNormals& n);

// J^T J (both triangles, symmetric to the bit) of a column-major J, each
// entry a dot product of two columns in four interleaved partial sums: the
// same bits for any thread count and on any x86-64, AVX2 or not.
Eigen::MatrixXd SymmetricGram(const Eigen::MatrixXd& j);

// (H + lambda * diag(H)) with a floor on the diagonal so unexcited parameters stay regular.
Eigen::MatrixXd Damped(const Eigen::MatrixXd& h, double lambda);

}  // namespace aeroid::internal
