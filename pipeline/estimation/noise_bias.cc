// The noise bias by antithetic pairs of Gauss-Newton steps (see noise_bias.h).
#include "estimation/noise_bias.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "core/error.h"
#include "estimation/maneuver_normal_equations.h"

namespace aeroid {
namespace {

// The problem with draw `draw` times `sign` of noise added.
class AddedNoiseProblem final : public MultiManeuverProblem {
 public:
  AddedNoiseProblem(const MultiManeuverProblem& p, int draw, double sign)
      : p_(p), draw_(draw), sign_(sign) {}
  int num_global() const override { return p_.num_global(); }
  int num_maneuvers() const override { return p_.num_maneuvers(); }
  int num_local(int k) const override { return p_.num_local(k); }
  bool Evaluate(int k, const Eigen::VectorXd& global, const Eigen::VectorXd& local,
                bool want_jacobians, ManeuverResiduals* out) const override {
    return p_.EvaluateWithAddedNoise(k, draw_, sign_, want_jacobians, global, local, out);
  }

 private:
  const MultiManeuverProblem& p_;
  int draw_;
  double sign_;
};

// x = S^+ b on the directions the information identifies (scaled to unit
// diagonal, eigenvalues below 1e-12 of the largest dropped), as the bounds
// invert S (parameter_statistics.cc): an unidentifiable direction gets no step.
Eigen::VectorXd PseudoSolve(const Eigen::MatrixXd& s, const Eigen::VectorXd& b) {
  const Eigen::Index n = s.rows();
  Eigen::VectorXd scale(n);
  for (Eigen::Index i = 0; i < n; ++i) scale[i] = s(i, i) > 0.0 ? 1.0 / std::sqrt(s(i, i)) : 0.0;
  const Eigen::MatrixXd c = scale.asDiagonal() * s * scale.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(c);
  const Eigen::VectorXd& ev = eig.eigenvalues();
  const double tol = 1e-12 * std::max(ev.maxCoeff(), 1e-300);
  Eigen::VectorXd y = eig.eigenvectors().transpose() * (scale.asDiagonal() * b);
  for (Eigen::Index j = 0; j < n; ++j) y[j] = ev[j] > tol ? y[j] / ev[j] : 0.0;
  return scale.asDiagonal() * (eig.eigenvectors() * y);
}

}  // namespace

NoiseBias EstimateNoiseBias(const MultiManeuverProblem& problem,
                            const MultiManeuverEstimate& estimate, int pairs, int num_threads) {
  AEROID_CHECK(pairs >= 0);
  const int g = problem.num_global(), m = problem.num_maneuvers();
  NoiseBias out;
  out.global = Eigen::VectorXd::Zero(g);
  out.covariance = Eigen::MatrixXd::Zero(g, g);
  out.local.resize(m);
  for (int k = 0; k < m; ++k) out.local[k] = Eigen::VectorXd::Zero(problem.num_local(k));
  if (pairs == 0) return out;
  if (!problem.has_added_noise()) {
    out.message = "the problem cannot add noise to its data";
    return out;
  }
  const std::vector<bool> fixed =
      estimate.global_fixed.empty() ? std::vector<bool>(g, false) : estimate.global_fixed;
  std::vector<Eigen::VectorXd> pair_global(pairs, Eigen::VectorXd::Zero(g));
  std::vector<std::vector<Eigen::VectorXd>> pair_local(pairs, out.local);
  for (int j = 0; j < pairs; ++j) {
    for (double sign : {+1.0, -1.0}) {
      const AddedNoiseProblem noisy(problem, j, sign);
      const std::vector<bool> skip(m, false);
      std::vector<internal::ManeuverNormals> normals;
      internal::EvaluateNormals(noisy, estimate, skip, num_threads, &normals);
      for (int k = 0; k < m; ++k)
        if (!normals[k].ok) {
          out.message = "maneuver " + std::to_string(k + 1) + " diverged with the added noise";
          return out;
        }
      const internal::ReducedSystem sys =
          internal::ReduceToGlobals(normals, skip, fixed, 0.0, num_threads);
      Eigen::VectorXd step = PseudoSolve(sys.s, sys.b);
      for (int i = 0; i < g; ++i)
        if (fixed[i]) step[i] = 0.0;
      pair_global[j] += 0.5 * step;
      for (int k = 0; k < m; ++k)
        pair_local[j][k] += 0.5 * internal::BackSubstituteLocal(normals[k], step, 0.0);
    }
  }
  out.pairs = pairs;
  for (int j = 0; j < pairs; ++j) {
    out.global += pair_global[j] / pairs;
    for (int k = 0; k < m; ++k) out.local[k] += pair_local[j][k] / pairs;
  }
  if (pairs > 1) {
    for (int j = 0; j < pairs; ++j) {
      const Eigen::VectorXd d = pair_global[j] - out.global;
      out.covariance += d * d.transpose();
    }
    out.covariance /= static_cast<double>(pairs - 1) * pairs;
  }
  return out;
}

}  // namespace aeroid
