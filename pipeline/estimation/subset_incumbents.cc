// Forward selection, backward elimination and replacement search on an R
// factor (see subset_incumbents.h). Everything by Householder reflections
// and triangular solves on R; normal equations are never formed.
#include "estimation/subset_incumbents.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Householder>
#include <Eigen/QR>

#include "core/error.h"

namespace aeroid::internal {
namespace {

// Forward selection: subsets of sizes 1..max_size, each adding the column
// that lowers the RSS most.
std::vector<std::vector<int>> Forward(const Eigen::MatrixXd& r0, const Eigen::VectorXd& z0,
                                      int max_size) {
  const int m = static_cast<int>(r0.rows());
  Eigen::MatrixXd a = r0.triangularView<Eigen::Upper>();
  Eigen::VectorXd z = z0;
  std::vector<int> chosen;
  std::vector<bool> used(m, false);
  std::vector<std::vector<int>> out;
  Eigen::VectorXd work(m + 1);
  for (int t = 0; t < m && t < max_size; ++t) {
    int best = -1;
    double best_gain = -1.0;
    for (int j = 0; j < m; ++j) {
      if (used[j]) continue;
      const double v2 = a.col(j).tail(m - t).squaredNorm();
      const double gain = v2 > 0 ? std::pow(a.col(j).tail(m - t).dot(z.tail(m - t)), 2) / v2 : 0;
      if (gain > best_gain) best_gain = gain, best = j;
    }
    used[best] = true;
    chosen.push_back(best);
    Eigen::VectorXd essential;
    double tau, beta;
    a.col(best).tail(m - t).makeHouseholder(essential, tau, beta);
    a.bottomRows(m - t).applyHouseholderOnTheLeft(essential, tau, work.data());
    z.tail(m - t).applyHouseholderOnTheLeft(essential, tau, work.data());
    out.push_back(chosen);
  }
  return out;
}

// Backward elimination: subsets of sizes m-1 down to 1, each dropping the
// column whose loss raises the RSS least; out[k] has size k.
std::vector<std::vector<int>> Backward(const Eigen::MatrixXd& r0, const Eigen::VectorXd& z0) {
  const int m = static_cast<int>(r0.rows());
  std::vector<std::vector<int>> out(m + 1);
  Eigen::MatrixXd r = r0.triangularView<Eigen::Upper>();
  Eigen::VectorXd z = z0;
  std::vector<int> ids(m);
  for (int j = 0; j < m; ++j) ids[j] = j;
  out[m] = ids;
  for (int k = m; k > 1; --k) {
    const Eigen::MatrixXd rinv =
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
    ids.erase(ids.begin() + drop);
    out[k - 1] = ids;
  }
  return out;
}

// RSS of the fit on `s` by one Householder QR of [R(:,s) z].
double SubsetRss(const Eigen::MatrixXd& r, const Eigen::VectorXd& z, double base_rss,
                 const std::vector<int>& s) {
  const int m = static_cast<int>(r.rows()), k = static_cast<int>(s.size());
  Eigen::MatrixXd h(m, k + 1);
  for (int j = 0; j < k; ++j) {  // entries of r below the diagonal are not read
    h.col(j).setZero();
    h.col(j).head(s[j] + 1) = r.col(s[j]).head(s[j] + 1);
  }
  h.col(k) = z;
  if (k == m) return base_rss;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(h);  // the residual is (R(k,k), 0, ...)
  const double res = qr.matrixQR()(k, k);
  return base_rss + res * res;
}

}  // namespace

IncumbentSubset ExchangeSearch(const Eigen::MatrixXd& r, const Eigen::VectorXd& z, double base_rss,
                               std::vector<int> s, int max_swaps) {
  const int m = static_cast<int>(r.rows()), k = static_cast<int>(s.size());
  IncumbentSubset out;
  if (k == 0 || k == m) {
    std::sort(s.begin(), s.end());
    out.positions = s;
    out.rss = SubsetRss(r, z, base_rss, s);
    return out;
  }
  Eigen::MatrixXd a(m, m + 1);
  Eigen::VectorXd work(m + 1);
  std::vector<int> outside;
  for (int swaps = 0;; ++swaps) {
    // QR of the subset's columns, applied to every column and z: the top k
    // rows hold R_S and each other column's part in span(S), the rest the
    // parts orthogonal to S.
    a.leftCols(m) = r.triangularView<Eigen::Upper>();
    a.col(m) = z;
    for (int t = 0; t < k; ++t) {
      Eigen::VectorXd essential;
      double tau, beta;
      a.col(s[t]).tail(m - t).makeHouseholder(essential, tau, beta);
      a.bottomRows(m - t).applyHouseholderOnTheLeft(essential, tau, work.data());
    }
    std::vector<bool> in(m, false);
    for (int j : s) in[j] = true;
    outside.clear();
    for (int j = 0; j < m; ++j)
      if (!in[j]) outside.push_back(j);
    Eigen::MatrixXd rs(k, k);
    for (int t = 0; t < k; ++t) rs.col(t) = a.col(s[t]).head(k);
    const double rss = base_rss + a.col(m).tail(m - k).squaredNorm();
    out.rss = rss;
    out.positions = s;
    if (swaps >= max_swaps) break;
    // Removing s[i] loses the direction u_i (row i of R_S^-1, normalised) of
    // span(S); adding column j then gains (h_j + p e)^2 / (n_j + p^2) with
    // p = u_i'a_j, e = u_i'c, h_j = xhat_j'res, n_j = |xhat_j|^2.
    Eigen::MatrixXd u = rs.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(k, k));
    for (int i = 0; i < k; ++i) u.row(i).normalize();
    const Eigen::VectorXd e = u * a.col(m).head(k);
    const Eigen::VectorXd res = a.col(m).tail(m - k);
    double best = rss * (1.0 - 1e-12);
    int bi = -1, bj = -1;
    for (int j : outside) {
      const Eigen::VectorXd p = u * a.col(j).head(k);
      const double h = a.col(j).tail(m - k).dot(res), n = a.col(j).tail(m - k).squaredNorm();
      for (int i = 0; i < k; ++i) {
        const double g = h + p[i] * e[i];
        const double cand = rss + e[i] * e[i] - g * g / (n + p[i] * p[i]);
        if (cand < best) best = cand, bi = i, bj = j;
      }
    }
    if (bi < 0) break;
    s[bi] = bj;
  }
  std::sort(out.positions.begin(), out.positions.end());
  out.rss = SubsetRss(r, z, base_rss, out.positions);
  return out;
}

std::vector<std::vector<IncumbentSubset>> FindIncumbents(const Eigen::MatrixXd& r,
                                                         const Eigen::VectorXd& z, double base_rss,
                                                         int max_size) {
  const int m = static_cast<int>(r.rows());
  AEROID_CHECK(max_size >= 0 && max_size <= m);
  std::vector<std::vector<IncumbentSubset>> out(max_size + 1);
  const auto forward = Forward(r, z, max_size);
  const auto backward = Backward(r, z);
  for (int k = 1; k <= max_size; ++k) {
    std::vector<std::vector<int>> starts = {forward[k - 1], backward[k]};
    // The best subset one size down plus the column forward selection added
    // next is a third start: best subsets of neighbouring sizes often nest.
    if (k > 1 && !out[k - 1].empty()) {
      std::vector<int> grown = out[k - 1][0].positions;
      for (int j : forward[k - 1])
        if (std::find(grown.begin(), grown.end(), j) == grown.end()) {
          grown.push_back(j);
          break;
        }
      if (static_cast<int>(grown.size()) == k) starts.push_back(grown);
    }
    auto& list = out[k];
    for (auto& start : starts) {
      IncumbentSubset s = ExchangeSearch(r, z, base_rss, start);
      bool seen = false;
      for (const auto& e : list) seen = seen || e.positions == s.positions;
      if (!seen) list.push_back(std::move(s));
    }
    std::sort(list.begin(), list.end(),
              [](const IncumbentSubset& x, const IncumbentSubset& y) { return x.rss < y.rss; });
  }
  return out;
}

}  // namespace aeroid::internal
