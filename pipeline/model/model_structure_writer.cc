// The canonical TOML writer of model structures (see model_structure.h):
// everything in SI, knots inline, numbers in shortest round-trip form, so the
// text is both a readable record and an exact serialisation.
#include <fmt/format.h>

#include <algorithm>

#include "model/model_structure.h"

namespace aeroid {
namespace {

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20)
          out += fmt::format("\\u{:04x}", static_cast<int>(c));
        else
          out += c;
    }
  }
  return out + "\"";
}

// Shortest form that reads back to the same double ("0.3", "1e-05"); all
// valid TOML numbers since values are finite.
std::string Number(double v) { return fmt::format("{}", v); }

std::string Numbers(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Number(v[i]);
  return s + "]";
}

}  // namespace

std::string WriteModelStructureToml(const IncrementModel& model) {
  const IncrementModelSpec& spec = model.spec();
  std::string out;
  out += "# Written by aeroid (canonical form: SI units, knots inline).\n";
  out += "format = \"aeroid-model-structure-1\"\n";
  out += "name = " + Quote(spec.name) + "\n";
  out += "description = " + Quote(spec.description) + "\n\n[reference]\n";
  const ReferenceGeometry& g = spec.reference;
  if (g.wing_area > 0) out += "wing_area = " + Number(g.wing_area) + "  # m^2\n";
  if (g.span > 0) out += "span = " + Number(g.span) + "  # m\n";
  if (g.chord > 0) out += "chord = " + Number(g.chord) + "  # m\n";
  if (g.reference_speed > 0) out += "reference_speed = " + Number(g.reference_speed) + "  # m/s\n";
  if (spec.mach_switch) out += "mach_switch = " + Number(*spec.mach_switch) + "\n";
  const std::vector<double>& values = model.parameter_values();
  const std::vector<bool>& free = model.free_mask();
  for (int t = 0; t < model.term_count(); ++t) {
    const IncrementTermSpec& term = model.term(t);
    const int first = model.term_first_parameter(t), count = model.term_parameter_count(t);
    out += "\n[[term]]\ncoefficient = " + Quote(std::string(CoefficientName(term.coefficient))) +
           "\nname = " + Quote(term.name) + "\n";
    if (!term.inputs.empty()) {
      std::string inputs, knots, extrapolation;
      for (size_t i = 0; i < term.inputs.size(); ++i) {
        const SplineInput& in = term.inputs[i];
        inputs += (i ? ", " : "") + Quote(std::string(VariableInfo(in.variable).name));
        knots += (i ? ", " : "") + Numbers(in.knots);
        extrapolation += (i ? ", " : "") + Quote(std::string(ExtrapolationName(in.extrapolation)));
      }
      out += "inputs = [" + inputs + "]\nknots = [" + knots + "]\nextrapolation = [" +
             extrapolation + "]\n";
    }
    if (!term.multiplier.text().empty())
      out += "multiplier = " + Quote(term.multiplier.text()) + "\n";
    out += "regime = " + Quote(std::string(RegimeName(term.regime))) + "\n";
    out += "initial = " +
           Numbers(std::vector<double>(values.begin() + first, values.begin() + first + count)) +
           "\n";
    const auto begin = free.begin() + first, end = begin + count;
    if (std::all_of(begin, end, [](bool f) { return f; })) {
      out += "free = true\n";
    } else if (std::none_of(begin, end, [](bool f) { return f; })) {
      out += "free = false\n";
    } else {
      out += "free = [";
      for (auto it = begin; it != end; ++it)
        out += std::string(it == begin ? "" : ", ") + (*it ? "true" : "false");
      out += "]\n";
    }
    if (!term.description.empty()) out += "description = " + Quote(term.description) + "\n";
  }
  return out;
}

}  // namespace aeroid
