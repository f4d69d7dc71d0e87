// Counting the samples that excite each global parameter of an AeroProblem
// (exciting_samples.h).
#include "estimation/exciting_samples.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/parallel.h"
#include "core/units.h"
#include "estimation/increment_binding.h"

namespace aeroid {

namespace {

// Whether x lies in the support of knot `i` of `in`: between the knots either
// side (an end knot's support extends beyond it).
bool InKnotSupport(const SplineInput& in, int i, double x) {
  const std::vector<double>& k = in.knots;
  const int n = static_cast<int>(k.size());
  const double lo = i == 0 ? -std::numeric_limits<double>::infinity() : k[i - 1];
  const double hi = i == n - 1 ? std::numeric_limits<double>::infinity() : k[i + 1];
  return x >= lo && x <= hi;
}

// The knot index along input `axis` of a term's parameter `local` (its
// position in the term; a 2-D term's parameters run over the second input's
// knots fastest).
int KnotIndex(const IncrementTermSpec& term, int local, int axis) {
  if (term.inputs.size() < 2) return local;
  const int n1 = static_cast<int>(term.inputs[1].knots.size());
  return axis == 0 ? local / n1 : local % n1;
}

// The Mach the terms see: frozen at the Mach switch below it.
void FreezeMach(const IncrementModel& model, IncrementVariables* v) {
  if (model.spec().mach_switch && (*v)[IncrementVariable::kMach] <= *model.spec().mach_switch)
    (*v)[IncrementVariable::kMach] = *model.spec().mach_switch;
}

// The increment's variables at sample i of `d`, from the measured state (as
// CountExcitingSamples uses them, before the Mach switch's freeze); false
// where the sample has no air data or a variable is not finite.
bool MeasuredVariables(const AeroProblem& problem, const FilterData& d, int i,
                       IncrementVariables* v) {
  const Aircraft& ac = problem.aircraft();
  const Eigen::Matrix<double, kStateOutputCount, 1> z = d.measured.col(i).head<kStateOutputCount>();
  const MeasuredState m = MeasuredStateFromOutputs(z, ac.wind_ned);
  if (!m.measured[kStateU] || !m.measured[kStateW]) return false;  // no air data here
  StateVector x = d.default_state;
  for (int s = 0; s < kStateSize; ++s)
    if (m.measured[s]) x[s] = m.x[s];
  const InputVector u = d.inputs.col(i);
  const FlightCondition<double> fc = AircraftFlightCondition(ac, x.data(), u.data());
  *v = IncrementVariablesAt(ac, problem.model(), fc, u);
  for (double e : v->value)
    if (!std::isfinite(e)) return false;
  return true;
}

}  // namespace

std::vector<long> CountExcitingSamples(const AeroProblem& problem, int num_threads) {
  const IncrementModel& model = problem.model();
  const FilterColumns& cols = problem.columns();
  const int nm = problem.num_maneuvers(), ng = cols.num_global();
  const int ninc = static_cast<int>(cols.increment_parameters.size());
  const std::vector<double>& theta = model.parameter_values();  // gradients do not depend on it
  std::vector<std::vector<long>> per(nm, std::vector<long>(ng, 0));
  ParallelFor(nm, num_threads, [&](int k) {
    const FilterData& d = problem.data(k);
    IncrementEvaluation eval = model.MakeEvaluation();
    std::vector<long>& count = per[k];
    for (int i = 0; i < d.num_samples(); ++i) {
      IncrementVariables v;
      if (!MeasuredVariables(problem, d, i, &v)) continue;
      model.Evaluate(v, theta, &eval);
      FreezeMach(model, &v);
      for (int c = 0; c < ninc; ++c) {
        const int j = cols.increment_parameters[c];
        if (eval.d_coefficient_d_parameter[j] == 0.0) continue;
        const int t = model.parameter_term(j);
        const IncrementTermSpec& term = model.term(t);
        const int local = j - model.term_first_parameter(t);
        bool inside = true;
        for (size_t a = 0; a < term.inputs.size(); ++a)
          inside = inside && InKnotSupport(term.inputs[a], KnotIndex(term, local, a),
                                           v[term.inputs[a].variable]);
        if (inside) ++count[c];
      }
      if (cols.engine_scale) ++count[ninc];
    }
    // An instrument bias is excited by every sample that measures its channel.
    for (size_t b = 0; b < cols.global_output_biases.size(); ++b) {
      const int o = static_cast<int>(cols.global_output_biases[b]);
      for (int i = 0; i < d.num_samples(); ++i)
        if (std::isfinite(d.measured(o, i))) ++count[cols.first_global_bias() + b];
    }
    // A delay, likewise by its channel's samples.
    for (size_t c = 0; c < cols.global_air_data_delays.size(); ++c)
      for (int i = 0; i < d.num_samples(); ++i) {
        bool measured = false;
        for (int o = 0; o < 3; ++o)
          measured |= DelayColumnCovers(cols.global_air_data_delays[c], o) &&
                      std::isfinite(d.measured(o, i));
        if (measured) ++count[cols.first_global_delay() + c];
      }
  });
  std::vector<long> total(ng, 0);
  for (const std::vector<long>& c : per)
    for (int j = 0; j < ng; ++j) total[j] += c[j];
  return total;
}

FlownEnvelope FindFlownEnvelope(const AeroProblem& problem, double tail_share, int num_threads) {
  const IncrementModel& model = problem.model();
  FlownEnvelope e;
  e.tail_share = tail_share;
  for (int t = 0; t < model.term_count(); ++t)
    for (const SplineInput& in : model.term(t).inputs)
      if (std::find(e.variables.begin(), e.variables.end(), in.variable) == e.variables.end())
        e.variables.push_back(in.variable);
  const int nv = static_cast<int>(e.variables.size()), nm = problem.num_maneuvers();
  if (nv == 0) return e;  // no spline: nothing to bound (the textbook models)
  // Per maneuver, then joined in maneuver order: the same values whatever the
  // thread count.
  std::vector<std::vector<std::vector<double>>> per(nm, std::vector<std::vector<double>>(nv));
  ParallelFor(nm, num_threads, [&](int k) {
    const FilterData& d = problem.data(k);
    for (int i = 0; i < d.num_samples(); ++i) {
      IncrementVariables v;
      if (!MeasuredVariables(problem, d, i, &v)) continue;
      FreezeMach(model, &v);
      for (int j = 0; j < nv; ++j) per[k][j].push_back(v[e.variables[j]]);
    }
  });
  for (int j = 0; j < nv; ++j) {
    std::vector<double> all;
    for (const auto& m : per) all.insert(all.end(), m[j].begin(), m[j].end());
    e.samples = static_cast<long>(all.size());
    if (all.empty()) {  // no air data: no envelope, every knot inside
      e.low.push_back(-std::numeric_limits<double>::infinity());
      e.high.push_back(std::numeric_limits<double>::infinity());
      continue;
    }
    std::sort(all.begin(), all.end());
    const double n = static_cast<double>(all.size() - 1);
    e.low.push_back(all[static_cast<size_t>(std::floor(tail_share * n))]);
    e.high.push_back(all[static_cast<size_t>(std::ceil((1.0 - tail_share) * n))]);
  }
  return e;
}

std::string FlownEnvelope::Text() const {
  std::string s;
  for (size_t j = 0; j < variables.size(); ++j) {
    const IncrementVariableInfo& info = VariableInfo(variables[j]);
    const bool angle = info.unit == "rad";
    const double scale = angle ? 1.0 / kDegToRad : 1.0;
    s += fmt::format("{}{} {:.3g} to {:.3g}{}", j ? ", " : "", info.name, low[j] * scale,
                     high[j] * scale, angle ? " deg" : (info.unit == "1" ? "" : " " + std::string(info.unit)));
  }
  return s;
}

std::vector<bool> KnotsBeyondEnvelope(const IncrementModel& model, const FlownEnvelope& envelope) {
  std::vector<bool> beyond(model.parameter_count(), false);
  auto outside = [&](const SplineInput& in, int i) {
    const auto it = std::find(envelope.variables.begin(), envelope.variables.end(), in.variable);
    if (it == envelope.variables.end()) return false;
    const size_t j = static_cast<size_t>(it - envelope.variables.begin());
    return in.knots[i] < envelope.low[j] || in.knots[i] > envelope.high[j];
  };
  for (int p = 0; p < model.parameter_count(); ++p) {
    const int t = model.parameter_term(p);
    const IncrementTermSpec& term = model.term(t);
    const int local = p - model.term_first_parameter(t);
    for (size_t a = 0; a < term.inputs.size(); ++a)
      beyond[p] = beyond[p] || outside(term.inputs[a], KnotIndex(term, local, a));
  }
  return beyond;
}

}  // namespace aeroid
