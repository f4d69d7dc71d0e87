// Per-maneuver normal equations and their Schur reduction (see
// maneuver_normal_equations.h).
#include "estimation/maneuver_normal_equations.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "core/error.h"
#include "core/parallel.h"

namespace aeroid::internal {
namespace {

// Whether every entry is finite, by one vectorised sum: x * 0 is +-0 for a
// finite x and NaN for an infinite or NaN one, so the sum is zero exactly
// when all are finite. Eigen's allFinite() tests x - x == x - x one entry
// at a time with a branch each: on a maneuver's whole Jacobian (4207 x 11
// in the HFB-320 case) it was 4 M instructions of every ML step.
bool AllFinite(const Eigen::MatrixXd& m) { return (m.array() * 0.0).sum() == 0.0; }
bool AllFinite(const Eigen::VectorXd& v) { return (v.array() * 0.0).sum() == 0.0; }

// Maneuvers are summed in blocks of this many, in index order, whatever the
// thread count: the grouping is fixed, so the floating-point sums are too.
constexpr int kReduceBlock = 8;

void ZeroFixed(const std::vector<bool>& fixed_g, const std::vector<bool>& fixed_l,
               ManeuverNormals* n) {
  for (int i = 0; i < static_cast<int>(fixed_g.size()); ++i) {
    if (!fixed_g[i]) continue;
    n->h_gg.row(i).setZero();
    n->h_gg.col(i).setZero();
    n->h_gl.row(i).setZero();
    n->g_g[i] = 0.0;
  }
  for (int j = 0; j < static_cast<int>(fixed_l.size()); ++j) {
    if (!fixed_l[j]) continue;
    n->h_ll.row(j).setZero();
    n->h_ll.col(j).setZero();
    n->h_gl.col(j).setZero();
    n->g_l[j] = 0.0;
  }
}

// Solves (damped local block) X = B, robust to a singular block (unexcited
// or fixed locals): a regularised Cholesky with a pseudo-inverse fallback.
Eigen::MatrixXd SolveLocal(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() == 0) return Eigen::MatrixXd::Zero(0, b.cols());
  Eigen::LDLT<Eigen::MatrixXd> ldlt(a);
  if (ldlt.info() == Eigen::Success && ldlt.isPositive()) {
    Eigen::VectorXd d = ldlt.vectorD();
    if (d.minCoeff() > 1e-14 * std::max(1.0, d.maxCoeff())) return ldlt.solve(b);
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(a);
  Eigen::VectorXd inv = eig.eigenvalues();
  const double tol = 1e-12 * std::max(1e-300, inv.cwiseAbs().maxCoeff());
  for (Eigen::Index i = 0; i < inv.size(); ++i) inv[i] = inv[i] > tol ? 1.0 / inv[i] : 0.0;
  return eig.eigenvectors() * inv.asDiagonal() * (eig.eigenvectors().transpose() * b);
}

// Four doubles as one value: GCC's generic vectors, which the AVX2 clone
// below runs as one register and the default one (SSE2) as two; the
// arithmetic per lane is the same in both, so are the bits.
typedef double Lanes4 __attribute__((vector_size(32)));
inline void LoadLanes(const double* p, Lanes4* v) { std::memcpy(v, p, sizeof *v); }

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define AEROID_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define AEROID_VECTOR_CLONES
#endif

// g = j^T j (n x n, column-major, both triangles) of the column-major m x n
// j. Entry (a, b) is the dot product of columns a and b in four partial
// sums (rows 0, 1, 2, 3 mod 4), then (s0 + s1) + (s2 + s3), then the rows
// after the last multiple of four; four by two columns per pass over the
// rows. On 7813 x 90 (a bench_estimate maneuver) 4.5 ms against 12-14 ms
// for Eigen's blocked rank update (the build has no -march, so Eigen runs
// SSE2; the default clone is about as fast as Eigen).
AEROID_VECTOR_CLONES void GramOf(const double* j, Eigen::Index m, Eigen::Index n, double* g) {
  const Eigen::Index m4 = m - m % 4;
  for (Eigen::Index b = 0; b < n; b += 2) {
    const Eigen::Index yb[2] = {b, std::min(b + 1, n - 1)};
    for (Eigen::Index a = b; a < n; a += 4) {
      Eigen::Index xa[4];  // past the last column: the last one again
      for (int p = 0; p < 4; ++p) xa[p] = std::min(a + p, n - 1);
      const double* x[4] = {j + xa[0] * m, j + xa[1] * m, j + xa[2] * m, j + xa[3] * m};
      const double* y[2] = {j + yb[0] * m, j + yb[1] * m};
      Lanes4 s[4][2] = {};
      for (Eigen::Index i = 0; i < m4; i += 4) {
        Lanes4 y0, y1, xp;
        LoadLanes(y[0] + i, &y0);
        LoadLanes(y[1] + i, &y1);
        for (int p = 0; p < 4; ++p) {
          LoadLanes(x[p] + i, &xp);
          s[p][0] += xp * y0;
          s[p][1] += xp * y1;
        }
      }
      for (int p = 0; p < 4; ++p)
        for (int q = 0; q < 2; ++q) {
          double t = (s[p][q][0] + s[p][q][1]) + (s[p][q][2] + s[p][q][3]);
          for (Eigen::Index i = m4; i < m; ++i) t += x[p][i] * y[q][i];
          g[xa[p] + yb[q] * n] = t;
          g[yb[q] + xa[p] * n] = t;
        }
    }
  }
}

}  // namespace

Eigen::MatrixXd SymmetricGram(const Eigen::MatrixXd& j) {
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(j.cols(), j.cols());
  if (j.cols() == 0 || j.rows() == 0) return g;
  GramOf(j.data(), j.rows(), j.cols(), g.data());
  return g;
}

Eigen::MatrixXd Damped(const Eigen::MatrixXd& h, double lambda) {
  Eigen::MatrixXd a = h;
  if (h.rows() == 0) return a;
  const double max_diag = h.diagonal().maxCoeff();
  const double floor = 1e-9 * std::max(max_diag, 1e-300);
  for (Eigen::Index i = 0; i < h.rows(); ++i) {
    const double d = h(i, i);
    // Fixed (zeroed) parameters get a unit diagonal so the block stays regular.
    if (d == 0.0 && h.row(i).isZero()) {
      a(i, i) = 1.0;
      continue;
    }
    a(i, i) += lambda * std::max(d, floor);
  }
  return a;
}

void EvaluateNormals(const MultiManeuverProblem& problem, const MultiManeuverEstimate& estimate,
                     const std::vector<bool>& skip, int num_threads,
                     std::vector<ManeuverNormals>* normals, const ManeuverVisitor& visit) {
  const int m = problem.num_maneuvers();
  normals->assign(m, ManeuverNormals{});
  ParallelFor(m, num_threads, [&](int k) {
    if (skip[k]) return;
    ManeuverResiduals r;
    ManeuverNormals& n = (*normals)[k];
    n.ok = problem.Evaluate(k, estimate.global, estimate.local[k], true, &r);
    if (!n.ok || !AllFinite(r.residuals) || !AllFinite(r.jac_global) ||
        !AllFinite(r.jac_local)) {
      n.ok = false;
      return;
    }
    AEROID_CHECK(r.jac_global.rows() == r.residuals.size() &&
                 r.jac_local.rows() == r.residuals.size());
    AEROID_CHECK(r.jac_global.cols() == problem.num_global() &&
                 r.jac_local.cols() == problem.num_local(k));
    n.cost = 0.5 * r.residuals.squaredNorm();
    n.num_residuals = r.num_measured();
    // J^T J by symmetric rank updates (half the work of a general product,
    // which dominates an evaluation of 90 parameters over many samples).
    n.h_gg = SymmetricGram(r.jac_global);
    n.h_gl = r.jac_global.transpose() * r.jac_local;
    n.h_ll = SymmetricGram(r.jac_local);
    n.g_g = r.jac_global.transpose() * r.residuals;
    n.g_l = r.jac_local.transpose() * r.residuals;
    static const std::vector<bool> none;
    ZeroFixed(estimate.global_fixed, estimate.local_fixed.empty() ? none : estimate.local_fixed[k],
              &n);
    if (visit) visit(k, r, n);
  });
}

bool EvaluateCost(const MultiManeuverProblem& problem, const MultiManeuverEstimate& estimate,
                  const std::vector<bool>& skip, int num_threads, double* cost,
                  int* num_residuals) {
  const int m = problem.num_maneuvers();
  std::vector<double> costs(m, 0.0);
  std::vector<int> counts(m, 0);
  std::vector<char> ok(m, 1);
  ParallelFor(m, num_threads, [&](int k) {
    if (skip[k]) return;
    ManeuverResiduals r;
    if (!problem.Evaluate(k, estimate.global, estimate.local[k], false, &r) ||
        !AllFinite(r.residuals)) {
      ok[k] = 0;
      return;
    }
    costs[k] = 0.5 * r.residuals.squaredNorm();
    counts[k] = r.num_measured();
  });
  double total = 0.0;
  int n = 0;
  for (int k = 0; k < m; ++k) {
    if (!ok[k]) return false;
    total += costs[k];
    n += counts[k];
  }
  *cost = total;
  *num_residuals = n;
  return true;
}

ReducedSystem ReduceToGlobals(const std::vector<ManeuverNormals>& normals,
                              const std::vector<bool>& skip, const std::vector<bool>& global_fixed,
                              double lambda, int num_threads) {
  const int m = static_cast<int>(normals.size());
  int g = -1;
  for (const auto& n : normals)
    if (n.ok) g = static_cast<int>(n.h_gg.rows());
  AEROID_CHECK_MSG(g >= 0, "no maneuver to reduce");
  const int blocks = (m + kReduceBlock - 1) / kReduceBlock;
  std::vector<Eigen::MatrixXd> block_s(blocks, Eigen::MatrixXd::Zero(g, g));
  std::vector<Eigen::VectorXd> block_b(blocks, Eigen::VectorXd::Zero(g));
  ParallelFor(blocks, num_threads, [&](int blk) {
    for (int k = blk * kReduceBlock; k < std::min(m, (blk + 1) * kReduceBlock); ++k) {
      if (skip[k] || !normals[k].ok) continue;
      const ManeuverNormals& n = normals[k];
      block_s[blk] += n.h_gg;
      block_b[blk] -= n.g_g;
      if (n.h_ll.rows() == 0) continue;
      Eigen::MatrixXd rhs(n.h_ll.rows(), g + 1);
      rhs.leftCols(g) = n.h_gl.transpose();
      rhs.col(g) = n.g_l;
      Eigen::MatrixXd x = SolveLocal(Damped(n.h_ll, lambda), rhs);
      block_s[blk].noalias() -= n.h_gl * x.leftCols(g);
      block_b[blk].noalias() += n.h_gl * x.col(g);
    }
  });
  ReducedSystem sys{Eigen::MatrixXd::Zero(g, g), Eigen::VectorXd::Zero(g)};
  for (int blk = 0; blk < blocks; ++blk) {
    sys.s += block_s[blk];
    sys.b += block_b[blk];
  }
  sys.s = 0.5 * (sys.s + sys.s.transpose()).eval();
  // Damping of the globals (Marquardt), and a unit diagonal for fixed ones.
  Eigen::VectorXd diag_h = Eigen::VectorXd::Zero(g);
  for (int k = 0; k < m; ++k)
    if (!skip[k] && normals[k].ok) diag_h += normals[k].h_gg.diagonal();
  // (No globals: a problem of local parameters alone; maxCoeff needs one.)
  const double floor = g > 0 ? 1e-9 * std::max(diag_h.maxCoeff(), 1e-300) : 0.0;
  for (int i = 0; i < g; ++i) {
    if (i < static_cast<int>(global_fixed.size()) && global_fixed[i]) {
      sys.s.row(i).setZero();
      sys.s.col(i).setZero();
      sys.s(i, i) = 1.0;
      sys.b[i] = 0.0;
      continue;
    }
    sys.s(i, i) += lambda * std::max(diag_h[i], floor);
  }
  return sys;
}

Eigen::MatrixXd LocalEliminationGain(const ManeuverNormals& n) {
  if (n.h_ll.rows() == 0) return Eigen::MatrixXd::Zero(0, n.h_gg.rows());
  return SolveLocal(Damped(n.h_ll, 0.0), n.h_gl.transpose());
}

Eigen::VectorXd BackSubstituteLocal(const ManeuverNormals& n, const Eigen::VectorXd& global_step,
                                    double lambda) {
  if (n.h_ll.rows() == 0) return Eigen::VectorXd::Zero(0);
  Eigen::VectorXd rhs = -n.g_l - n.h_gl.transpose() * global_step;
  return SolveLocal(Damped(n.h_ll, lambda), rhs);
}

}  // namespace aeroid::internal
