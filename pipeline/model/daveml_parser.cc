// DAVE-ML 2.0 document reader (see daveml_parser.h).
#include "model/daveml_parser.h"

#include <string>

#include "core/error.h"
#include "model/daveml_mathml.h"
#include "model/daveml_xml.h"

namespace aeroid {
namespace {

class Reader {
 public:
  Reader(const DaveMlXmlContext& ctx, DaveMlDocument* doc) : ctx_(ctx), doc_(*doc) {}

  void ReadRoot(const pugi::xml_node& root) {
    for (pugi::xml_node node : root.children()) {
      if (node.type() != pugi::node_element) continue;
      std::string_view name = LocalName(node);
      if (name == "fileHeader") doc_.title = node.attribute("name").value();
      if (name == "variableDef") ReadVariable(node);
      if (name == "breakpointDef") ReadBreakpoints(node);
      if (name == "griddedTableDef") ReadGriddedTable(node, "");
      if (name == "ungriddedTableDef") ReadUngriddedTable(node, "");
      if (name == "function") ReadFunction(node);
      if (name == "checkData") ReadCheckData(node);
    }
  }

 private:
  std::string Required(const pugi::xml_node& node, const char* attribute) {
    pugi::xml_attribute attr = node.attribute(attribute);
    if (!attr || Trim(attr.value()).empty())
      throw InputError(ctx_.Where(node),
                       std::string("the required attribute ") + attribute + " is missing",
                       "Add it (see the DAVE-ML 2.0 DTD)");
    return Trim(attr.value());
  }

  double NumberAttribute(const pugi::xml_node& node, const char* attribute, double fallback) {
    pugi::xml_attribute attr = node.attribute(attribute);
    if (!attr) return fallback;
    return ParseDaveMlNumber(attr.value(), ctx_.Where(node) + " attribute " + attribute);
  }

  void ReadVariable(const pugi::xml_node& node) {
    DaveMlVariable v;
    v.var_id = Required(node, "varID");
    v.name = Trim(node.attribute("name").value());
    v.units = Trim(node.attribute("units").value());
    v.line = ctx_.LineOf(node);
    if (node.attribute("initialValue"))
      v.initial_value = NumberAttribute(node, "initialValue", 0.0);
    v.min_value = NumberAttribute(node, "minValue", v.min_value);
    v.max_value = NumberAttribute(node, "maxValue", v.max_value);
    if (v.min_value > v.max_value)
      throw InputError(ctx_.Where(node), "minValue is above maxValue", "Swap or fix them");
    v.is_input = static_cast<bool>(ChildNamed(node, "isInput"));
    v.is_output = static_cast<bool>(ChildNamed(node, "isOutput"));
    if (pugi::xml_node calc = ChildNamed(node, "calculation")) {
      pugi::xml_node math = ChildNamed(calc, "math");
      if (!math)
        throw InputError(ctx_.Where(calc), "calculation holds no <math> element",
                         "Put a MathML <math> expression inside <calculation>");
      v.calculation = ParseMathMl(math, ctx_);
    }
    doc_.variables.push_back(std::move(v));
  }

  void ReadBreakpoints(const pugi::xml_node& node) {
    DaveMlBreakpoints bp;
    bp.bp_id = Required(node, "bpID");
    bp.units = Trim(node.attribute("units").value());
    bp.line = ctx_.LineOf(node);
    pugi::xml_node vals = ChildNamed(node, "bpVals");
    if (!vals)
      throw InputError(ctx_.Where(node), "breakpointDef has no <bpVals>", "List the breakpoints");
    bp.values = ParseDaveMlNumberList(ElementText(vals), ctx_.Where(vals));
    doc_.breakpoints.push_back(std::move(bp));
  }

  std::string ReadGriddedTable(const pugi::xml_node& node, const std::string& fallback_id) {
    DaveMlGriddedTable t;
    t.gt_id = fallback_id.empty() ? Required(node, "gtID") : Trim(node.attribute("gtID").value());
    if (t.gt_id.empty()) t.gt_id = fallback_id;
    t.name = node.attribute("name").value();
    t.line = ctx_.LineOf(node);
    pugi::xml_node refs = ChildNamed(node, "breakpointRefs");
    pugi::xml_node data = ChildNamed(node, "dataTable");
    if (!refs || !data)
      throw InputError(ctx_.Where(node), "griddedTableDef needs <breakpointRefs> and <dataTable>",
                       "Add the missing element");
    for (pugi::xml_node ref : refs.children())
      if (ref.type() == pugi::node_element && LocalName(ref) == "bpRef")
        t.bp_ids.push_back(Required(ref, "bpID"));
    t.data = ParseDaveMlNumberList(ElementText(data), ctx_.Where(data));
    doc_.gridded_tables.push_back(std::move(t));
    return doc_.gridded_tables.back().gt_id;
  }

  std::string ReadUngriddedTable(const pugi::xml_node& node, const std::string& fallback_id) {
    DaveMlUngriddedTable t;
    t.ut_id = fallback_id.empty() ? Required(node, "utID") : Trim(node.attribute("utID").value());
    if (t.ut_id.empty()) t.ut_id = fallback_id;
    t.name = node.attribute("name").value();
    t.line = ctx_.LineOf(node);
    for (pugi::xml_node point : node.children())
      if (point.type() == pugi::node_element && LocalName(point) == "dataPoint")
        t.points.push_back(ParseDaveMlNumberList(ElementText(point), ctx_.Where(point)));
    doc_.ungridded_tables.push_back(std::move(t));
    return doc_.ungridded_tables.back().ut_id;
  }

  void ReadLimits(const pugi::xml_node& node, DaveMlIndependentRef* ref) {
    ref->line = ctx_.LineOf(node);
    ref->min = NumberAttribute(node, "min", ref->min);
    ref->max = NumberAttribute(node, "max", ref->max);
    std::string ex = Trim(node.attribute("extrapolate").value());
    if (ex == "min" || ex == "both") ref->extrapolate_below = true;
    if (ex == "max" || ex == "both") ref->extrapolate_above = true;
    if (!ex.empty() && ex != "neither" && ex != "min" && ex != "max" && ex != "both")
      throw InputError(ctx_.Where(node),
                       "extrapolate=\"" + ex +
                           "\" is not one of neither, min, "
                           "max, both",
                       "Use one of those");
    std::string in = Trim(node.attribute("interpolate").value());
    if (in.empty() || in == "linear")
      ref->interpolation = Interpolation::kLinear;
    else if (in == "discrete")
      ref->interpolation = Interpolation::kDiscrete;
    else if (in == "floor")
      ref->interpolation = Interpolation::kFloor;
    else if (in == "ceiling")
      ref->interpolation = Interpolation::kCeiling;
    else if (in == "cubicSpline" || in == "cubic")
      ref->interpolation = Interpolation::kCubicSpline;
    else
      throw InputError(ctx_.Where(node), "interpolate=\"" + in + "\" is not supported",
                       "Use linear, discrete, floor, ceiling or cubicSpline (quadraticSpline is "
                       "not implemented)");
  }

  void ReadFunction(const pugi::xml_node& node) {
    DaveMlFunction f;
    f.name = node.attribute("name").value();
    f.line = ctx_.LineOf(node);
    std::vector<double> dependent_pts;
    pugi::xml_node dependent_pts_node;
    for (pugi::xml_node child : node.children()) {
      if (child.type() != pugi::node_element) continue;
      std::string_view name = LocalName(child);
      if (name == "independentVarRef" || name == "independentVarPts") {
        DaveMlIndependentRef ref;
        ref.var_id = Required(child, "varID");
        ReadLimits(child, &ref);
        if (name == "independentVarPts") {
          DaveMlBreakpoints bp;
          bp.bp_id =
              "(" + f.name + " independentVarPts " + std::to_string(f.independents.size()) + ")";
          bp.line = ref.line;
          bp.values = ParseDaveMlNumberList(ElementText(child), ctx_.Where(child));
          ref.bp_id = bp.bp_id;
          doc_.breakpoints.push_back(std::move(bp));
        }
        f.independents.push_back(std::move(ref));
      } else if (name == "dependentVarRef") {
        f.dependent_var_id = Required(child, "varID");
      } else if (name == "dependentVarPts") {
        f.dependent_var_id = Required(child, "varID");
        dependent_pts = ParseDaveMlNumberList(ElementText(child), ctx_.Where(child));
        dependent_pts_node = child;
      } else if (name == "functionDefn") {
        ReadFunctionDefn(child, &f);
      }
    }
    if (f.dependent_var_id.empty())
      throw InputError(ctx_.Where(node), "function has no dependentVarRef or dependentVarPts",
                       "Name the variable the function computes");
    if (dependent_pts_node) {
      DaveMlGriddedTable t;
      t.gt_id = "(" + f.name + " dependentVarPts)";
      t.name = f.name;
      t.line = ctx_.LineOf(dependent_pts_node);
      for (const DaveMlIndependentRef& ref : f.independents) {
        if (ref.bp_id.empty())
          throw InputError(ctx_.Where(dependent_pts_node),
                           "dependentVarPts goes with independentVarPts, not independentVarRef",
                           "Use independentVarPts or a griddedTableDef");
        t.bp_ids.push_back(ref.bp_id);
      }
      t.data = std::move(dependent_pts);
      f.gridded_table_id = t.gt_id;
      doc_.gridded_tables.push_back(std::move(t));
    }
    if (f.gridded_table_id.empty() && f.ungridded_table_id.empty())
      throw InputError(ctx_.Where(node), "function defines no table",
                       "Give a functionDefn with a gridded or ungridded table, or dependentVarPts");
    doc_.functions.push_back(std::move(f));
  }

  void ReadFunctionDefn(const pugi::xml_node& defn, DaveMlFunction* f) {
    std::string fallback = "(" + f->name + " table)";
    for (pugi::xml_node child : defn.children()) {
      if (child.type() != pugi::node_element) continue;
      std::string_view name = LocalName(child);
      if (name == "griddedTableDef") f->gridded_table_id = ReadGriddedTable(child, fallback);
      if (name == "griddedTableRef") f->gridded_table_id = Required(child, "gtID");
      if (name == "ungriddedTableDef") f->ungridded_table_id = ReadUngriddedTable(child, fallback);
      if (name == "ungriddedTableRef") f->ungridded_table_id = Required(child, "utID");
    }
  }

  void ReadSignals(const pugi::xml_node& node, std::vector<DaveMlCheckSignal>* out) {
    for (pugi::xml_node signal : node.children()) {
      if (signal.type() != pugi::node_element || LocalName(signal) != "signal") continue;
      DaveMlCheckSignal s;
      s.line = ctx_.LineOf(signal);
      s.name = Trim(ElementText(ChildNamed(signal, "signalName")));
      s.var_id = Trim(ElementText(ChildNamed(signal, "varID")));
      if (s.var_id.empty()) s.var_id = Trim(ElementText(ChildNamed(signal, "signalID")));
      s.units = Trim(ElementText(ChildNamed(signal, "signalUnits")));
      pugi::xml_node value = ChildNamed(signal, "signalValue");
      if ((s.name.empty() && s.var_id.empty()) || !value)
        throw InputError(ctx_.Where(signal),
                         "a check signal needs a signalName or varID and a signalValue",
                         "Add the missing element");
      s.value = ParseDaveMlNumber(ElementText(value), ctx_.Where(value));
      if (pugi::xml_node tol = ChildNamed(signal, "tol"))
        s.tol = ParseDaveMlNumber(ElementText(tol), ctx_.Where(tol));
      out->push_back(std::move(s));
    }
  }

  void ReadCheckData(const pugi::xml_node& node) {
    for (pugi::xml_node shot : node.children()) {
      if (shot.type() != pugi::node_element || LocalName(shot) != "staticShot") continue;
      DaveMlStaticShot s;
      s.name = shot.attribute("name").value();
      s.line = ctx_.LineOf(shot);
      ReadSignals(ChildNamed(shot, "checkInputs"), &s.inputs);
      ReadSignals(ChildNamed(shot, "checkOutputs"), &s.outputs);
      ReadSignals(ChildNamed(shot, "internalValues"), &s.internal_values);
      doc_.static_shots.push_back(std::move(s));
    }
  }

  const DaveMlXmlContext& ctx_;
  DaveMlDocument& doc_;
};

}  // namespace

DaveMlDocument ParseDaveMlDocument(std::string_view xml_text, const std::string& source_name) {
  DaveMlXmlContext ctx(source_name, xml_text);
  pugi::xml_document xml;
  pugi::xml_parse_result parsed =
      xml.load_buffer(xml_text.data(), xml_text.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!parsed) {
    std::ptrdiff_t offset = parsed.offset;
    int line = ctx.LineOfOffset(offset);
    throw InputError(source_name + ":" + std::to_string(line),
                     std::string("malformed XML: ") + parsed.description(),
                     "Fix the XML near that line (an editor with XML checking helps)");
  }
  pugi::xml_node root = xml.document_element();
  if (LocalName(root) != "DAVEfunc")
    throw InputError(ctx.Where(root), "the root element is not DAVEfunc",
                     "Give a DAVE-ML file (its root element is <DAVEfunc>)");
  DaveMlDocument doc;
  doc.source = source_name;
  Reader(ctx, &doc).ReadRoot(root);
  return doc;
}

}  // namespace aeroid
