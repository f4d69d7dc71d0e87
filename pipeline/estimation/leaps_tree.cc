// Depth-first leaps-and-bounds over the drop tree (see subset_regression.h).
// Each tree level keeps its own row-major R block; a child is made from its
// parent's block by deleting one column and restoring the triangle with
// Givens rotations, so every RSS is computed by orthogonal transformations.
#include "estimation/leaps_tree.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/Householder>
#include <Eigen/QR>

#include "core/error.h"

namespace aeroid::internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Rotation [c s; -s c] taking (a, b) to (r, 0).
inline void MakeGivens(double a, double b, double* c, double* s) {
  if (b == 0.0) {
    *c = 1.0;
    *s = 0.0;
    return;
  }
  const double r = std::hypot(a, b);
  *c = a / r;
  *s = b / r;
}

inline void Rotate(double* x, double* y, int n, double c, double s) {
  for (int k = 0; k < n; ++k) {
    const double xk = x[k], yk = y[k];
    x[k] = c * xk + s * yk;
    y[k] = c * yk - s * xk;
  }
}

struct Level {
  std::vector<double> r;     // m x m row-major upper triangle
  std::vector<double> z;     // m
  std::vector<int> cand;     // position -> input column index
  std::vector<double> drop;  // RSS increase of dropping each position
  std::vector<double> rinv;  // scratch for R^-1
  int taken = 0;             // index of the child being explored
};

class LeapsTree {
 public:
  explicit LeapsTree(const LeapsTreeInput& in) : in_(in), m0_(static_cast<int>(in.ids.size())) {
    out_.best.resize(in.max_size + 1);
    out_.unexplored_lower_bound.assign(in.max_size + 1, kInf);
    out_.evaluated.assign(in.max_size + 1, 0);
    threshold_.assign(in.max_size + 1, kInf);
    levels_.resize(m0_ + 1);
    start_ = std::chrono::steady_clock::now();
  }

  LeapsTreeOutput Run() {
    Level& root = Resize(0, m0_);
    for (int i = 0; i < m0_; ++i) {
      root.cand[i] = i;
      root.z[i] = in_.z[i];
      for (int j = 0; j < m0_; ++j) root.r[i * m0_ + j] = j >= i ? in_.r(i, j) : 0.0;
    }
    // The empty model (size 0) is unique: settle it here, skip it in the tree.
    Record(0, in_.base_rss + in_.z.squaredNorm(), 0, 0, -1);
    empty_recorded_ = true;
    if (m0_ > 0 && m0_ <= in_.max_size) Record(m0_, in_.base_rss, 0, m0_, -1);
    Seed();
    Expand(0, m0_, in_.base_rss);
    out_.unexplored_lower_bound[0] = kInf;
    out_.completed = !aborted_;
    return std::move(out_);
  }

 private:
  Level& Resize(int d, int m) {
    Level& L = levels_[d];
    if (static_cast<int>(L.z.size()) < m) {
      L.r.resize(static_cast<size_t>(m) * m);
      L.rinv.resize(static_cast<size_t>(m) * m);
      L.z.resize(m);
      L.cand.resize(m);
      L.drop.resize(m);
    }
    return L;
  }

  bool OutOfTime() {
    if (in_.time_budget_s <= 0.0 || (out_.nodes_expanded & 63) != 0) return false;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    return s > in_.time_budget_s;
  }

  void MarkUnexplored(double bound, int lo, int hi) {
    for (int k = lo; k <= std::min(hi, in_.max_size); ++k)
      out_.unexplored_lower_bound[k] = std::min(out_.unexplored_lower_bound[k], bound);
  }

  bool AnyImprovable(double bound, int lo, int hi) const {
    for (int k = lo; k <= std::min(hi, in_.max_size); ++k)
      if (bound < threshold_[k]) return true;
    return false;
  }

  // Records the subset: fixed prefixes along the path to level d, plus the
  // m free columns of level d except position `skip` (-1 = none).
  void Record(int size, double rss, int d, int m, int skip) {
    if (size == 0 && empty_recorded_) return;
    ++out_.evaluated[size];
    if (!(rss < threshold_[size])) return;
    RankedSubset s;
    s.rss = rss;
    s.columns.reserve(size);
    for (int e = 0; e < d; ++e)
      for (int i = 0; i < levels_[e].taken; ++i) s.columns.push_back(in_.ids[levels_[e].cand[i]]);
    const Level& L = levels_[d];
    for (int i = 0; i < m; ++i)
      if (i != skip) s.columns.push_back(in_.ids[L.cand[i]]);
    AEROID_DCHECK(static_cast<int>(s.columns.size()) == size);
    Insert(size, std::move(s));
  }

  // Inserts unless the same subset is already listed (a seed found again).
  void Insert(int size, RankedSubset s) {
    std::sort(s.columns.begin(), s.columns.end());
    auto& list = out_.best[size];
    for (const auto& e : list)
      if (e.columns == s.columns) return;
    const double rss = s.rss;
    auto at = std::upper_bound(list.begin(), list.end(), rss,
                               [](double v, const RankedSubset& x) { return v < x.rss; });
    list.insert(at, std::move(s));
    if (static_cast<int>(list.size()) > in_.num_best) list.pop_back();
    if (static_cast<int>(list.size()) == in_.num_best) threshold_[size] = list.back().rss;
  }

  // Forward selection and backward elimination give every size a good subset
  // before the tree starts: early thresholds for pruning, and a best-found
  // answer for every size even if the time budget stops the tree at once.
  void Seed() {
    const int m = m0_;
    Eigen::MatrixXd a = in_.r.triangularView<Eigen::Upper>();
    Eigen::VectorXd z = in_.z;
    std::vector<int> chosen;
    std::vector<bool> used(m, false);
    Eigen::VectorXd work(m + 1);
    for (int t = 0; t < m && t < in_.max_size; ++t) {
      int best = -1;
      double best_gain = -1.0;
      for (int j = 0; j < m; ++j) {
        if (used[j]) continue;
        const double v2 = a.col(j).tail(m - t).squaredNorm();
        const double gain = v2 > 0 ? std::pow(a.col(j).tail(m - t).dot(z.tail(m - t)), 2) / v2 : 0;
        if (gain > best_gain) best_gain = gain, best = j;
      }
      used[best] = true;
      chosen.push_back(in_.ids[best]);
      Eigen::VectorXd essential;
      double tau, beta;
      a.col(best).tail(m - t).makeHouseholder(essential, tau, beta);
      a.bottomRows(m - t).applyHouseholderOnTheLeft(essential, tau, work.data());
      z.tail(m - t).applyHouseholderOnTheLeft(essential, tau, work.data());
      Insert(t + 1, {in_.base_rss + z.tail(m - t - 1).squaredNorm(), chosen});
    }
    // Backward: drop the least important column, one at a time.
    Eigen::MatrixXd r = in_.r.triangularView<Eigen::Upper>();
    z = in_.z;
    std::vector<int> ids = in_.ids;
    double rss = in_.base_rss;
    for (int k = m; k > 1; --k) {
      Eigen::MatrixXd rinv =
          r.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(k, k));
      const Eigen::VectorXd b = rinv * z;
      int drop = 0;
      double least = std::numeric_limits<double>::infinity();
      for (int j = 0; j < k; ++j) {
        const double inc = b[j] * b[j] / rinv.row(j).squaredNorm();
        if (inc < least) least = inc, drop = j;
      }
      Eigen::MatrixXd h(k, k);  // [R without column drop | z]
      for (int j = 0, c = 0; j < k; ++j)
        if (j != drop) h.col(c++) = r.col(j);
      h.col(k - 1) = z;
      Eigen::HouseholderQR<Eigen::MatrixXd> qr(h);
      const Eigen::MatrixXd& q = qr.matrixQR();
      r = q.topLeftCorner(k - 1, k - 1).triangularView<Eigen::Upper>();
      z = q.col(k - 1).head(k - 1);
      rss += q(k - 1, k - 1) * q(k - 1, k - 1);
      ids.erase(ids.begin() + drop);
      if (k - 1 <= in_.max_size) Insert(k - 1, {rss, ids});
    }
  }

  // drop[j] = b_j^2 / ||row j of R^-1||^2 with b = R^-1 z: the RSS increase
  // of deleting column j, from triangular solves on R.
  void ComputeDrops(Level& L, int m) {
    double* x = L.rinv.data();
    const double* r = L.r.data();
    for (int i = m - 1; i >= 0; --i) {
      double* xi = x + static_cast<size_t>(i) * m;
      std::fill(xi, xi + m, 0.0);
      xi[i] = 1.0;
      for (int k = i + 1; k < m; ++k) {
        const double rik = r[static_cast<size_t>(i) * m + k];
        if (rik == 0.0) continue;
        const double* xk = x + static_cast<size_t>(k) * m;
        for (int j = k; j < m; ++j) xi[j] -= rik * xk[j];
      }
      const double inv = 1.0 / r[static_cast<size_t>(i) * m + i];
      double b = 0.0, n2 = 0.0;
      for (int j = i; j < m; ++j) {
        xi[j] *= inv;
        b += xi[j] * L.z[j];
        n2 += xi[j] * xi[j];
      }
      L.drop[i] = b * b / n2;
    }
  }

  // Swaps positions j and j+1 and restores the triangle with one rotation.
  void SwapAdjacent(Level& L, int m, int j) {
    double* r = L.r.data();
    for (int i = 0; i <= j + 1; ++i)
      std::swap(r[static_cast<size_t>(i) * m + j], r[static_cast<size_t>(i) * m + j + 1]);
    double c, s;
    double* rj = r + static_cast<size_t>(j) * m;
    double* rj1 = r + static_cast<size_t>(j + 1) * m;
    MakeGivens(rj[j], rj1[j], &c, &s);
    Rotate(rj + j, rj1 + j, m - j, c, s);
    rj1[j] = 0.0;
    Rotate(&L.z[j], &L.z[j + 1], 1, c, s);
    std::swap(L.cand[j], L.cand[j + 1]);
    std::swap(L.drop[j], L.drop[j + 1]);
  }

  // Child i of level d: rows/columns i.. of the parent with column i deleted.
  // Returns the RSS increase (the rotated-out part of z).
  double MakeChild(int d, int m, int i) {
    const Level& P = levels_[d];
    const int mc = m - i - 1;
    Level& C = Resize(d + 1, mc);
    const int rows = m - i;  // upper Hessenberg block: rows x mc
    // Rows 0..mc-1 go to C.r, the last row to scratch (C.rinv).
    double* extra = C.rinv.data();
    auto src = [&](int a, int b) { return P.r[static_cast<size_t>(i + a) * m + (i + 1 + b)]; };
    for (int a = 0; a < rows; ++a) {
      double* dst = a < mc ? C.r.data() + static_cast<size_t>(a) * mc : extra;
      for (int b = 0; b < mc; ++b) dst[b] = b + 1 >= a ? src(a, b) : 0.0;
    }
    double ztail = P.z[m - 1];  // z of the scratch last row
    for (int a = 0; a < mc; ++a) C.z[a] = P.z[i + a];
    for (int b = 0; b < mc; ++b) {
      double* rb = C.r.data() + static_cast<size_t>(b) * mc;
      double* rn = b + 1 < mc ? C.r.data() + static_cast<size_t>(b + 1) * mc : extra;
      double c, s;
      MakeGivens(rb[b], rn[b], &c, &s);
      Rotate(rb + b, rn + b, mc - b, c, s);
      rn[b] = 0.0;
      Rotate(&C.z[b], b + 1 < mc ? &C.z[b + 1] : &ztail, 1, c, s);
    }
    for (int a = 0; a < mc; ++a) C.cand[a] = P.cand[i + 1 + a];
    return ztail * ztail;
  }

  void Expand(int d, int m, double base) {
    ++out_.nodes_expanded;
    const int f = fixed_;
    if (aborted_ || OutOfTime()) {
      aborted_ = true;
      MarkUnexplored(base, f, f + m - 1);
      return;
    }
    if (m == 0) return;
    Level& L = levels_[d];
    ComputeDrops(L, m);
    if (f + m - 1 <= in_.max_size)
      for (int j = 0; j < m; ++j) Record(f + m - 1, base + L.drop[j], d, m, j);
    for (int i = 1; i < m; ++i)  // insertion sort, most important first
      for (int j = i; j > 0 && L.drop[j - 1] < L.drop[j]; --j) SwapAdjacent(L, m, j - 1);
    // Children, most promising (smallest bound) first.
    for (int i = m - 2; i >= 0; --i) {
      const int fc = f + i, mc = m - i - 1;
      if (fc > in_.max_size) continue;
      const double bound = base + L.drop[i];
      if (aborted_) {
        MarkUnexplored(bound, fc, fc + mc - 1);
        continue;
      }
      if (!AnyImprovable(bound, fc, fc + mc - 1)) {
        ++out_.nodes_pruned;
        continue;
      }
      const double increase = MakeChild(d, m, i);
      levels_[d].taken = i;
      fixed_ = f + i;
      Expand(d + 1, mc, base + increase);
      fixed_ = f;
    }
  }

  const LeapsTreeInput& in_;
  const int m0_;
  LeapsTreeOutput out_;
  std::vector<double> threshold_;
  std::vector<Level> levels_;
  int fixed_ = 0;
  bool aborted_ = false;
  bool empty_recorded_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

LeapsTreeOutput RunLeapsTree(const LeapsTreeInput& input) {
  AEROID_CHECK(input.r.rows() == static_cast<Eigen::Index>(input.ids.size()));
  AEROID_CHECK(input.max_size >= 0 && input.max_size <= static_cast<int>(input.ids.size()));
  return LeapsTree(input).Run();
}

}  // namespace aeroid::internal
