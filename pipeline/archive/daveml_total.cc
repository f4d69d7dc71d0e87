// The total model's DAVE-ML (see daveml_total.h).
#include "archive/daveml_total.h"

#include <pugixml.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/sha256.h"
#include "model/daveml_coefficient_model.h"

namespace aeroid {
namespace {

constexpr const char* kPrefix = "aeroid_";

// The increment variable a flight variable or channel carries, if any.
std::optional<IncrementVariable> CarriedVariable(const Aircraft& ac, const InputSource& s) {
  if (s.kind == InputSource::Kind::kFlightVariable)
    return FindIncrementVariable(FlightVariableName(static_cast<FlightVariable>(s.index)));
  if (s.kind == InputSource::Kind::kAircraftInput) return FindIncrementVariable(ac.inputs[s.index]);
  return std::nullopt;
}

void Range(const ModelVersion& v, const std::string& name, double* lo, double* hi) {
  for (const EnvelopeRange& r : v.envelope)
    if (r.variable == name) {
      *lo = r.min;
      *hi = r.max;
      return;
    }
  // Not an increment input: a plausible range of its kind.
  if (name == "airspeed") {
    *lo = 60.0;
    *hi = 250.0;
  } else if (name == "altitude") {
    *lo = 1000.0;
    *hi = 10000.0;
  } else if (name == "mach") {
    *lo = 0.2;
    *hi = 0.8;
  } else if (name == "p" || name == "q" || name == "r") {
    *lo = -0.5;
    *hi = 0.5;
  } else {
    *lo = -0.1;
    *hi = 0.1;
  }
}

}  // namespace

std::array<double, 6> StabilityFromBody(double alpha, const std::array<double, 6>& body) {
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  return {-(body[0] * ca + body[2] * sa), body[1], body[0] * sa - body[2] * ca,
          body[3] * ca + body[5] * sa,    body[4], body[5] * ca - body[3] * sa};
}

const DaveMlModel* BaselineDaveMl(const Aircraft& aircraft) {
  const auto* m = dynamic_cast<const DaveMlCoefficientModel*>(aircraft.baseline.model.get());
  return m ? &m->daveml() : nullptr;
}

TotalLayout TotalModelLayout(const Aircraft& ac, const LoadedIncrement& inc,
                             const ModelVersion& version, std::string* why_not) {
  TotalLayout layout;
  const DaveMlModel* base = BaselineDaveMl(ac);
  if (!base) {
    *why_not = "the aircraft's baseline is not a DAVE-ML model";
    return layout;
  }
  layout.stability_axes = ac.baseline_axes == CoefficientAxes::kStability;
  for (int r = 0; r < 6; ++r) {
    layout.baseline_outputs[r] = ac.baseline.outputs[r];
    const DaveMlSignal& out = base->output(ac.baseline.outputs[r]);
    if (out.si_unit != "1") {
      *why_not = "baseline output '" + out.name + "' is not dimensionless";
      return layout;
    }
    layout.output_names[r] = out.name.empty() ? out.var_id : out.name;
  }
  const std::vector<IncrementVariable>& vars = inc.program.variables;
  layout.increment_source.assign(vars.size(), -1);
  layout.increment_scale.assign(vars.size(), 1.0);
  layout.increment_offset.assign(vars.size(), 0.0);
  for (int j = 0; j < base->num_inputs(); ++j) {
    const DaveMlSignal& sig = base->input(j);
    TotalInput in{sig.var_id, sig.name, sig.units, sig.to_si, 0.0, 0.0, j, -1};
    const InputSource& src = ac.baseline.sources[j];
    const auto carried = CarriedVariable(ac, src);
    if (src.kind == InputSource::Kind::kConstant) {
      in.min_si = in.max_si = src.offset;
    } else {
      std::string name =
          src.kind == InputSource::Kind::kFlightVariable
              ? std::string(FlightVariableName(static_cast<FlightVariable>(src.index)))
              : ac.inputs[src.index];
      double lo, hi;
      Range(version, name, &lo, &hi);
      in.min_si = std::min(src.scale * lo, src.scale * hi) + src.offset;
      in.max_si = std::max(src.scale * lo, src.scale * hi) + src.offset;
    }
    const int t = static_cast<int>(layout.inputs.size());
    layout.inputs.push_back(in);
    if (!carried) continue;
    for (size_t i = 0; i < vars.size(); ++i)
      if (vars[i] == *carried && layout.increment_source[i] < 0 && src.scale != 0.0) {
        layout.increment_source[i] = t;
        layout.increment_scale[i] = src.scale;
        layout.increment_offset[i] = src.offset;
      }
  }
  for (size_t i = 0; i < vars.size(); ++i) {
    if (layout.increment_source[i] >= 0) continue;
    const ProgramInput& p = inc.program.program.inputs[i];
    TotalInput in{kPrefix + p.name,   p.standard_name, p.daveml_units, UnitConversion{}, 0, 0, -1,
                  static_cast<int>(i)};
    Range(version, p.name, &in.min_si, &in.max_si);
    layout.increment_source[i] = static_cast<int>(layout.inputs.size());
    layout.inputs.push_back(in);
  }
  return layout;
}

std::vector<double> TotalPoint(const TotalLayout& layout, std::mt19937_64* rng) {
  std::vector<double> x;
  for (const TotalInput& in : layout.inputs)
    x.push_back(in.min_si == in.max_si
                    ? in.min_si
                    : std::uniform_real_distribution<double>(in.min_si, in.max_si)(*rng));
  return x;
}

std::array<double, 6> TotalReference(const TotalLayout& layout, const DaveMlModel& baseline,
                                     const LoadedIncrement& inc, const std::vector<double>& x) {
  std::vector<double> base_in = baseline.default_inputs_si(), base_out(baseline.num_outputs());
  for (size_t t = 0; t < layout.inputs.size(); ++t)
    if (layout.inputs[t].baseline_input >= 0) base_in[layout.inputs[t].baseline_input] = x[t];
  baseline.Evaluate(base_in.data(), base_out.data());
  std::vector<double> vars;
  for (size_t i = 0; i < layout.increment_source.size(); ++i)
    vars.push_back((x[layout.increment_source[i]] - layout.increment_offset[i]) /
                   layout.increment_scale[i]);
  const std::array<double, 6> c =
      EvaluateIncrementBody(inc.model, inc.values, inc.program.variables, vars);
  AEROID_CHECK(inc.program.variables[0] == IncrementVariable::kAlpha);
  const std::array<double, 6> add =
      layout.stability_axes ? StabilityFromBody(vars[0], c) : c;  // vars[0] is alpha
  std::array<double, 6> out;
  for (int r = 0; r < 6; ++r) out[r] = base_out[layout.baseline_outputs[r]] + add[r];
  return out;
}

TotalDaveMlResult TotalDaveMl(const Aircraft& ac, const LoadedIncrement& inc,
                              const ModelVersion& version, const ExportHeader& header,
                              int check_points) {
  TotalDaveMlResult result;
  result.layout = TotalModelLayout(ac, inc, version, &result.why_not);
  if (!result.why_not.empty()) return result;
  const TotalLayout& layout = result.layout;
  const DaveMlModel& base = *BaselineDaveMl(ac);
  pugi::xml_document doc;
  if (!doc.load_file(base.source().c_str(), pugi::parse_default | pugi::parse_comments))
    throw InputError(base.source(), "cannot be read again as XML", "Check the baseline file");
  pugi::xml_node root = doc.child("DAVEfunc");
  // Increment steps: the increment inputs the baseline feeds become steps
  // converting the baseline's input (file units -> SI -> increment variable).
  Program program = inc.program.program;
  std::vector<ProgramStep> feeds;
  std::vector<ProgramInput> own;
  for (size_t i = 0; i < program.inputs.size(); ++i) {
    const TotalInput& src = layout.inputs[layout.increment_source[i]];
    if (src.baseline_input < 0) {
      own.push_back(program.inputs[i]);
      continue;
    }
    ProgramExpr e = Var("@" + src.var_id);
    if (src.to_si.scale != 1.0) e = Mul({std::move(e), Num(src.to_si.scale)});
    if (src.to_si.offset != 0.0) e = Add({std::move(e), Num(src.to_si.offset)});
    if (layout.increment_offset[i] != 0.0) e = Sub(std::move(e), Num(layout.increment_offset[i]));
    if (layout.increment_scale[i] != 1.0) e = Div(std::move(e), Num(layout.increment_scale[i]));
    feeds.push_back({program.inputs[i].name, std::move(e), program.inputs[i].daveml_units,
                     program.inputs[i].description + ", from the baseline's " + src.var_id});
  }
  program.inputs = own;
  program.steps.insert(program.steps.begin(), feeds.begin(), feeds.end());
  // The increment in the baseline's axes: body as it is, or rotated back
  // into stability axes (CD, CY, CL, Cl_s, Cm, Cn_s) by the same alpha.
  std::array<std::string, 6> added = {program.outputs[0], program.outputs[1], program.outputs[2],
                                      program.outputs[3], program.outputs[4], program.outputs[5]};
  if (layout.stability_axes) {
    const ProgramExpr ca = Cos(Var("alpha")), sa = Sin(Var("alpha"));
    auto v = [&](int r) { return Var(program.outputs[r]); };
    auto step = [&](const std::string& name, ProgramExpr e, const std::string& what) {
      program.steps.push_back({name, std::move(e), "nd", what + ", stability axes"});
    };
    step("stab_CD", Sub(Num(0.0), Add({Mul({v(0), ca}), Mul({v(2), sa})})), "increment CD");
    step("stab_CL", Sub(Mul({v(0), sa}), Mul({v(2), ca})), "increment CL");
    step("stab_Cl", Add({Mul({v(3), ca}), Mul({v(5), sa})}), "increment rolling moment");
    step("stab_Cn", Sub(Mul({v(5), ca}), Mul({v(3), sa})), "increment yawing moment");
    added = {"stab_CD", program.outputs[1], "stab_CL", "stab_Cl", program.outputs[4], "stab_Cn"};
  }
  program.outputs.clear();  // the increment is internal; the totals are the outputs
  std::ostringstream defs;
  defs << "<defs>" << ProgramVariableDefs(program, kPrefix);
  for (int r = 0; r < 6; ++r) {
    const DaveMlSignal& out = base.output(layout.baseline_outputs[r]);
    defs << "  <variableDef name=\"" << XmlEscape(layout.output_names[r]) << "\" varID=\""
         << kPrefix << "total_" << out.var_id << "\" units=\"" << out.units << "\">\n"
         << "    <description>baseline " << XmlEscape(out.var_id)
         << " plus the identified increment</description>\n"
         << "    <calculation><math xmlns=\"http://www.w3.org/1998/Math/MathML\"><apply><plus/><ci>"
         << out.var_id << "</ci><ci>" << kPrefix << added[r]
         << "</ci></apply></math></calculation>\n    <isOutput/>\n  </variableDef>\n";
  }
  defs << "</defs>";
  pugi::xml_document fragment;
  if (!fragment.load_string(defs.str().c_str()))
    AEROID_CHECK_MSG(false, "generated DAVE-ML variableDefs are not well-formed");
  // The baseline's outputs become internal and give up their names.
  for (pugi::xml_node v : root.children("variableDef"))
    for (int r = 0; r < 6; ++r)
      if (base.output(layout.baseline_outputs[r]).var_id == v.attribute("varID").value()) {
        v.remove_child("isOutput");
        v.attribute("name").set_value(("baseline_" + layout.output_names[r]).c_str());
      }
  pugi::xml_node last;
  for (pugi::xml_node v : root.children("variableDef")) last = v;
  for (pugi::xml_node v : fragment.child("defs").children()) last = root.insert_copy_after(v, last);
  root.remove_child("checkData");
  // Provenance: a modification record in the baseline's header.
  pugi::xml_node head = root.child("fileHeader");
  head.attribute("name").set_value(("aeroid total model " + version.id.substr(0, 12) + ": " +
                                    std::string(head.attribute("name").value()) +
                                    " plus the identified increment")
                                       .c_str());
  pugi::xml_node mod = head.append_child("modificationRecord");
  mod.append_attribute("modID") = ("aeroid-" + version.id.substr(0, 12)).c_str();
  mod.append_attribute("date") = header.creation_date.c_str();
  pugi::xml_node author = mod.append_child("author");
  author.append_attribute("name") = "aeroid";
  author.append_attribute("org") = "aeroid";
  mod.append_child("description")
      .text()
      .set(("Added the increment identified by aeroid; outputs are baseline plus increment.\n"
            "baseline file: " +
            base.source() + " sha256 " + Sha256OfFile(base.source()) + "\n" + header.description)
               .c_str());
  // Check cases of the total, computed by aeroid.
  std::mt19937_64 rng = VersionRng(version);
  std::vector<ExportShot> shots;
  for (int k = 0; k < check_points; ++k) {
    const std::vector<double> x = TotalPoint(layout, &rng);
    const std::array<double, 6> c = TotalReference(layout, base, inc, x);
    ExportShot shot{"aeroid total check " + std::to_string(k + 1), {}, {}};
    for (size_t t = 0; t < x.size(); ++t) {
      const TotalInput& in = layout.inputs[t];
      shot.inputs.push_back(
          {in.name.empty() ? in.var_id : in.name, in.units, in.to_si.FromSi(x[t])});
    }
    for (int r = 0; r < 6; ++r)
      shot.outputs.push_back({layout.output_names[r], base.output(layout.baseline_outputs[r]).units,
                              base.output(layout.baseline_outputs[r]).to_si.FromSi(c[r])});
    shots.push_back(std::move(shot));
  }
  pugi::xml_document check;
  check.load_string(CheckDataXml(shots).c_str());
  root.append_copy(check.first_child());
  std::ostringstream text;
  doc.save(text, "  ", pugi::format_default, pugi::encoding_utf8);
  result.xml = text.str();
  return result;
}

}  // namespace aeroid
