// The parsed content of a DAVE-ML file, before compilation: plain data that
// mirrors the S-119 elements aeroid uses, each with the line it came from so
// the compiler's messages can point at it. Filled by ParseDaveMlDocument
// (daveml_parser.h), turned into a plan by CompileDaveMl (daveml_compiler.h).
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "model/daveml_plan.h"

namespace aeroid {

// A MathML content expression (the body of a calculation).
struct DaveMlExpr {
  enum class Kind { kNumber, kVariable, kApply, kPiecewise };
  Kind kind = Kind::kNumber;
  double number = 0.0;           // kNumber
  std::string name;              // kVariable: varID; kApply: operator (MathML name)
  std::vector<DaveMlExpr> args;  // kApply operands; kPiecewise: value, condition, ...,
                                 // [otherwise value] (odd size when otherwise present)
  bool has_otherwise = false;    // kPiecewise
  int line = 0;
};

struct DaveMlVariable {
  std::string var_id, name, units;
  std::optional<double> initial_value;
  double min_value = -std::numeric_limits<double>::infinity();
  double max_value = std::numeric_limits<double>::infinity();
  bool is_input = false, is_output = false;
  std::optional<DaveMlExpr> calculation;
  int line = 0;
};

struct DaveMlBreakpoints {
  std::string bp_id, units;
  std::vector<double> values;
  int line = 0;
};

struct DaveMlGriddedTable {
  std::string gt_id, name;
  std::vector<std::string> bp_ids;  // first = slowest-varying dimension
  std::vector<double> data;
  int line = 0;
};

struct DaveMlUngriddedTable {
  std::string ut_id, name;
  std::vector<std::vector<double>> points;  // each: independent values..., dependent value
  int line = 0;
};

struct DaveMlIndependentRef {
  std::string var_id;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool extrapolate_below = false, extrapolate_above = false;
  Interpolation interpolation = Interpolation::kLinear;
  std::string bp_id;  // set for independentVarPts (an inline breakpoint set)
  int line = 0;
};

struct DaveMlFunction {
  std::string name;
  std::vector<DaveMlIndependentRef> independents;
  std::string dependent_var_id;
  std::string gridded_table_id;    // griddedTableDef/Ref, or an inline dependentVarPts
  std::string ungridded_table_id;  // ungriddedTableDef/Ref
  int line = 0;
};

// One checkInputs/checkOutputs/internalValues signal.
struct DaveMlCheckSignal {
  std::string name, var_id, units;  // name or var_id identifies the variable
  double value = 0.0;
  std::optional<double> tol;
  int line = 0;
};

struct DaveMlStaticShot {
  std::string name;
  std::vector<DaveMlCheckSignal> inputs, outputs, internal_values;
  int line = 0;
};

struct DaveMlDocument {
  std::string source;  // file name for messages
  std::string title;   // fileHeader name
  std::vector<DaveMlVariable> variables;
  std::vector<DaveMlBreakpoints> breakpoints;
  std::vector<DaveMlGriddedTable> gridded_tables;
  std::vector<DaveMlUngriddedTable> ungridded_tables;
  std::vector<DaveMlFunction> functions;
  std::vector<DaveMlStaticShot> static_shots;
};

}  // namespace aeroid
