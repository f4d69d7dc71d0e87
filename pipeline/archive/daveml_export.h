// DAVE-ML 2.0 (AIAA S-119) export of an identified increment: the increment
// alone as a self-contained DAVEfunc (IncrementDaveMl), and the total model,
// baseline plus increment, as the baseline's own file with the increment's
// variables added and its outputs summed (TotalDaveMl, daveml_total.cc). Both
// carry the model version's provenance in the fileHeader and checkData
// staticShots computed by aeroid's own evaluation, so the receiving
// simulation can verify its import (`aeroid model check FILE.dml` runs them).
//
//   ExportHeader header = ...;                   // title, version id, date, provenance
//   std::string xml = IncrementDaveMl(program, header, shots);
#pragma once

#include <string>
#include <vector>

#include "archive/program.h"

namespace aeroid {

struct ExportHeader {
  std::string title;          // fileHeader name
  std::string file_version;   // the model version's id
  std::string creation_date;  // YYYY-MM-DD (the version's registration date)
  std::string author = "aeroid";
  std::string description;  // provenance, one item a line
};

struct ExportSignal {
  std::string name;   // signalName: an input's or output's standard name
  std::string units;  // DAVE-ML units
  double value = 0.0;
};

struct ExportShot {
  std::string name;
  std::vector<ExportSignal> inputs, outputs;
};

// Absolute tolerance written on every checkOutputs signal (coefficients are
// dimensionless and of order 0.01-1; the numbers are written exactly).
inline constexpr double kExportCheckTolerance = 1e-10;

// MathML 2 content markup of one expression (nested selects as one piecewise),
// every name given `prefix`.
std::string ProgramExprMathMl(const ProgramExpr& e, const std::string& prefix);

// A variableDef per input (isInput) and per step (calculation; the outputs
// marked isOutput), names prefixed by `prefix`; no enclosing element.
std::string ProgramVariableDefs(const Program& program, const std::string& prefix,
                                bool inputs_as_inputs = true);

// The whole DAVEfunc text of the increment alone.
std::string IncrementDaveMl(const Program& program, const ExportHeader& header,
                            const std::vector<ExportShot>& shots);

// <checkData> with the shots; tolerance kExportCheckTolerance.
std::string CheckDataXml(const std::vector<ExportShot>& shots);

// XML text escaping (&, <, >, ").
std::string XmlEscape(const std::string& text);

}  // namespace aeroid
