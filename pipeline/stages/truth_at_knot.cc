// TruthAtKnot (see truth_at_knot.h).
#include "stages/truth_at_knot.h"

#include <algorithm>
#include <cmath>

namespace aeroid {
namespace {

bool SameFactors(const Multiplier& a, const Multiplier& b) {
  if (a.factor_count() != b.factor_count()) return false;
  for (int i = 0; i < a.factor_count(); ++i) {
    bool found = false;
    for (int k = 0; k < b.factor_count(); ++k)
      found = found || (a.factor(i).variable == b.factor(k).variable &&
                        a.factor(i).power == b.factor(k).power);
    if (!found) return false;
  }
  return true;
}

bool SameGeometry(const ReferenceGeometry& a, const ReferenceGeometry& b) {
  auto same = [](double x, double y) {
    return std::abs(x - y) <= 1e-6 * std::max(std::abs(x), std::abs(y));
  };
  return same(a.wing_area, b.wing_area) && same(a.span, b.span) && same(a.chord, b.chord) &&
         same(a.reference_speed, b.reference_speed);
}

bool SameGroup(const IncrementTermSpec& a, const IncrementTermSpec& b) {
  return a.coefficient == b.coefficient && SameFactors(a.multiplier, b.multiplier);
}

}  // namespace

std::optional<double> TruthAtKnot(const IncrementModel& identified, int j,
                                  const IncrementModel& truth, std::string* why) {
  auto none = [&](const std::string& reason) -> std::optional<double> {
    if (why) *why = reason;
    return std::nullopt;
  };
  if (!SameGeometry(identified.reference(), truth.reference()))
    return none("the truth's reference geometry differs");
  if (identified.spec().mach_switch || truth.spec().mach_switch)
    return none("a Mach switch (low and high regimes)");
  const int t = identified.parameter_term(j);
  const IncrementTermSpec& term = identified.term(t);
  for (int u = 0; u < identified.term_count(); ++u)
    if (u != t && SameGroup(identified.term(u), term))
      return none("another term of the same coefficient and multiplier (" +
                  identified.term(u).name + ")");
  // The knot's point: its term's inputs at their knots (row-major for 2-D).
  IncrementVariables v;
  const int local = j - identified.term_first_parameter(t);
  const int n1 = term.inputs.size() == 2 ? static_cast<int>(term.inputs[1].knots.size()) : 1;
  const int index[2] = {term.inputs.size() == 2 ? local / n1 : local, local % n1};
  for (size_t d = 0; d < term.inputs.size(); ++d)
    v[term.inputs[d].variable] = term.inputs[d].knots[index[d]];
  double value = 0.0;
  for (int u = 0; u < truth.term_count(); ++u) {
    const IncrementTermSpec& tt = truth.term(u);
    if (!SameGroup(tt, term)) continue;
    for (const SplineInput& in : tt.inputs) {
      const bool fixed = std::any_of(term.inputs.begin(), term.inputs.end(),
                                     [&](const SplineInput& s) { return s.variable == in.variable; });
      if (!fixed)
        return none("the truth's " + tt.name + " varies with " +
                    std::string(VariableInfo(in.variable).name) + ", which the knot does not fix");
    }
    // The truth term's spline alone: the term with its multiplier made 1.
    IncrementModelSpec spec;
    spec.reference = truth.reference();
    IncrementTermSpec one = tt;
    one.multiplier = Multiplier();
    one.regime = Regime::kAll;
    one.initial.assign(truth.parameter_values().begin() + truth.term_first_parameter(u),
                       truth.parameter_values().begin() + truth.term_first_parameter(u) +
                           truth.term_parameter_count(u));
    one.free.clear();
    spec.terms.push_back(one);
    const IncrementModel alone = IncrementModel::Build(spec);
    IncrementEvaluation eval = alone.MakeEvaluation();
    alone.EvaluateCoefficients(v, alone.parameter_values(), &eval);
    value += tt.multiplier.scale() * eval.value(tt.coefficient);
  }
  return value / term.multiplier.scale();
}

}  // namespace aeroid
