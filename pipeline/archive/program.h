// A straight-line program of named scalar steps: the neutral form of an
// identified increment that the exporters print, as DAVE-ML MathML
// (daveml_export.h) and as C (c_export.h), so that both files are the same
// computation and one evaluator (EvaluateProgram) can check it. Every value is
// SI; a step reads the inputs and earlier steps only.
//
//   Program p;
//   p.inputs.push_back({"alpha", "rad", "angleOfAttack", "angle of attack"});
//   p.steps.push_back({"two_alpha", Mul(Num(2), Var("alpha")), "rad", ""});
//   std::vector<double> all = EvaluateProgram(p, {0.1});   // inputs, then steps
#pragma once

#include <string>
#include <vector>

namespace aeroid {

struct ProgramExpr {
  enum class Kind {
    kNumber,
    kVariable,
    kAdd,     // n-ary sum
    kSub,     // a - b
    kMul,     // n-ary product, left to right
    kDiv,     // a / b
    kLess,    // 1 if a < b else 0
    kSelect,  // args: condition, then, else (nested selects print as one piecewise)
    kMin,
    kMax,
    kCos,
    kSin,
    kPow,  // a^b, b an integer number
  };
  Kind kind = Kind::kNumber;
  double number = 0.0;
  std::string name;  // kVariable: an input or an earlier step
  std::vector<ProgramExpr> args;
};

ProgramExpr Num(double value);
ProgramExpr Var(const std::string& name);
ProgramExpr Add(std::vector<ProgramExpr> terms);  // 0 terms: 0; 1 term: itself
ProgramExpr Sub(ProgramExpr a, ProgramExpr b);
ProgramExpr Mul(std::vector<ProgramExpr> factors);  // 0 factors: 1; 1: itself
ProgramExpr Div(ProgramExpr a, ProgramExpr b);
ProgramExpr Less(ProgramExpr a, ProgramExpr b);
ProgramExpr Select(ProgramExpr condition, ProgramExpr if_true, ProgramExpr if_false);
ProgramExpr Min(ProgramExpr a, ProgramExpr b);
ProgramExpr Max(ProgramExpr a, ProgramExpr b);
ProgramExpr Cos(ProgramExpr a);
ProgramExpr Sin(ProgramExpr a);
ProgramExpr Pow(ProgramExpr a, int power);

struct ProgramInput {
  std::string name;           // identifier: DAVE-ML varID and C field name
  std::string daveml_units;   // SI in S-119 spelling: "rad", "m_s", "Pa", "rad_s", "nd"
  std::string standard_name;  // S-119 standard name (DAVE-ML name attribute)
  std::string description;
};

struct ProgramStep {
  std::string name;  // identifier
  ProgramExpr expr;
  std::string daveml_units;
  std::string description;
};

struct Program {
  std::vector<ProgramInput> inputs;
  std::vector<ProgramStep> steps;
  // The six outputs (steps' names), body axes: CX, CY, CZ, Cl, Cm, Cn.
  std::vector<std::string> outputs;
  std::vector<std::string> output_standard_names;
};

// Values of the inputs followed by every step, in order. Aborts (a bug) on a
// name that is neither an input nor an earlier step.
std::vector<double> EvaluateProgram(const Program& program, const std::vector<double>& inputs);
// The outputs only (program.outputs order).
std::vector<double> EvaluateProgramOutputs(const Program& program,
                                           const std::vector<double>& inputs);

// Removes the steps no output reads (directly or through other steps).
void PruneUnusedSteps(Program* program);

// True if `name` is a C identifier and a DAVE-ML varID ([A-Za-z_][A-Za-z0-9_]*).
bool IsProgramIdentifier(const std::string& name);

// Shortest decimal text that reads back to the same double ("%.17g" trimmed).
std::string ExactDecimal(double value);

}  // namespace aeroid
