// Builds a DaveMlPlan instruction by instruction: allocates registers, folds
// instructions whose operands are all constant (so `rtd = 180/pi` costs
// nothing per call), shares breakpoint searches between tables with the same
// breakpoint set, input and limits, and lowers MathML expressions (n-ary
// plus/times, piecewise, sec/csc/cot, log base, root degree) onto PlanOps.
// Used by CompileDaveMl (daveml_compiler.cc).
#pragma once

#include <functional>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "model/daveml_document.h"
#include "model/daveml_plan.h"

namespace aeroid {

class PlanBuilder {
 public:
  // `resolve` maps a ci varID to its (already compiled) register; it throws
  // InputError for an unknown one (given the expression line).
  using Resolver = std::function<int(const std::string& var_id, int line)>;

  PlanBuilder();

  int Constant(double value);
  int NewInput();  // a register written from outside before each run
  bool IsConstant(int reg) const { return is_constant_[reg]; }
  double ConstantValue(int reg) const { return plan_.register_template[reg]; }

  int Emit(PlanOp op, int a, int b = 0, int c = 0);
  int EmitClamp(int a, double lo, double hi);
  int EmitExpression(const DaveMlExpr& expr, const Resolver& resolve);
  // A table lookup: one search per dimension (shared where possible), then the
  // table. Folded to a constant when every input is constant.
  int EmitTable(PlanTable table, const std::vector<PlanSearch>& searches);

  // Finishes the plan (constant register list) and hands it over.
  DaveMlPlan Finish();

 private:
  int NewRegister(double initial, bool constant);
  int Chain(PlanOp op, const std::vector<int>& regs);
  int EmitSum(const DaveMlExpr& plus, const Resolver& resolve);
  int SearchFor(const PlanSearch& search);

  DaveMlPlan plan_;
  std::vector<bool> is_constant_;
  std::vector<bool> search_emitted_;
  std::map<std::tuple<std::vector<double>, int, double, double, bool, bool>, int> search_ids_;
};

}  // namespace aeroid
