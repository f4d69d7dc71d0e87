// staticShot evaluation against the file's own check data (see daveml_checkcases.h).
#include "model/daveml_checkcases.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "model/daveml_units.h"

namespace aeroid {
namespace {

std::string SignalKey(const DaveMlCheckSignal& s) { return s.name.empty() ? s.var_id : s.name; }

std::string Where(const DaveMlModel& model, const DaveMlCheckSignal& s) {
  return model.source() + ":" + std::to_string(s.line) + " <signal " + SignalKey(s) + ">";
}

// Conversion of the signal's units to SI, checked against the model's SI unit.
UnitConversion SignalToSi(const DaveMlCheckSignal& s, const DaveMlSignal& var,
                          const std::string& where) {
  if (s.units.empty()) return var.to_si;
  if (DaveMlSiUnit(s.units, where) != var.si_unit)
    throw InputError(
        where, "signalUnits '" + s.units + "' do not fit the variable's units '" + var.units + "'",
        "Give the signal in units of the same kind");
  return DaveMlUnitToSi(s.units, where);
}

std::string Format(const char* fmt, double a, double b = 0.0, double c = 0.0, double d = 0.0) {
  char buffer[160];
  std::snprintf(buffer, sizeof buffer, fmt, a, b, c, d);
  return buffer;
}

}  // namespace

StaticShotReport CheckStaticShots(const DaveMlModel& model) {
  StaticShotReport report;
  report.source = model.source();
  for (const DaveMlStaticShot& shot : model.static_shots()) {
    StaticShotCase c;
    c.name = shot.name;
    c.line = shot.line;
    std::vector<double> inputs = model.default_inputs_si();
    for (const DaveMlCheckSignal& s : shot.inputs) {
      int i = model.InputIndex(s.name.empty() ? s.var_id : s.name);
      if (i < 0 && !s.var_id.empty()) i = model.InputIndex(s.var_id);
      if (i < 0)
        throw InputError(Where(model, s),
                         "checkInputs signal '" + SignalKey(s) + "' is not an input of the model",
                         "Name an input variableDef (isInput) by its name or varID");
      inputs[i] = SignalToSi(s, model.input(i), Where(model, s)).ToSi(s.value);
    }
    std::vector<double> outputs(model.num_outputs());
    model.Evaluate(inputs.data(), outputs.data());
    for (const DaveMlCheckSignal& s : shot.outputs) {
      int o = model.OutputIndex(s.name.empty() ? s.var_id : s.name);
      if (o < 0 && !s.var_id.empty()) o = model.OutputIndex(s.var_id);
      if (o < 0)
        throw InputError(Where(model, s),
                         "checkOutputs signal '" + SignalKey(s) + "' is not an output of the model",
                         "Name an output variableDef (isOutput) by its name or varID");
      StaticShotSignalResult r;
      r.signal = SignalKey(s);
      r.units = s.units.empty() ? model.output(o).units : s.units;
      r.expected = s.value;
      r.computed = SignalToSi(s, model.output(o), Where(model, s)).FromSi(outputs[o]);
      r.error = std::abs(r.computed - r.expected);
      r.tol = s.tol.value_or(kDefaultStaticShotTolerance);
      r.passed = r.error <= r.tol;  // NaN fails
      const double ratio = r.tol > 0.0 ? r.error / r.tol : (r.error > 0.0 ? HUGE_VAL : 0.0);
      if (!r.passed) ++c.outputs_failed;
      if (!(ratio <= c.worst_ratio) || c.worst_signal.empty()) {
        c.worst_ratio = ratio;
        c.worst_signal = r.signal;
      }
      c.worst_error = std::max(c.worst_error, r.error);
      if (std::isnan(r.error)) c.worst_error = r.error;
      c.outputs.push_back(r);
    }
    if (!shot.internal_values.empty()) {
      const std::vector<double> values = model.EvaluateVariables(inputs.data());
      const std::vector<std::string>& ids = model.variable_ids();
      for (const DaveMlCheckSignal& s : shot.internal_values) {
        auto it = std::find(ids.begin(), ids.end(), s.var_id.empty() ? s.name : s.var_id);
        if (it == ids.end()) continue;  // internal values are diagnostics only
        const double e =
            std::abs(values[it - ids.begin()] - s.value) / std::max(1.0, std::abs(s.value));
        if (!(e <= c.worst_internal_error)) c.worst_internal_error = e, c.worst_internal_var = *it;
      }
    }
    (c.passed() ? report.cases_passed : report.cases_failed)++;
    if (!(c.worst_ratio <= report.worst_ratio)) report.worst_ratio = c.worst_ratio;
    report.cases.push_back(std::move(c));
  }
  return report;
}

std::string StaticShotReport::BriefReport() const {
  std::string out;
  for (const StaticShotCase& c : cases) {
    out += std::string(c.passed() ? "  pass " : "  FAIL ") + "'" + c.name + "' (line " +
           std::to_string(c.line) + "): " + std::to_string(c.outputs.size()) + " outputs, worst " +
           (c.worst_signal.empty() ? std::string("-") : c.worst_signal) +
           Format(" error %.3g = %.3g of its tolerance", c.worst_error, c.worst_ratio);
    if (c.outputs_failed > 0) out += ", " + std::to_string(c.outputs_failed) + " outside tolerance";
    out += "\n";
  }
  out += source + ": " + std::to_string(cases_passed) + " of " + std::to_string(cases.size()) +
         " staticShots pass" + Format(", worst error %.3g of its tolerance", worst_ratio);
  if (cases.empty()) out += " (the file has no checkData staticShot)";
  return out + "\n";
}

std::string StaticShotReport::FullReport() const {
  std::string out;
  for (const StaticShotCase& c : cases) {
    out += "'" + c.name + "' (line " + std::to_string(c.line) + ")" +
           (c.passed() ? "" : "  FAILED") + "\n";
    for (const StaticShotSignalResult& r : c.outputs)
      out += std::string(r.passed ? "    ok   " : "    MISS ") + r.signal + " [" + r.units + "]" +
             Format(": expected %.12g, computed %.12g, error %.3g, tol %.3g\n", r.expected,
                    r.computed, r.error, r.tol);
    if (!c.worst_internal_var.empty())
      out += "    internal values: worst relative difference " +
             Format("%.3g", c.worst_internal_error) + " (" + c.worst_internal_var + ")\n";
  }
  return out + BriefReport();
}

}  // namespace aeroid
