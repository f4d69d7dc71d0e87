// Instruction emission, constant folding and search sharing (see daveml_plan_builder.h).
#include "model/daveml_plan_builder.h"

#include <cmath>
#include <limits>

#include "core/error.h"
#include "model/daveml_tables.h"

namespace aeroid {

PlanBuilder::PlanBuilder() { NewRegister(0.0, true); }  // register 0: the unused operand

int PlanBuilder::NewRegister(double initial, bool constant) {
  plan_.register_template.push_back(initial);
  is_constant_.push_back(constant);
  return static_cast<int>(plan_.register_template.size()) - 1;
}

int PlanBuilder::Constant(double value) { return NewRegister(value, true); }
int PlanBuilder::NewInput() { return NewRegister(0.0, false); }

int PlanBuilder::Emit(PlanOp op, int a, int b, int c) {
  PlanInstruction ins;
  ins.op = op;
  ins.a = a, ins.b = b, ins.c = c;
  const bool constant = is_constant_[a] && is_constant_[b] && is_constant_[c];
  ins.dst = NewRegister(0.0, constant);
  if (constant)
    RunInstruction(plan_, ins, plan_.register_template.data(), nullptr);
  else
    plan_.instructions.push_back(ins);
  return ins.dst;
}

int PlanBuilder::EmitClamp(int a, double lo, double hi) {
  PlanInstruction ins;
  ins.op = PlanOp::kClamp;
  ins.a = a;
  ins.lo = lo, ins.hi = hi;
  ins.dst = NewRegister(0.0, is_constant_[a]);
  if (is_constant_[a])
    RunInstruction(plan_, ins, plan_.register_template.data(), nullptr);
  else
    plan_.instructions.push_back(ins);
  return ins.dst;
}

int PlanBuilder::Chain(PlanOp op, const std::vector<int>& regs) {
  int acc = regs[0];
  for (size_t i = 1; i < regs.size(); ++i) acc = Emit(op, acc, regs[i]);
  return acc;
}

int PlanBuilder::EmitExpression(const DaveMlExpr& e, const Resolver& resolve) {
  using Kind = DaveMlExpr::Kind;
  if (e.kind == Kind::kNumber) return Constant(e.number);
  if (e.kind == Kind::kVariable) return resolve(e.name, e.line);
  if (e.kind == Kind::kApply && e.name == "plus") return EmitSum(e, resolve);
  std::vector<int> r;
  for (const DaveMlExpr& arg : e.args) r.push_back(EmitExpression(arg, resolve));
  if (e.kind == Kind::kPiecewise) {
    // value0, cond0, value1, cond1, ..., [otherwise]: a select chain from the end.
    int acc = e.has_otherwise ? r.back() : Constant(std::numeric_limits<double>::quiet_NaN());
    const int pieces = static_cast<int>(e.args.size() - (e.has_otherwise ? 1 : 0)) / 2;
    for (int i = pieces - 1; i >= 0; --i) acc = Emit(PlanOp::kSelect, r[2 * i + 1], r[2 * i], acc);
    return acc;
  }
  const std::string& op = e.name;
  auto unary = [&](PlanOp o) { return Emit(o, r[0]); };
  if (op == "times") return Chain(PlanOp::kMul, r);
  if (op == "minus") return r.size() == 1 ? unary(PlanOp::kNeg) : Emit(PlanOp::kSub, r[0], r[1]);
  if (op == "divide") return Emit(PlanOp::kDiv, r[0], r[1]);
  if (op == "power") {
    if (IsConstant(r[1]) && ConstantValue(r[1]) == 2.0) return Emit(PlanOp::kMul, r[0], r[0]);
    return Emit(PlanOp::kPow, r[0], r[1]);
  }
  if (op == "root") {
    if (IsConstant(r[1]) && ConstantValue(r[1]) == 2.0) return unary(PlanOp::kSqrt);
    return Emit(PlanOp::kPow, r[0], Emit(PlanOp::kDiv, Constant(1.0), r[1]));
  }
  if (op == "log") return Emit(PlanOp::kDiv, unary(PlanOp::kLn), Emit(PlanOp::kLn, r[1]));
  if (op == "min") return Chain(PlanOp::kMin, r);
  if (op == "max") return Chain(PlanOp::kMax, r);
  if (op == "and") return Chain(PlanOp::kAnd, r);
  if (op == "or") return Chain(PlanOp::kOr, r);
  if (op == "xor") return Chain(PlanOp::kXor, r);
  if (op == "atan2") return Emit(PlanOp::kAtan2, r[0], r[1]);
  if (op == "sec") return Emit(PlanOp::kDiv, Constant(1.0), unary(PlanOp::kCos));
  if (op == "csc") return Emit(PlanOp::kDiv, Constant(1.0), unary(PlanOp::kSin));
  if (op == "cot") return Emit(PlanOp::kDiv, Constant(1.0), unary(PlanOp::kTan));
  static const std::map<std::string, PlanOp> kUnary = {
      {"abs", PlanOp::kAbs},     {"exp", PlanOp::kExp},      {"ln", PlanOp::kLn},
      {"floor", PlanOp::kFloor}, {"ceiling", PlanOp::kCeil}, {"sin", PlanOp::kSin},
      {"cos", PlanOp::kCos},     {"tan", PlanOp::kTan},      {"arcsin", PlanOp::kAsin},
      {"arccos", PlanOp::kAcos}, {"arctan", PlanOp::kAtan},  {"sinh", PlanOp::kSinh},
      {"cosh", PlanOp::kCosh},   {"tanh", PlanOp::kTanh},    {"not", PlanOp::kNot}};
  if (auto it = kUnary.find(op); it != kUnary.end()) return unary(it->second);
  static const std::map<std::string, PlanOp> kRelations = {
      {"lt", PlanOp::kLt}, {"le", PlanOp::kLe}, {"gt", PlanOp::kGt},
      {"ge", PlanOp::kGe}, {"eq", PlanOp::kEq}, {"neq", PlanOp::kNeq}};
  if (auto it = kRelations.find(op); it != kRelations.end()) {
    // a < b < c means a < b and b < c.
    int acc = Emit(it->second, r[0], r[1]);
    for (size_t i = 2; i < r.size(); ++i)
      acc = Emit(PlanOp::kAnd, acc, Emit(it->second, r[i - 1], r[i]));
    return acc;
  }
  AEROID_CHECK_MSG(false, "MathML operator '" + op + "' passed the parser but has no lowering");
  return 0;
}

int PlanBuilder::EmitSum(const DaveMlExpr& e, const Resolver& resolve) {
  // Terms that are products of two factors fold into fused multiply-adds:
  // plus(c, times(a, b), times(d, f)) -> muladd(d, f, muladd(a, b, c)).
  std::vector<int> plain;
  std::vector<std::pair<int, int>> products;
  for (const DaveMlExpr& arg : e.args) {
    if (arg.kind == DaveMlExpr::Kind::kApply && arg.name == "times" && arg.args.size() == 2)
      products.emplace_back(EmitExpression(arg.args[0], resolve),
                            EmitExpression(arg.args[1], resolve));
    else
      plain.push_back(EmitExpression(arg, resolve));
  }
  size_t first_product = 0;
  if (plain.empty())
    plain.push_back(Emit(PlanOp::kMul, products[0].first, products[0].second)), first_product = 1;
  int acc = Chain(PlanOp::kAdd, plain);
  for (size_t i = first_product; i < products.size(); ++i)
    acc = Emit(PlanOp::kMulAdd, products[i].first, products[i].second, acc);
  return acc;
}

int PlanBuilder::SearchFor(const PlanSearch& s) {
  auto key =
      std::make_tuple(s.breakpoints, s.input, s.lo, s.hi, s.extrapolate_below, s.extrapolate_above);
  auto [it, inserted] = search_ids_.try_emplace(key, static_cast<int>(plan_.searches.size()));
  if (inserted) {
    plan_.searches.push_back(s);
    search_emitted_.push_back(false);
  }
  return it->second;
}

int PlanBuilder::EmitTable(PlanTable table, const std::vector<PlanSearch>& searches) {
  AEROID_CHECK(static_cast<int>(searches.size()) <= kMaxTableDimensions);
  bool all_constant = true;
  for (const PlanSearch& s : searches) all_constant = all_constant && IsConstant(s.input);
  if (all_constant) {
    // Fold: evaluate once on a private copy of the searches.
    DaveMlPlan scratch;
    std::vector<SearchResult> results;
    table.searches.clear();
    for (const PlanSearch& s : searches) {
      table.searches.push_back(static_cast<int>(scratch.searches.size()));
      scratch.searches.push_back(s);
      results.push_back(SearchBreakpoints(s, plan_.register_template[s.input]));
    }
    return Constant(InterpolateTable(scratch, table, results.data(), nullptr));
  }
  table.searches.clear();
  for (const PlanSearch& s : searches) {
    const int id = SearchFor(s);
    table.searches.push_back(id);
    if (!search_emitted_[id]) {
      PlanInstruction ins;
      ins.op = PlanOp::kSearch;
      ins.a = s.input;
      ins.aux = id;
      plan_.instructions.push_back(ins);
      search_emitted_[id] = true;
    }
  }
  PlanInstruction ins;
  ins.op = PlanOp::kTable;
  ins.aux = static_cast<int>(plan_.tables.size());
  ins.dst = NewRegister(0.0, false);
  plan_.tables.push_back(std::move(table));
  plan_.instructions.push_back(ins);
  return ins.dst;
}

DaveMlPlan PlanBuilder::Finish() {
  plan_.constant_registers.clear();
  for (size_t i = 0; i < is_constant_.size(); ++i)
    if (is_constant_[i]) plan_.constant_registers.push_back(static_cast<int>(i));
  return std::move(plan_);
}

}  // namespace aeroid
