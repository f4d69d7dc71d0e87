// Model structure determination on a linearised least-squares problem: the
// best subsets of every size per coefficient equation (or for the whole
// problem) by leaps and bounds, the residual-versus-size curve, and the size
// chosen by PSE, BIC, cross-validation across maneuvers and the knee, side by
// side. This is the numerical core of the aeroid-structure stage.
//
//   std::vector<QrAccumulator> maneuvers(...);        // one per maneuver, all p columns
//   for (k...) maneuvers[k].AddRows(J_k_block, r_k_block);
//   SubsetSelectionOptions options;                   // time budget, criteria
//   SubsetSelectionSummary s = SelectSubsets(maneuvers, names, equations, forced, options);
//   std::cout << s.FullReport();                      // one table per equation
#pragma once

#include <string>
#include <vector>

#include "estimation/qr_accumulator.h"
#include "estimation/subset_regression.h"
#include "estimation/subset_selection_criteria.h"

namespace aeroid {

// The candidate columns of one coefficient equation (e.g. "CL": the 85 knot
// values of its terms).
struct CandidateGroup {
  std::string name;
  std::vector<int> columns;
  // The term (spline) of each column, parallel to `columns`; empty = each
  // column a term of its own. Excitation is judged within a term.
  std::vector<int> terms = {};
};

// The excitation rule: a candidate is searched only if the data excite it.
// Its excitation is its share of the information its term's best-excited
// knot holds: e_j = I_jj / max_{k in term} I_kk, with I = J'J of the
// linearised problem (nuisance parameters projected out; I_jj = |R(:,j)|^2).
// Knots of one term share a unit, so the share is scale-free; uniform
// excitation gives 1 for every knot, a knot at a corner of the envelope never
// flown gets only the small leakage of the spline's basis. A candidate with
// e_j < min_excitation (or I_jj = 0) is left out of the search and of the
// model, and reported.

struct SubsetSelectionOptions {
  SubsetSearchOptions search;
  SizeSelectionOptions size;
  // While one equation is searched, the candidates of the other equations stay
  // in the model (true) or are left out of it (false).
  bool hold_other_equations_in_model = true;
  // Excitation share below which a candidate is not searched (rule above), [0, 1).
  double min_excitation = 1e-4;

  template <typename V>
  void VisitFields(V& v) {
    search.VisitFields(v);
    size.VisitFields(v);
    v("hold_other_equations_in_model", hold_other_equations_in_model,
      "other equations' candidates stay in the model while one equation is searched", "");
    v("min_excitation", min_excitation,
      "a candidate whose information is below this share of its term's best-excited knot's "
      "is not searched, [0, 1)",
      "1");
  }
  bool IsValid(std::string* error) const;
};

struct EquationSelection {
  std::string name;
  SubsetSearchResult search;
  SizeChoice choice;
  std::vector<std::string> column_names;  // names of all problem columns
  // The group's columns the data do not excite (excitation rule above), with
  // their excitation shares; they were not searched.
  std::vector<int> not_excited;
  std::vector<double> not_excited_share;
  double min_excitation = 0.0;
  // The group's candidates left out as linearly dependent on the columns
  // before them (search.excluded_dependent also names held-in columns).
  std::vector<int> dependent;

  // Names of the recommended subset's candidates.
  std::vector<std::string> RecommendedTerms() const;
  // Plain-text table: size, RSS, PSE, BIC, CV, proven/best-found, subsets
  // evaluated, and marks for each criterion's choice.
  std::string Table() const;
};

struct SubsetSelectionSummary {
  std::vector<EquationSelection> equations;
  double seconds = 0.0;
  bool all_proven = false;  // every size of every equation proven optimal

  std::string BriefReport() const;  // one line per equation
  std::string FullReport() const;   // brief lines plus every table
};

// Excitation share of each of the group's columns (rule above) in the merged
// accumulator `total`.
std::vector<double> ExcitationShares(const QrAccumulator& total, const CandidateGroup& group);

// `maneuvers`: one accumulator per maneuver over all p columns (one is fine:
// no cross-validation). `column_names`: p names (or empty). `equations`: the
// candidate groups searched one after another. `forced`: columns always in the
// model (intercepts, nuisance parameters). Bad indices are InputErrors.
// `colored_middle`: the Morelli-Klein middle matrix over all p columns
// (ColoredInformation), or empty: no colored_t criterion.
SubsetSelectionSummary SelectSubsets(const std::vector<QrAccumulator>& maneuvers,
                                     const std::vector<std::string>& column_names,
                                     const std::vector<CandidateGroup>& equations,
                                     const std::vector<int>& forced,
                                     const SubsetSelectionOptions& options,
                                     const Eigen::MatrixXd& colored_middle = {});

}  // namespace aeroid
