// Printing an export Program as DAVE-ML 2.0 (see daveml_export.h).
#include "archive/daveml_export.h"

#include <sstream>

#include "core/error.h"

namespace aeroid {
namespace {

using Kind = ProgramExpr::Kind;

void Print(const ProgramExpr& e, const std::string& prefix, std::string* out);

void Apply(const char* op, const ProgramExpr& e, const std::string& prefix, std::string* out) {
  *out += "<apply><";
  *out += op;
  *out += "/>";
  for (const ProgramExpr& a : e.args) Print(a, prefix, out);
  *out += "</apply>";
}

void Print(const ProgramExpr& e, const std::string& prefix, std::string* out) {
  switch (e.kind) {
    case Kind::kNumber:
      *out += "<cn>" + ExactDecimal(e.number) + "</cn>";
      return;
    case Kind::kVariable:
      // "@name" is a variable of the enclosing file (the baseline's), unprefixed.
      *out += "<ci>" + (e.name[0] == '@' ? e.name.substr(1) : prefix + e.name) + "</ci>";
      return;
    case Kind::kAdd:
      return Apply("plus", e, prefix, out);
    case Kind::kSub:
      return Apply("minus", e, prefix, out);
    case Kind::kMul:
      return Apply("times", e, prefix, out);
    case Kind::kDiv:
      return Apply("divide", e, prefix, out);
    case Kind::kLess:
      return Apply("lt", e, prefix, out);
    case Kind::kMin:
      return Apply("min", e, prefix, out);
    case Kind::kMax:
      return Apply("max", e, prefix, out);
    case Kind::kCos:
      return Apply("cos", e, prefix, out);
    case Kind::kSin:
      return Apply("sin", e, prefix, out);
    case Kind::kPow:
      return Apply("power", e, prefix, out);
    case Kind::kSelect: {
      // A chain select(c1, a, select(c2, b, ... z)) is one piecewise whose
      // pieces are tried in order (the first true condition wins).
      *out += "<piecewise>";
      const ProgramExpr* node = &e;
      while (node->kind == Kind::kSelect) {
        *out += "<piece>";
        Print(node->args[1], prefix, out);
        // A condition is a comparison, or a 0/1 flag compared with 0.5.
        if (node->args[0].kind == Kind::kLess) {
          Print(node->args[0], prefix, out);
        } else {
          *out += "<apply><gt/>";
          Print(node->args[0], prefix, out);
          *out += "<cn>0.5</cn></apply>";
        }
        *out += "</piece>";
        node = &node->args[2];
      }
      *out += "<otherwise>";
      Print(*node, prefix, out);
      *out += "</otherwise></piecewise>";
      return;
    }
  }
  AEROID_CHECK_MSG(false, "unknown program expression");
}

}  // namespace

std::string XmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

std::string ProgramExprMathMl(const ProgramExpr& e, const std::string& prefix) {
  std::string out;
  Print(e, prefix, &out);
  return out;
}

std::string ProgramVariableDefs(const Program& program, const std::string& prefix,
                                bool inputs_as_inputs) {
  std::ostringstream o;
  if (inputs_as_inputs) {
    for (const ProgramInput& in : program.inputs) {
      o << "  <variableDef name=\"" << XmlEscape(in.standard_name) << "\" varID=\"" << prefix
        << in.name << "\" units=\"" << in.daveml_units << "\">\n"
        << "    <description>" << XmlEscape(in.description) << " (SI)</description>\n"
        << "    <isInput/>\n  </variableDef>\n";
    }
  }
  for (const ProgramStep& step : program.steps) {
    std::string name = prefix + step.name;
    bool output = false;
    for (size_t i = 0; i < program.outputs.size(); ++i)
      if (program.outputs[i] == step.name) {
        output = true;
        name = program.output_standard_names.at(i);
      }
    o << "  <variableDef name=\"" << XmlEscape(name) << "\" varID=\"" << prefix << step.name
      << "\" units=\"" << step.daveml_units << "\">\n";
    if (!step.description.empty())
      o << "    <description>" << XmlEscape(step.description) << "</description>\n";
    o << "    <calculation><math xmlns=\"http://www.w3.org/1998/Math/MathML\">"
      << ProgramExprMathMl(step.expr, prefix) << "</math></calculation>\n";
    if (output) o << "    <isOutput/>\n";
    o << "  </variableDef>\n";
  }
  return o.str();
}

std::string CheckDataXml(const std::vector<ExportShot>& shots) {
  std::ostringstream o;
  o << "  <checkData>\n";
  auto signal = [&](const ExportSignal& s, bool tol) {
    o << "        <signal><signalName>" << XmlEscape(s.name) << "</signalName><signalUnits>"
      << s.units << "</signalUnits><signalValue>" << ExactDecimal(s.value) << "</signalValue>";
    if (tol) o << "<tol>" << ExactDecimal(kExportCheckTolerance) << "</tol>";
    o << "</signal>\n";
  };
  for (const ExportShot& shot : shots) {
    o << "    <staticShot name=\"" << XmlEscape(shot.name) << "\">\n      <checkInputs>\n";
    for (const ExportSignal& s : shot.inputs) signal(s, false);
    o << "      </checkInputs>\n      <checkOutputs>\n";
    for (const ExportSignal& s : shot.outputs) signal(s, true);
    o << "      </checkOutputs>\n    </staticShot>\n";
  }
  o << "  </checkData>\n";
  return o.str();
}

std::string IncrementDaveMl(const Program& program, const ExportHeader& header,
                            const std::vector<ExportShot>& shots) {
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<!DOCTYPE DAVEfunc PUBLIC \"-//AIAA//DTD for Flight Dynamic Models - Functions 2.0//EN\"\n"
    << "  \"http://www.daveml.org/DTDs/2p0/DAVEfunc.dtd\">\n"
    << "<DAVEfunc xmlns=\"http://daveml.org/2010/DAVEML\">\n"
    << "  <fileHeader name=\"" << XmlEscape(header.title) << "\">\n"
    << "    <author name=\"" << XmlEscape(header.author) << "\" org=\"aeroid\"/>\n"
    << "    <creationDate date=\"" << header.creation_date << "\"/>\n"
    << "    <fileVersion>" << XmlEscape(header.file_version) << "</fileVersion>\n"
    << "    <description>\n"
    << XmlEscape(header.description) << "\n    </description>\n"
    << "  </fileHeader>\n"
    << ProgramVariableDefs(program, "") << CheckDataXml(shots) << "</DAVEfunc>\n";
  return o.str();
}

}  // namespace aeroid
