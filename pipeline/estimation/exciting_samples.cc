// Counting the samples that excite each global parameter of an AeroProblem
// (exciting_samples.h).
#include "estimation/exciting_samples.h"

#include <cmath>
#include <limits>

#include "core/parallel.h"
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

}  // namespace

std::vector<long> CountExcitingSamples(const AeroProblem& problem, int num_threads) {
  const IncrementModel& model = problem.model();
  const Aircraft& ac = problem.aircraft();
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
      const Eigen::Matrix<double, kStateOutputCount, 1> z =
          d.measured.col(i).head<kStateOutputCount>();
      const MeasuredState m = MeasuredStateFromOutputs(z, ac.wind_ned);
      if (!m.measured[kStateU] || !m.measured[kStateW]) continue;  // no air data here
      StateVector x = d.default_state;
      for (int s = 0; s < kStateSize; ++s)
        if (m.measured[s]) x[s] = m.x[s];
      const InputVector u = d.inputs.col(i);
      const FlightCondition<double> fc = AircraftFlightCondition(ac, x.data(), u.data());
      IncrementVariables v = IncrementVariablesAt(ac, model, fc, u);
      bool finite = true;
      for (double e : v.value) finite = finite && std::isfinite(e);
      if (!finite) continue;
      model.Evaluate(v, theta, &eval);
      if (model.spec().mach_switch && v[IncrementVariable::kMach] <= *model.spec().mach_switch)
        v[IncrementVariable::kMach] = *model.spec().mach_switch;  // the frozen Mach the terms see
      for (int c = 0; c < ninc; ++c) {
        const int j = cols.increment_parameters[c];
        if (eval.d_coefficient_d_parameter[j] == 0.0) continue;
        const int t = model.parameter_term(j);
        const IncrementTermSpec& term = model.term(t);
        const int local = j - model.term_first_parameter(t);
        bool inside = true;
        if (term.inputs.size() == 1) {
          inside = InKnotSupport(term.inputs[0], local, v[term.inputs[0].variable]);
        } else if (term.inputs.size() == 2) {
          const int n1 = static_cast<int>(term.inputs[1].knots.size());
          inside = InKnotSupport(term.inputs[0], local / n1, v[term.inputs[0].variable]) &&
                   InKnotSupport(term.inputs[1], local % n1, v[term.inputs[1].variable]);
        }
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

}  // namespace aeroid
