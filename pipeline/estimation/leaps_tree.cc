// Depth-first leaps-and-bounds over the drop tree (see subset_regression.h).
// Each tree level keeps its own row-major R block; a child is made from its
// parent's block by deleting one column and restoring the triangle with
// Givens rotations, so every RSS comes from orthogonally reduced R and z.
// Every node carries a lower bound per subset size (its RSS, raised by the
// separable bounds of subset_bounds.h); a size whose bound reaches its
// threshold is dropped from the node's subtree, and a child is made only if
// some size in its range is still open. A child's fixed set alone and plus
// one or two columns are recorded from the parent's triangle
// (RecordPrefixes).
#include "estimation/leaps_tree.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

#include <Eigen/Householder>
#include <Eigen/QR>

#include "core/error.h"
#include "core/parallel.h"
#include "estimation/subset_bounds.h"
#include "estimation/subset_incumbents.h"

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
  // sqrt(a^2 + b^2) without std::hypot's care for overflow (a fifth of the
  // search's time) where the squares cannot overflow or underflow.
  const double big = std::max(std::abs(a), std::abs(b));
  const double r = big > 1e-150 && big < 1e150 ? std::sqrt(a * a + b * b) : std::hypot(a, b);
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
  std::vector<double> coef;  // coefficient of each position in the node's full fit
  std::vector<double> rinv;  // scratch for R^-1
  std::vector<double> lb;    // per size 0..max_size: lower bound below this node
  std::vector<double> w;     // separable weight of each position (subset_bounds.h)
  std::vector<int> order;    // positions by ascending weight
  std::vector<double> tail;  // m + 1: sum of z_l^2 over l >= i
  int taken = 0;             // index of the child being explored
};

// One search tree over sizes win_lo..win_hi (a window): its own levels,
// best lists and thresholds; sizes outside the window are neither recorded
// nor used for pruning, so a window's search depends only on the input, the
// seeds and the window, never on other windows or threads.
class LeapsTree {
 public:
  LeapsTree(const LeapsTreeInput& in, const Eigen::VectorXd& root_delta,
            const std::vector<std::vector<RankedSubset>>& seeds,
            std::chrono::steady_clock::time_point start)
      : in_(in), m0_(static_cast<int>(in.ids.size())), root_delta_(root_delta), start_(start) {
    out_.best.resize(in.max_size + 1);
    out_.unexplored_lower_bound.assign(in.max_size + 1, kInf);
    out_.evaluated.assign(in.max_size + 1, 0);
    threshold_.assign(in.max_size + 1, kInf);
    levels_.resize(m0_ + 1);
    for (auto& L : levels_) L.lb.assign(in.max_size + 1, 0.0);
    for (size_t k = 0; k < seeds.size(); ++k)
      for (const auto& s : seeds[k]) Insert(static_cast<int>(k), s);
  }

  // Searches sizes lo..hi (1 <= lo <= hi < m0, <= max_size); true when the
  // tree completed, i.e. every size of the window is proven.
  bool SearchWindow(int lo, int hi) {
    win_lo_ = lo, win_hi_ = hi;
    aborted_ = false;
    fixed_ = 0;
    Level& root = Resize(0, m0_);
    for (int i = 0; i < m0_; ++i) {
      root.cand[i] = i;
      root.z[i] = in_.z[i];
      for (int j = 0; j < m0_; ++j) root.r[i * m0_ + j] = j >= i ? in_.r(i, j) : 0.0;
    }
    std::fill(root.lb.begin(), root.lb.end(), in_.base_rss);
    Expand(0, m0_, in_.base_rss, 1);
    return !aborted_;
  }

  LeapsTreeOutput& out() { return out_; }

 private:
  Level& Resize(int d, int m) {
    Level& L = levels_[d];
    if (static_cast<int>(L.z.size()) < m) {
      L.r.resize(static_cast<size_t>(m) * m);
      L.rinv.resize(static_cast<size_t>(m) * m);
      L.z.resize(m);
      L.cand.resize(m);
      L.drop.resize(m);
      L.coef.resize(m);
      L.w.resize(m);
      L.tail.resize(m + 1);
      L.order.resize(m);
    }
    return L;
  }

  bool OutOfTime() {
    if (in_.time_budget_s <= 0.0 || (out_.nodes_expanded & 31) != 0) return false;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    return s > in_.time_budget_s;
  }

  // lb[k] for sizes lo..hi bounds subsets nobody will look at.
  void MarkUnexplored(const std::vector<double>& lb, int lo, int hi) {
    for (int k = std::max(lo, win_lo_); k <= std::min(hi, win_hi_); ++k)
      out_.unexplored_lower_bound[k] = std::min(out_.unexplored_lower_bound[k], lb[k]);
  }

  bool AnyOpen(const std::vector<double>& lb, int lo, int hi) const {
    for (int k = std::max(lo, win_lo_); k <= std::min(hi, win_hi_); ++k)
      if (lb[k] < threshold_[k]) return true;
    return false;
  }

  // Counts a subset of `size` columns at `rss`; if it beats the size's
  // threshold, starts it in `s` with the fixed prefixes along the path to
  // level d (the caller adds level d's columns and inserts it).
  bool StartSubset(int size, double rss, int d, RankedSubset* s) {
    ++out_.evaluated[size];
    if (!(rss < threshold_[size])) return false;
    s->rss = rss;
    s->columns.reserve(size);
    for (int e = 0; e < d; ++e)
      for (int i = 0; i < levels_[e].taken; ++i) s->columns.push_back(in_.ids[levels_[e].cand[i]]);
    return true;
  }

  // Records the subset: fixed prefixes along the path to level d, plus the
  // m free columns of level d except position `skip` (-1 = none).
  void Record(int size, double rss, int d, int m, int skip) {
    RankedSubset s;
    if (!StartSubset(size, rss, d, &s)) return;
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
      L.coef[i] = b;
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
    std::swap(L.coef[j], L.coef[j + 1]);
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

  // The node's separable weights w_j = delta_j b_j^2 (delta of the root
  // model, valid for every sub-model: subset_bounds.h) and, per size k below
  // it, lb[k] = max(lb[k], base + sum of the q smallest weights), q = f+m-k.
  void NodeBounds(Level& L, int f, int m, double base) {
    for (int j = 0; j < m; ++j) L.w[j] = root_delta_[L.cand[j]] * L.coef[j] * L.coef[j];
    std::vector<int>& o = L.order;
    for (int j = 0; j < m; ++j) o[j] = j;
    std::sort(o.begin(), o.begin() + m, [&](int a, int b) { return L.w[a] < L.w[b]; });
    const int hi = std::min(f + m - 2, win_hi_);
    double sum = L.w[o[0]];
    for (int q = 2; q <= m; ++q) {
      sum += L.w[o[q - 1]];
      const int k = f + m - q;
      if (k < win_lo_) break;
      if (k <= hi) L.lb[k] = std::max(L.lb[k], base + sum);
    }
  }

  // Bounds for the subsets below child i (drops position i, fixes 0..i-1):
  // the node's, the child's RSS, and base + w_i + the q-1 smallest weights
  // of the positions after i (every such subset drops i and q-1 of those).
  void ChildBounds(const Level& L, Level& C, int f, int m, int i, double base, bool weights,
                   int clo) {
    const int lo = std::max(clo, win_lo_), hi = std::min(f + m - 2, win_hi_);
    const double own = base + L.drop[i];
    for (int k = lo; k <= hi; ++k) C.lb[k] = std::max(L.lb[k], own);
    if (!weights) return;
    double sum = base + L.w[i];
    int q = 1;
    for (int idx = 0; idx < m; ++idx) {
      const int j = L.order[idx];
      if (j <= i) continue;
      sum += L.w[j];
      ++q;
      const int k = f + m - q;
      if (k < lo) break;
      if (k <= hi) C.lb[k] = std::max(C.lb[k], sum);
    }
  }

  // Records the prefix subsets of level d that its children need not reach:
  // the fixed columns with free positions 0..i-1 (child i's fixed set alone)
  // and with one or two more free positions j, l > i (child i's fixed set
  // plus one or two), for the sizes lo.. of the window still open. With the
  // triangle in position order, the first i positions span the first i
  // coordinates, so with a = R_{i..j, j}, c = R_{i..l, l}, y = z_{i..}:
  //   RSS(fixed + 0..i-1)         = base + sum_{l >= i} z_l^2 =: T_i,
  //   RSS(fixed + 0..i-1 + j)     = T_i - (a'y)^2 / a'a,
  //   RSS(fixed + 0..i-1 + j + l) = T_i - (a'y)^2 / a'a - (c'y)^2 / c'c,
  // c = c - (a'c / a'a) a formed explicitly (no difference of squares, which
  // nearly collinear pairs would cancel).
  void RecordPrefixes(int d, int f, int m, int lo, double base) {
    Level& L = levels_[d];
    double* tail = L.tail.data();
    tail[m] = 0.0;
    for (int l = m - 1; l >= 0; --l) tail[l] = tail[l + 1] + L.z[l] * L.z[l];
    const double* r = L.r.data();
    const double* z = L.z.data();
    auto at = [&](int row, int col) { return r[static_cast<size_t>(row) * m + col]; };
    auto open = [&](int k) {
      return k >= std::max(lo, win_lo_) && k <= win_hi_ && L.lb[k] < threshold_[k];
    };
    for (int i = 0; i <= m - 2; ++i) {
      const double t = base + tail[i];
      if (open(f + i)) RecordPrefix(f + i, t, d, i, -1, -1);
      const bool one = i <= m - 3 && open(f + i + 1), two = i <= m - 4 && open(f + i + 2);
      if (!one && !two) continue;
      for (int j = i + 1; j < m; ++j) {
        double ay = 0.0, aa = 0.0;
        for (int row = i; row <= j; ++row) ay += at(row, j) * z[row], aa += at(row, j) * at(row, j);
        const double tj = t - ay * ay / aa;
        if (one) RecordPrefix(f + i + 1, tj, d, i, j, -1);
        if (!two) continue;
        for (int l = j + 1; l < m; ++l) {
          double ac = 0.0;
          for (int row = i; row <= j; ++row) ac += at(row, j) * at(row, l);
          const double alpha = ac / aa;
          double cy = 0.0, cc = 0.0;
          for (int row = i; row <= l; ++row) {
            const double cr = at(row, l) - (row <= j ? alpha * at(row, j) : 0.0);
            cy += cr * z[row];
            cc += cr * cr;
          }
          RecordPrefix(f + i + 2, tj - cy * cy / cc, d, i, j, l);
        }
      }
    }
  }

  // Records the fixed prefixes along the path to level d, free positions
  // 0..i-1 of level d and positions j, l (-1 = none).
  void RecordPrefix(int size, double rss, int d, int i, int j, int l) {
    RankedSubset s;
    if (!StartSubset(size, rss, d, &s)) return;
    const Level& L = levels_[d];
    for (int p = 0; p < i; ++p) s.columns.push_back(in_.ids[L.cand[p]]);
    if (j >= 0) s.columns.push_back(in_.ids[L.cand[j]]);
    if (l >= 0) s.columns.push_back(in_.ids[L.cand[l]]);
    AEROID_DCHECK(static_cast<int>(s.columns.size()) == size);
    Insert(size, std::move(s));
  }

  // A node covers the sizes lo..f+m-1 of its subtree: the root from 1 on,
  // a child from its fixed count + 3 on (its fixed set alone and plus one or
  // two columns are recorded by its parent, RecordPrefixes).
  void Expand(int d, int m, double base, int lo) {
    ++out_.nodes_expanded;
    const int f = fixed_;
    Level& L = levels_[d];
    if (aborted_ || OutOfTime()) {
      aborted_ = true;
      MarkUnexplored(L.lb, lo, f + m - 1);
      return;
    }
    if (m == 0) return;
    ComputeDrops(L, m);
    if (f + m - 1 >= win_lo_ && f + m - 1 <= win_hi_)
      for (int j = 0; j < m; ++j) Record(f + m - 1, base + L.drop[j], d, m, j);
    if (m < 2 || f + m - 2 < win_lo_ || !AnyOpen(L.lb, lo, f + m - 2)) return;
    for (int i = 1; i < m; ++i)  // insertion sort, most important first
      for (int j = i; j > 0 && L.drop[j - 1] < L.drop[j]; --j) SwapAdjacent(L, m, j - 1);
    const bool weights = root_delta_.size() > 0;
    if (weights) NodeBounds(L, f, m, base);
    RecordPrefixes(d, f, m, lo, base);
    // Children with 4 or more free columns, most promising (smallest bound) first.
    for (int i = m - 5; i >= 0; --i) {
      const int fc = f + i, mc = m - i - 1, clo = fc + 3, chi = f + m - 2;
      if (clo > win_hi_) continue;
      if (!AnyOpen(L.lb, clo, chi)) {
        ++out_.nodes_pruned;
        continue;
      }
      Level& C = Resize(d + 1, mc);
      ChildBounds(L, C, f, m, i, base, weights, clo);
      if (aborted_) {
        MarkUnexplored(C.lb, clo, chi);
        continue;
      }
      if (!AnyOpen(C.lb, clo, chi)) {
        ++out_.nodes_pruned;
        continue;
      }
      const double increase = MakeChild(d, m, i);
      levels_[d].taken = i;
      fixed_ = f + i;
      Expand(d + 1, mc, base + increase, clo);
      fixed_ = f;
    }
  }

  const LeapsTreeInput& in_;
  const int m0_;
  const Eigen::VectorXd& root_delta_;  // separable weights of the root model (subset_bounds.h)
  const std::chrono::steady_clock::time_point start_;
  LeapsTreeOutput out_;
  std::vector<double> threshold_;
  std::vector<Level> levels_;
  int win_lo_ = 0, win_hi_ = -1;
  int fixed_ = 0;
  bool aborted_ = false;
};

}  // namespace

LeapsTreeOutput RunLeapsTree(const LeapsTreeInput& input) {
  AEROID_CHECK(input.r.rows() == static_cast<Eigen::Index>(input.ids.size()));
  AEROID_CHECK(input.max_size >= 0 && input.max_size <= static_cast<int>(input.ids.size()));
  AEROID_CHECK(input.num_threads >= 1);
  const auto start = std::chrono::steady_clock::now();
  const int m0 = static_cast<int>(input.ids.size()), kmax = input.max_size;
  LeapsTreeOutput out;
  out.best.resize(kmax + 1);
  out.unexplored_lower_bound.assign(kmax + 1, kInf);
  out.evaluated.assign(kmax + 1, 0);
  // The empty model and the full one are unique; the incumbents seed the rest.
  out.best[0].push_back({input.base_rss + input.z.squaredNorm(), {}});
  out.evaluated[0] = 1;
  if (m0 > 0 && m0 <= kmax) {
    out.best[m0].push_back({input.base_rss, input.ids});
    out.evaluated[m0] = 1;
  }
  if (m0 < 2 || kmax == 0) return out;
  std::vector<std::vector<RankedSubset>> seeds(kmax + 1);
  const auto found = FindIncumbents(input.r, input.z, input.base_rss, std::min(kmax, m0 - 1));
  for (size_t k = 1; k < found.size(); ++k)
    for (const auto& f : found[k]) {
      RankedSubset s{f.rss, {}};
      for (int p : f.positions) s.columns.push_back(input.ids[p]);
      seeds[k].push_back(std::move(s));
    }
  const Eigen::VectorXd delta =
      input.separable_bounds ? RefinedDropWeights(input.r) : Eigen::VectorXd();

  // Sizes 1..top are searched in windows of sizes, a fixed partition so that
  // each window's tree, and so every result, is the same whatever the
  // thread count: from below, widths 8, 4, 2, then single sizes up to the
  // middle (small subsets share the long descent from the full model, so
  // one tree for several is cheaper than one each); from above, single
  // sizes. Thread 0 takes the low windows in ascending order, thread 1 the
  // high ones in descending order, each going on with the other list when
  // its own is done; one thread alternates. A window that completes proves
  // its sizes; the first window stopped by the budget ends its thread.
  const int top = std::min(kmax, m0 - 1), mid = (top + 1) / 2;
  std::vector<std::pair<int, int>> low, high;
  for (int lo = 1, width = 8; lo <= mid; width = std::max(1, width / 2)) {
    const int hi = std::min(mid, lo + width - 1);
    low.emplace_back(lo, hi);
    lo = hi + 1;
  }
  for (int k = top; k > mid; --k) high.emplace_back(k, k);
  std::mutex mu;
  size_t next_low = 0, next_high = 0;
  int turns = 0;
  std::vector<int> owner(kmax + 1, -1);
  std::vector<char> proven(kmax + 1, 0);
  const int nt = std::min(input.num_threads, 2);
  std::vector<std::unique_ptr<LeapsTree>> trees;
  for (int t = 0; t < nt; ++t)
    trees.push_back(std::make_unique<LeapsTree>(input, delta, seeds, start));
  auto work = [&](int t) {
    for (;;) {
      std::pair<int, int> w;
      {
        std::lock_guard<std::mutex> lock(mu);
        const bool low_left = next_low < low.size(), high_left = next_high < high.size();
        if (!low_left && !high_left) return;
        bool take_low = nt == 2 ? t == 0 : (turns++ % 2 == 0);
        if (!low_left) take_low = false;
        if (!high_left) take_low = true;
        w = take_low ? low[next_low++] : high[next_high++];
        for (int k = w.first; k <= w.second; ++k) owner[k] = t;
      }
      const auto t0 = std::chrono::steady_clock::now();
      const int64_t n0 = trees[t]->out().nodes_expanded;
      const bool done = trees[t]->SearchWindow(w.first, w.second);
      SubsetSearchWindow report;
      report.min_size = w.first, report.max_size = w.second, report.thread = t;
      report.nodes_expanded = trees[t]->out().nodes_expanded - n0;
      report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      report.completed = done;
      std::lock_guard<std::mutex> lock(mu);
      out.windows.push_back(report);
      for (int k = w.first; k <= w.second; ++k) proven[k] = done;
      if (!done) return;
    }
  };
  ParallelFor(nt, nt, work);  // a body per thread, claiming windows above

  // Root bounds for sizes no window reached: RSS(full) plus the separable
  // bound of the root model.
  std::vector<double> root_lb(kmax + 1, input.base_rss);
  if (delta.size() > 0) {
    const Eigen::VectorXd b = input.r.triangularView<Eigen::Upper>().solve(input.z);
    std::vector<double> w(m0);
    for (int j = 0; j < m0; ++j) w[j] = delta[j] * b[j] * b[j];
    std::sort(w.begin(), w.end());
    double sum = 0.0;
    for (int q = 1; q <= m0; ++q) {
      sum += w[q - 1];
      if (m0 - q <= kmax) root_lb[m0 - q] = input.base_rss + sum;
    }
  }
  for (int k = 1; k <= top; ++k) {
    const int t = owner[k];
    if (t < 0) {
      out.best[k] = seeds[k];
      std::sort(out.best[k].begin(), out.best[k].end(),
                [](const RankedSubset& a, const RankedSubset& b) { return a.rss < b.rss; });
      if (static_cast<int>(out.best[k].size()) > input.num_best) out.best[k].resize(input.num_best);
      out.unexplored_lower_bound[k] = root_lb[k];
      continue;
    }
    LeapsTreeOutput& o = trees[t]->out();
    out.best[k] = o.best[k];
    out.unexplored_lower_bound[k] = proven[k] ? kInf : o.unexplored_lower_bound[k];
  }
  for (const auto& tree : trees) {
    const LeapsTreeOutput& o = tree->out();
    out.nodes_expanded += o.nodes_expanded;
    out.nodes_pruned += o.nodes_pruned;
    for (int k = 0; k <= kmax; ++k) out.evaluated[k] += o.evaluated[k];
  }
  out.completed = true;
  for (int k = 1; k <= top; ++k) out.completed = out.completed && proven[k];
  std::sort(out.windows.begin(), out.windows.end(),
            [](const SubsetSearchWindow& a, const SubsetSearchWindow& b) {
              return a.min_size < b.min_size;
            });
  return out;
}

}  // namespace aeroid::internal
