// Size-selection criteria and cross-validation across maneuvers (see
// subset_selection_criteria.h).
#include "estimation/subset_selection_criteria.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "core/error.h"
#include "core/parallel.h"

namespace aeroid {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Coefficients of forced + set on a reduced accumulator whose first f columns
// are the forced ones and whose next ones are the union of the candidates.
Eigen::VectorXd FitForcedPlus(const QrAccumulator& red, int f, const std::vector<int>& pos) {
  const Eigen::MatrixXd& r = red.r_factor();
  const Eigen::VectorXd& z = red.qt_residual();
  const int q = red.num_columns(), k = static_cast<int>(pos.size());
  Eigen::VectorXd b(f + k);
  Eigen::VectorXd bs = Eigen::VectorXd::Zero(k);
  if (k > 0) {
    // A candidate the remaining maneuvers do not excite (a speed brake used
    // in the left-out maneuver only) has a column of rounding noise, which
    // the pivoted QR, relative to its own largest pivot, would take for
    // rank: it is left out of the fit (coefficient 0) instead.
    const double floor = 1e-12 * std::max(r.diagonal().cwiseAbs().maxCoeff(), 1e-300);
    std::vector<int> excited;
    for (int j = 0; j < k; ++j)
      if (r.col(pos[j]).tail(q - f).norm() > floor) excited.push_back(j);
    if (!excited.empty()) {
      Eigen::MatrixXd a(q - f, static_cast<Eigen::Index>(excited.size()));
      for (size_t e = 0; e < excited.size(); ++e) a.col(e) = r.col(pos[excited[e]]).tail(q - f);
      const Eigen::VectorXd solved = a.colPivHouseholderQr().solve(z.tail(q - f));
      for (size_t e = 0; e < excited.size(); ++e) bs[excited[e]] = solved[e];
    }
  }
  const auto rff = r.topLeftCorner(f, f);
  const double scale = f > 0 ? rff.diagonal().cwiseAbs().maxCoeff() : 0.0;
  const bool regular = f == 0 || rff.diagonal().cwiseAbs().minCoeff() > 1e-12 * scale;
  if (regular) {
    Eigen::VectorXd rhs = z.head(f);
    for (int j = 0; j < k; ++j) rhs -= r.col(pos[j]).head(f) * bs[j];
    b.head(f) = rff.triangularView<Eigen::Upper>().solve(rhs);
    b.tail(k) = bs;
    return b;
  }
  // A forced column not excited by the remaining maneuvers: pivoted fit.
  Eigen::MatrixXd a(q, f + k);
  a.leftCols(f) = r.leftCols(f);
  for (int j = 0; j < k; ++j) a.col(f + j) = r.col(pos[j]);
  return a.colPivHouseholderQr().solve(z);
}

std::string ColumnLabel(const ColoredInformation& colour, int column) {
  if (colour.column_names && column >= 0 && column < static_cast<int>(colour.column_names->size()))
    return (*colour.column_names)[column];
  return fmt::format("column {}", column);
}

template <typename T>
int ArgMin(const std::vector<SizeCriteriaRow>& rows, T SizeCriteriaRow::*field) {
  int best = -1;
  for (size_t k = 0; k < rows.size(); ++k) {
    const double v = rows[k].*field;
    if (std::isnan(v)) continue;
    if (best < 0 || v < rows[best].*field) best = static_cast<int>(k);
  }
  return best;
}

}  // namespace

bool SizeSelectionOptions::IsValid(std::string* error) const {
  if (recommend != "cv" && recommend != "bic" && recommend != "bic_effective" &&
      recommend != "pse" && recommend != "knee" && recommend != "colored_t") {
    if (error)
      *error = "recommend must be one of colored_t, cv, bic, bic_effective, pse, knee (got '" +
               recommend + "')";
    return false;
  }
  if (!(colored_t_min > 0.0) || !std::isfinite(colored_t_min)) {
    if (error) *error = "colored_t_min must be > 0 and finite";
    return false;
  }
  if (!(residual_autocorrelation >= 0.0 && residual_autocorrelation < 1.0)) {
    if (error) *error = "residual_autocorrelation must be in [0, 1)";
    return false;
  }
  return true;
}

std::vector<std::vector<double>> CrossValidationErrors(
    const std::vector<QrAccumulator>& maneuvers, const std::vector<int>& forced,
    const std::vector<std::vector<int>>& column_sets, int num_threads) {
  const int num_groups = static_cast<int>(maneuvers.size());
  AEROID_CHECK(num_groups >= 2);
  std::vector<int> order = forced, where(maneuvers.front().num_columns(), -1);
  for (const auto& set : column_sets)
    for (int c : set)
      if (where[c] < 0) order.push_back(c), where[c] = 0;
  for (size_t j = 0; j < order.size(); ++j) where[order[j]] = static_cast<int>(j);
  const int f = static_cast<int>(forced.size());
  const std::vector<QrAccumulator> others = LeaveOneOutMerges(maneuvers);
  std::vector<std::vector<double>> err(column_sets.size(), std::vector<double>(num_groups));
  ParallelFor(num_groups, num_threads, [&](int g) {
    const QrAccumulator red = others[g].ReducedTo(order);
    for (size_t s = 0; s < column_sets.size(); ++s) {
      std::vector<int> pos, cols = forced;
      for (int c : column_sets[s]) pos.push_back(where[c]), cols.push_back(c);
      err[s][g] = maneuvers[g].SumOfSquaresAt(cols, FitForcedPlus(red, f, pos));
    }
  });
  return err;
}

SubsetTRatios ColoredTRatios(const QrAccumulator& total, const Eigen::MatrixXd& middle,
                             const std::vector<int>& forced, const std::vector<int>& subset) {
  const int p = total.num_columns();
  AEROID_CHECK(middle.rows() == p && middle.cols() == p);
  std::vector<int> cols = forced;
  cols.insert(cols.end(), subset.begin(), subset.end());
  const int q = static_cast<int>(cols.size()), f = static_cast<int>(forced.size());
  SubsetTRatios out;
  if (subset.empty()) return out;
  Eigen::MatrixXd a(p, q);
  for (int j = 0; j < q; ++j) a.col(j) = total.r_factor().col(cols[j]);
  // M = a'a scaled to unit diagonal; its pseudo-inverse on the directions
  // above 1e-12 of the largest eigenvalue.
  const Eigen::MatrixXd m = a.transpose() * a;
  Eigen::VectorXd scale(q);
  for (int j = 0; j < q; ++j) scale[j] = m(j, j) > 0.0 ? 1.0 / std::sqrt(m(j, j)) : 0.0;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scale.asDiagonal() * m * scale.asDiagonal());
  const Eigen::VectorXd& ev = eig.eigenvalues();
  const double tol = 1e-12 * std::max(ev.maxCoeff(), 1e-300);
  Eigen::VectorXd inv(q);
  std::vector<bool> null_column(q, false);
  for (int k = 0; k < q; ++k) {
    inv[k] = ev[k] > tol ? 1.0 / ev[k] : 0.0;
    if (ev[k] <= tol)
      for (int j = 0; j < q; ++j)
        if (std::abs(eig.eigenvectors()(j, k)) > 0.1) null_column[j] = true;
  }
  const Eigen::MatrixXd m_inv = scale.asDiagonal() * eig.eigenvectors() * inv.asDiagonal() *
                                eig.eigenvectors().transpose() * scale.asDiagonal();
  const Eigen::VectorXd b = m_inv * (a.transpose() * total.qt_residual());
  Eigen::MatrixXd mid(q, q);
  for (int i = 0; i < q; ++i)
    for (int j = 0; j < q; ++j) mid(i, j) = middle(cols[i], cols[j]);
  const double n = static_cast<double>(total.num_rows());
  const double dof = n > q ? n / (n - q) : 1.0;
  const double rss = std::max(total.total_sum_of_squares() -
                                  2.0 * b.dot(a.transpose() * total.qt_residual()) + b.dot(m * b),
                              0.0);
  const double s2 = n > q ? rss / (n - q) : 0.0;
  const Eigen::MatrixXd w = m_inv.rightCols(q - f);  // M^+ e_j for the subset's j
  for (int j = f; j < q; ++j) {
    const double colored = dof * w.col(j - f).dot(mid * w.col(j - f));
    const double white = s2 * m_inv(j, j);
    const bool ok = !null_column[j] && scale[j] > 0.0;
    out.colored.push_back(ok && colored > 0.0 ? std::abs(b[j]) / std::sqrt(colored) : 0.0);
    out.white.push_back(ok && white > 0.0 ? std::abs(b[j]) / std::sqrt(white) : 0.0);
  }
  return out;
}

int KneeOfCurve(const std::vector<double>& rss) {
  const int n = static_cast<int>(rss.size());
  if (n < 3) return n - 1;
  const double floor = 1e-12 * std::max(rss.front(), 1e-300);
  auto lg = [&](double v) { return std::log(std::max(v, 0.0) + floor); };
  const double top = lg(rss.front()), bottom = lg(rss.back());
  if (!(top - bottom > 0.0)) return 0;
  int best = 0;
  double best_gap = 0.0;
  for (int k = 0; k < n; ++k) {
    const double x = double(k) / (n - 1);
    const double y = (lg(rss[k]) - bottom) / (top - bottom);
    const double gap = (1.0 - x) - y;  // below the chord from (0,1) to (1,0)
    if (gap > best_gap) best_gap = gap, best = k;
  }
  return best;
}

SizeChoice ChooseSubsetSize(const SubsetSearchResult& search,
                            const std::vector<QrAccumulator>& maneuvers,
                            const SizeSelectionOptions& options, const ColoredInformation& colour) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("size selection options", error);
  SizeChoice out;
  const double n = static_cast<double>(search.num_rows);
  const int f = static_cast<int>(search.forced.size());
  const int n_full = f + static_cast<int>(search.candidates.size());
  const double sigma2 = n > n_full ? search.rss_full / (n - n_full) : kNaN;
  const double rho = options.residual_autocorrelation;
  out.residual_autocorrelation = rho;
  out.effective_samples = std::max(1.0, n * (1.0 - rho) / (1.0 + rho));
  const double ne = out.effective_samples;
  std::vector<std::vector<int>> sets;
  for (const auto& s : search.sizes) {
    if (s.best.empty()) break;
    SizeCriteriaRow row;
    row.size = s.size;
    row.num_parameters = s.size + f;
    row.rss = s.best.front().rss;
    row.pse = row.rss / n + 2.0 * sigma2 * row.num_parameters / n;
    row.bic = n * std::log(std::max(row.rss, 1e-300) / n) + row.num_parameters * std::log(n);
    row.bic_effective =
        ne * std::log(std::max(row.rss, 1e-300) / n) + row.num_parameters * std::log(ne);
    row.cv = row.cv_standard_error = kNaN;
    const bool colored = colour.total && colour.middle;
    row.weakest_t_colored = row.weakest_t_white = colored ? kInf : kNaN;
    if (colored && !s.best.front().columns.empty()) {
      const std::vector<int>& subset = s.best.front().columns;
      const SubsetTRatios t = ColoredTRatios(*colour.total, *colour.middle, search.forced, subset);
      for (size_t j = 0; j < subset.size(); ++j)
        if (t.colored[j] < row.weakest_t_colored) {
          row.weakest = subset[j];
          row.weakest_t_colored = t.colored[j];
          row.weakest_t_white = t.white[j];
        }
    }
    row.proven_optimal = s.proven_optimal;
    row.subsets_evaluated = s.subsets_evaluated;
    out.rows.push_back(row);
    sets.push_back(s.best.front().columns);
  }
  const int groups = static_cast<int>(maneuvers.size());
  std::vector<std::vector<double>> err;
  if (groups >= 2 && !out.rows.empty()) {
    err = CrossValidationErrors(maneuvers, search.forced, sets, options.num_threads);
    for (size_t k = 0; k < out.rows.size(); ++k) {
      double sum = 0.0, sum2 = 0.0;
      for (double e : err[k]) sum += e;
      const double mean = sum / n;
      for (double e : err[k]) sum2 += std::pow(e * groups / n - mean, 2);
      out.rows[k].cv = mean;
      out.rows[k].cv_standard_error = std::sqrt(sum2 / (groups - 1) / groups);
    }
  }
  out.pse_size = ArgMin(out.rows, &SizeCriteriaRow::pse);
  out.bic_size = ArgMin(out.rows, &SizeCriteriaRow::bic);
  out.bic_effective_size = ArgMin(out.rows, &SizeCriteriaRow::bic_effective);
  out.cv_size = ArgMin(out.rows, &SizeCriteriaRow::cv);
  int cv_min = out.cv_size;
  if (out.cv_size >= 0 && options.cv_one_standard_error) {
    // Paired over maneuvers: maneuvers differ far more from one another than
    // sizes do on the same maneuver, so the standard error of the difference
    // (not of the CV itself) says whether a smaller size is really worse.
    for (int k = 0; k < cv_min; ++k) {
      double sum = 0.0, sum2 = 0.0;
      std::vector<double> d(groups);
      for (int g = 0; g < groups; ++g) sum += d[g] = (err[k][g] - err[cv_min][g]) * groups / n;
      const double mean = sum / groups;
      for (double x : d) sum2 += (x - mean) * (x - mean);
      if (mean <= std::sqrt(sum2 / (groups - 1) / groups)) {
        out.cv_size = k;
        break;
      }
    }
  }
  std::vector<double> curve;
  for (const auto& r : out.rows) curve.push_back(r.rss);
  out.knee_size = KneeOfCurve(curve);
  out.colored_t_min = options.colored_t_min;
  // Up from size 0, as forward stepwise regression stops at the first term
  // below its F-to-enter: a larger size that passes again past a failing one
  // (the best subset of a size is not nested in the next) is not taken, for
  // it passes by trading a true knot for a collinear mix of others.
  for (const auto& r : out.rows) {
    if (!(r.weakest_t_colored >= options.colored_t_min)) break;
    out.colored_t_size = r.size;
  }

  std::string pick = options.recommend;
  if (pick == "cv" && out.cv_size < 0) pick = "bic";
  if (pick == "colored_t" && out.colored_t_size < 0) pick = "bic_effective";
  out.criterion = pick;
  if (pick == "colored_t") {
    out.recommended_size = out.colored_t_size;
    out.reason = fmt::format(
        "every candidate of every size up to this one is at least {:g} coloured bounds from zero",
        options.colored_t_min);
    const int next = out.colored_t_size + 1;
    if (next < static_cast<int>(out.rows.size()) && out.rows[next].weakest >= 0)
      out.reason += fmt::format(" (size {}'s weakest, {}, is at {:.2f}, white {:.2f})", next,
                                ColumnLabel(colour, out.rows[next].weakest),
                                out.rows[next].weakest_t_colored, out.rows[next].weakest_t_white);
  } else if (pick == "cv") {
    out.recommended_size = out.cv_size;
    out.reason = options.cv_one_standard_error && cv_min != out.cv_size
                     ? fmt::format(
                           "cross-validation across {} maneuvers: smallest size within "
                           "one standard error of the minimum (size {})",
                           groups, cv_min)
                     : fmt::format("cross-validation across {} maneuvers is least", groups);
  } else if (pick == "bic") {
    out.recommended_size = out.bic_size;
    out.reason = groups >= 2 || options.recommend == "bic"
                     ? "BIC is least"
                     : "BIC is least (fewer than two maneuvers: no cross-validation)";
  } else if (pick == "bic_effective") {
    out.recommended_size = out.bic_effective_size;
    out.reason = fmt::format(
        "BIC with the effective sample size is least (N_e = {:.0f} of N = {:.0f}, lag-1 "
        "autocorrelation {:.3f})",
        ne, n, rho);
    if (options.recommend == "colored_t")
      out.reason += " (colored_t asked for, but no coloured information was given)";
  } else if (pick == "pse") {
    out.recommended_size = out.pse_size;
    out.reason = "predicted squared error is least";
  } else {
    out.recommended_size = out.knee_size;
    out.reason = "knee of the residual curve";
  }
  auto show = [](int k) { return k < 0 ? std::string("n/a") : std::to_string(k); };
  out.reason += fmt::format("; coloured t {}, PSE {}, BIC {}, BICe {}, CV {}, knee {}",
                            show(out.colored_t_size), show(out.pse_size), show(out.bic_size),
                            show(out.bic_effective_size), show(out.cv_size), show(out.knee_size));
  // The criteria that count evidence (the knee only reads the curve's shape).
  const int candidates = static_cast<int>(search.candidates.size());
  int lo = candidates, hi = -1;
  for (int k :
       {out.colored_t_size, out.pse_size, out.bic_size, out.bic_effective_size, out.cv_size})
    if (k >= 0) lo = std::min(lo, k), hi = std::max(hi, k);
  if (hi - lo > std::max(3, candidates / 4)) {
    out.disagreement = fmt::format(
        "of {} candidates, BIC keeps {}, PSE {}, CV {}, BICe {}, coloured t {}: BIC and PSE "
        "weigh a term by its white t-ratio, every one of the N = {:.0f} samples independent and "
        "the calibration exact (lag-1 autocorrelation {:.3f}, AR(1) N_e = {:.0f})",
        candidates, show(out.bic_size), show(out.pse_size), show(out.cv_size),
        show(out.bic_effective_size), show(out.colored_t_size), n, rho, ne);
    const int next = lo + 1;
    if (next < static_cast<int>(out.rows.size()) && out.rows[next].weakest >= 0)
      out.disagreement += fmt::format(
          "; size {}'s weakest candidate, {}, is {:.1f} white bounds from zero but {:.1f} "
          "coloured ones (the residuals' full correlation and the calibration's uncertainty "
          "counted)",
          next, ColumnLabel(colour, out.rows[next].weakest), out.rows[next].weakest_t_white,
          out.rows[next].weakest_t_colored);
  }
  if (out.recommended_size >= 0 && !out.rows[out.recommended_size].proven_optimal)
    out.reason += " (that size is best found, not proven optimal)";
  return out;
}

}  // namespace aeroid
