// The compiled form of a DAVE-ML model: a flat, topologically ordered list of
// instructions over a register array, plus the breakpoint searches and tables
// they use. Built once by CompileDaveMl (daveml_compiler.h); evaluated per call
// by RunPlan (daveml_eval.cc) without touching XML or walking a tree.
//
// Registers hold values in the file's own units; the conversion to and from SI
// happens at the model boundary (daveml_model.h). Constant subexpressions are
// folded at compile time into the register template.
//
// Derivatives are forward-mode automatic differentiation: every register
// carries a tangent row of d(register)/d(inputs_si), propagated through each
// instruction by its exact local partials (daveml_eval.cc). At a kink (a table
// breakpoint, abs(0), min/max ties, a clamp limit) the derivative is one-sided:
// the right-hand one at interior breakpoints and the inside one at limits.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace aeroid {

enum class PlanOp : std::uint8_t {
  kCopy,
  kNeg,
  kAdd,
  kSub,
  kMul,
  kMulAdd,  // dst = a * b + c (plus over products, fused)
  kDiv,
  kPow,
  kAbs,
  kMin,
  kMax,
  kSin,
  kCos,
  kTan,
  kAsin,
  kAcos,
  kAtan,
  kAtan2,
  kSinh,
  kCosh,
  kTanh,
  kExp,
  kLn,
  kSqrt,
  kFloor,
  kCeil,
  kLt,
  kLe,
  kGt,
  kGe,
  kEq,
  kNeq,
  kAnd,
  kOr,
  kXor,
  kNot,
  kSelect,  // dst = a != 0 ? b : c
  kClamp,   // dst = min(max(a, lo), hi)
  kSearch,  // breakpoint search `aux` on register a (writes the search result)
  kTable,   // table `aux` from its searches
};

struct PlanInstruction {
  PlanOp op = PlanOp::kCopy;
  std::int32_t dst = 0, a = 0, b = 0, c = 0;
  std::int32_t aux = 0;
  double lo = 0.0, hi = 0.0;  // kClamp limits
};

// Where an input lies in a breakpoint set: interval [bp[index], bp[index+1]],
// fraction t (outside [0, 1] only when extrapolating) and dt/dx (0 when held).
// Trivially constructible so per-call scratch arrays cost nothing to create;
// SearchBreakpoints sets every field.
struct SearchResult {
  std::int32_t index;
  double t;
  double dt_dx;
};

// One shared breakpoint search: the same set, input and limits give one search
// however many tables use it.
struct PlanSearch {
  std::vector<double> breakpoints;  // strictly increasing, at least 1 value
  std::int32_t input = 0;           // register
  double lo = 0.0, hi = 0.0;        // input limits (min/max attributes or +-inf)
  bool extrapolate_below = false, extrapolate_above = false;
};

enum class Interpolation : std::uint8_t { kLinear, kDiscrete, kFloor, kCeiling, kCubicSpline };

struct PlanTable {
  std::vector<std::int32_t> searches;        // one per dimension, first = slowest
  std::vector<Interpolation> interpolation;  // per dimension
  std::vector<std::int32_t> strides;         // in `data`, per dimension
  std::vector<double> data;                  // row-major, last dimension fastest
  std::vector<double> second_derivatives;    // natural cubic spline (1-D cubic only)
  std::string name;                          // for messages
};

struct DaveMlPlan {
  std::vector<double> register_template;         // constants and defaults
  std::vector<std::int32_t> constant_registers;  // tangent rows that stay zero
  std::vector<PlanInstruction> instructions;
  std::vector<PlanSearch> searches;
  std::vector<PlanTable> tables;
  std::vector<std::int32_t> input_registers;     // raw inputs (file units)
  std::vector<std::int32_t> output_registers;    // outputs (file units)
  std::vector<std::int32_t> variable_registers;  // every variableDef, file order
  int num_registers() const { return static_cast<int>(register_template.size()); }
};

// Runs the plan on `regs` (already holding the template with the inputs
// stored). With `tangents` non-null (num_registers x n rows, input rows
// seeded, constant rows zeroed), also propagates d/d(inputs).
void RunPlan(const DaveMlPlan& plan, double* regs, SearchResult* searches, double* tangents, int n);

// Executes a single instruction without tangents (compile-time constant folding).
void RunInstruction(const DaveMlPlan& plan, const PlanInstruction& ins, double* regs,
                    SearchResult* searches);

}  // namespace aeroid
