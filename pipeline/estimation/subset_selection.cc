// Per-equation subset selection and its report (see subset_selection.h).
#include "estimation/subset_selection.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace aeroid {
namespace {

std::string Num(double v) { return std::isnan(v) ? "n/a" : fmt::format("{:.6g}", v); }

}  // namespace

bool SubsetSelectionOptions::IsValid(std::string* error) const {
  if (!(min_excitation >= 0.0 && min_excitation < 1.0)) {
    if (error) *error = "min_excitation must be in [0, 1)";
    return false;
  }
  return search.IsValid(error) && size.IsValid(error);
}

std::vector<double> ExcitationShares(const QrAccumulator& total, const CandidateGroup& group) {
  const Eigen::MatrixXd& r = total.r_factor();
  const size_t n = group.columns.size();
  std::vector<double> info(n), best(n, 0.0), share(n, 0.0);
  for (size_t i = 0; i < n; ++i) info[i] = r.col(group.columns[i]).squaredNorm();
  auto term = [&](size_t i) { return group.terms.empty() ? static_cast<int>(i) : group.terms[i]; };
  for (size_t i = 0; i < n; ++i)
    for (size_t k = 0; k < n; ++k)
      if (term(k) == term(i)) best[i] = std::max(best[i], info[k]);
  for (size_t i = 0; i < n; ++i) share[i] = best[i] > 0.0 ? info[i] / best[i] : 0.0;
  return share;
}

std::vector<std::string> EquationSelection::RecommendedTerms() const {
  std::vector<std::string> out;
  const int k = choice.recommended_size;
  if (k < 0 || k >= static_cast<int>(search.sizes.size()) || search.sizes[k].best.empty())
    return out;
  for (int c : search.sizes[k].best.front().columns)
    out.push_back(c < static_cast<int>(column_names.size()) ? column_names[c]
                                                            : fmt::format("column {}", c));
  return out;
}

std::string EquationSelection::Table() const {
  std::string t = fmt::format(
      "{}: {} candidates, {} forced in, N = {}; residuals' lag-1 autocorrelation {:.3f}, "
      "effective N_e = {:.0f} (BICe)\n",
      name, search.candidates.size(), search.forced.size(), search.num_rows,
      choice.residual_autocorrelation, choice.effective_samples);
  t += fmt::format("{:>4} {:>5} {:>13} {:>13} {:>13} {:>13} {:>13} {:>8} {:>8} {:>11} {:>12}  {}\n",
                   "size", "param", "RSS", "PSE", "BIC", "BICe", "CV", "t_col", "t_white", "status",
                   "subsets", "chosen by");
  for (const auto& r : choice.rows) {
    std::string marks;
    auto mark = [&](int k, const char* what) {
      if (k == r.size) marks += marks.empty() ? what : std::string(",") + what;
    };
    mark(choice.pse_size, "PSE");
    mark(choice.bic_size, "BIC");
    mark(choice.bic_effective_size, "BICe");
    mark(choice.cv_size, "CV");
    mark(choice.knee_size, "knee");
    mark(choice.colored_t_size, "t");
    if (r.size == choice.recommended_size) marks += "  <== recommended";
    auto tnum = [](double v) {
      return std::isnan(v) ? std::string("n/a") : std::isinf(v) ? "-" : fmt::format("{:.2f}", v);
    };
    t += fmt::format("{:>4} {:>5} {:>13} {:>13} {:>13} {:>13} {:>13} {:>8} {:>8} {:>11} {:>12}  {}",
                     r.size, r.num_parameters, Num(r.rss), Num(r.pse), Num(r.bic),
                     Num(r.bic_effective), Num(r.cv), tnum(r.weakest_t_colored),
                     tnum(r.weakest_t_white), r.proven_optimal ? "proven" : "best-found",
                     r.subsets_evaluated, marks);
    if (r.size > 0 && r.size < static_cast<int>(search.sizes.size()) &&
        !search.sizes[r.size].best.empty()) {
      t += "  [";
      for (size_t i = 0; i < search.sizes[r.size].best.front().columns.size(); ++i) {
        const int c = search.sizes[r.size].best.front().columns[i];
        t += (i ? " " : "") + (c < static_cast<int>(column_names.size())
                                   ? column_names[c]
                                   : fmt::format("column {}", c));
      }
      t += "]";
    }
    t += "\n";
  }
  t += fmt::format("recommended size {} ({}): {}\n", choice.recommended_size, choice.criterion,
                   choice.reason);
  if (!choice.disagreement.empty()) t += "criteria disagree: " + choice.disagreement + "\n";
  if (!not_excited.empty()) {
    t += fmt::format(
        "not searched, the data do not excite them (information below {} of their term's "
        "best-excited knot's):",
        min_excitation);
    for (size_t i = 0; i < not_excited.size(); ++i) {
      const int c = not_excited[i];
      t += fmt::format(
          " {} ({:.2g})",
          c < static_cast<int>(column_names.size()) ? column_names[c] : fmt::format("column {}", c),
          not_excited_share[i]);
    }
    t += "\n";
  }
  if (!dependent.empty()) {
    // Two splines of one equation both sum to one (a constant); the column
    // that closes such a loop cannot change any RSS and is not searched.
    t += "not searched, linearly dependent on the columns before them:";
    for (const int c : dependent)
      t += " " + (c < static_cast<int>(column_names.size()) ? column_names[c]
                                                            : fmt::format("column {}", c));
    t += "\n";
  }
  const auto terms = RecommendedTerms();
  if (!terms.empty()) {
    t += "terms:";
    for (const auto& s : terms) t += " " + s;
    t += "\n";
  }
  return t;
}

std::string SubsetSelectionSummary::BriefReport() const {
  std::string s;
  for (const auto& e : equations) {
    s += fmt::format("{}: size {} of {} recommended ({}); {}\n", e.name, e.choice.recommended_size,
                     e.search.candidates.size(), e.choice.reason, e.search.BriefReport());
    if (!e.not_excited.empty())
      s += fmt::format("  {}: {} candidate(s) not excited by the data, not searched\n", e.name,
                       e.not_excited.size());
    if (!e.choice.disagreement.empty())
      s += "  " + e.name + ": criteria disagree: " + e.choice.disagreement + "\n";
  }
  s += fmt::format(
      "structure determination: {} equation(s), {:.3f} s, {}\n", equations.size(), seconds,
      all_proven ? "all sizes proven optimal" : "some sizes only best found (time budget)");
  return s;
}

std::string SubsetSelectionSummary::FullReport() const {
  std::string s = BriefReport();
  for (const auto& e : equations) s += "\n" + e.Table();
  return s;
}

SubsetSelectionSummary SelectSubsets(const std::vector<QrAccumulator>& maneuvers,
                                     const std::vector<std::string>& column_names,
                                     const std::vector<CandidateGroup>& equations,
                                     const std::vector<int>& forced,
                                     const SubsetSelectionOptions& options,
                                     const Eigen::MatrixXd& colored_middle) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("structure determination options", error);
  if (maneuvers.empty())
    throw InputError("structure determination", "no maneuver was accumulated",
                     "give at least one maneuver's Jacobian rows");
  const int p = maneuvers.front().num_columns();
  for (size_t g = 0; g < maneuvers.size(); ++g)
    if (maneuvers[g].num_columns() != p)
      throw InputError(fmt::format("structure determination maneuver {}", g),
                       "its accumulator has a different column count",
                       "accumulate every maneuver over the same parameter vector");
  if (colored_middle.size() > 0 && (colored_middle.rows() != p || colored_middle.cols() != p))
    throw InputError(
        "structure determination coloured middle matrix",
        fmt::format("{} x {} for {} columns", colored_middle.rows(), colored_middle.cols(), p),
        "give the p x p middle matrix of the problem's columns or none");
  if (!column_names.empty() && static_cast<int>(column_names.size()) != p)
    throw InputError("structure determination column names",
                     fmt::format("{} names for {} columns", column_names.size(), p),
                     "give one name per column or none");
  const auto start = std::chrono::steady_clock::now();
  const QrAccumulator total = MergeAll(maneuvers);
  SubsetSelectionSummary summary;
  summary.all_proven = true;
  // The excitation rule: each group's candidates the data excite.
  std::vector<CandidateGroup> excited(equations.size());
  std::vector<std::vector<int>> not_excited(equations.size());
  std::vector<std::vector<double>> not_excited_share(equations.size());
  for (size_t e = 0; e < equations.size(); ++e) {
    const std::vector<double> share = ExcitationShares(total, equations[e]);
    excited[e].name = equations[e].name;
    for (size_t i = 0; i < equations[e].columns.size(); ++i) {
      if (share[i] > 0.0 && share[i] >= options.min_excitation) {
        excited[e].columns.push_back(equations[e].columns[i]);
      } else {
        not_excited[e].push_back(equations[e].columns[i]);
        not_excited_share[e].push_back(share[i]);
      }
    }
  }
  for (size_t e = 0; e < equations.size(); ++e) {
    std::vector<int> held = forced;
    if (options.hold_other_equations_in_model)
      for (size_t o = 0; o < equations.size(); ++o)
        if (o != e) held.insert(held.end(), excited[o].columns.begin(), excited[o].columns.end());
    EquationSelection sel;
    sel.name = equations[e].name;
    sel.column_names = column_names;
    sel.not_excited = not_excited[e];
    sel.not_excited_share = not_excited_share[e];
    sel.min_excitation = options.min_excitation;
    sel.search = FindBestSubsets(total, excited[e].columns, held, options.search);
    for (const int c : sel.search.excluded_dependent)
      if (std::find(excited[e].columns.begin(), excited[e].columns.end(), c) !=
          excited[e].columns.end())
        sel.dependent.push_back(c);
    ColoredInformation colour;
    if (colored_middle.size() > 0) {
      colour.total = &total;
      colour.middle = &colored_middle;
    }
    if (!column_names.empty()) colour.column_names = &column_names;
    sel.choice = ChooseSubsetSize(sel.search,
                                  maneuvers.size() >= 2 ? maneuvers : std::vector<QrAccumulator>{},
                                  options.size, colour);
    summary.all_proven = summary.all_proven && sel.search.completed;
    summary.equations.push_back(std::move(sel));
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace aeroid
