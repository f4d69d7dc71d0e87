// Construction and reference evaluation of export programs (see program.h).
#include "archive/program.h"

#include <charconv>
#include <cmath>
#include <map>
#include <set>

#include "core/error.h"

namespace aeroid {
namespace {

using Kind = ProgramExpr::Kind;

ProgramExpr Node(Kind kind, std::vector<ProgramExpr> args) {
  ProgramExpr e;
  e.kind = kind;
  e.args = std::move(args);
  return e;
}

double Eval(const ProgramExpr& e, const std::map<std::string, int>& index,
            const std::vector<double>& values) {
  auto arg = [&](size_t i) { return Eval(e.args[i], index, values); };
  switch (e.kind) {
    case Kind::kNumber:
      return e.number;
    case Kind::kVariable: {
      const auto it = index.find(e.name);
      AEROID_CHECK_MSG(it != index.end(), "program reads an undefined name");
      return values[it->second];
    }
    case Kind::kAdd: {
      double s = arg(0);
      for (size_t i = 1; i < e.args.size(); ++i) s += arg(i);
      return s;
    }
    case Kind::kSub:
      return arg(0) - arg(1);
    case Kind::kMul: {
      double p = arg(0);
      for (size_t i = 1; i < e.args.size(); ++i) p *= arg(i);
      return p;
    }
    case Kind::kDiv:
      return arg(0) / arg(1);
    case Kind::kLess:
      return arg(0) < arg(1) ? 1.0 : 0.0;
    case Kind::kSelect:
      return arg(0) != 0.0 ? arg(1) : arg(2);
    case Kind::kMin:
      return std::fmin(arg(0), arg(1));
    case Kind::kMax:
      return std::fmax(arg(0), arg(1));
    case Kind::kCos:
      return std::cos(arg(0));
    case Kind::kSin:
      return std::sin(arg(0));
    case Kind::kPow:
      return std::pow(arg(0), arg(1));
  }
  AEROID_CHECK_MSG(false, "unknown program expression");
  return 0.0;
}

}  // namespace

ProgramExpr Num(double value) {
  ProgramExpr e;
  e.kind = Kind::kNumber;
  e.number = value;
  return e;
}

ProgramExpr Var(const std::string& name) {
  ProgramExpr e;
  e.kind = Kind::kVariable;
  e.name = name;
  return e;
}

ProgramExpr Add(std::vector<ProgramExpr> terms) {
  if (terms.empty()) return Num(0.0);
  if (terms.size() == 1) return std::move(terms[0]);
  return Node(Kind::kAdd, std::move(terms));
}

ProgramExpr Sub(ProgramExpr a, ProgramExpr b) {
  return Node(Kind::kSub, {std::move(a), std::move(b)});
}

ProgramExpr Mul(std::vector<ProgramExpr> factors) {
  if (factors.empty()) return Num(1.0);
  if (factors.size() == 1) return std::move(factors[0]);
  return Node(Kind::kMul, std::move(factors));
}

ProgramExpr Div(ProgramExpr a, ProgramExpr b) {
  return Node(Kind::kDiv, {std::move(a), std::move(b)});
}

ProgramExpr Less(ProgramExpr a, ProgramExpr b) {
  return Node(Kind::kLess, {std::move(a), std::move(b)});
}

ProgramExpr Select(ProgramExpr condition, ProgramExpr if_true, ProgramExpr if_false) {
  return Node(Kind::kSelect, {std::move(condition), std::move(if_true), std::move(if_false)});
}

ProgramExpr Min(ProgramExpr a, ProgramExpr b) {
  return Node(Kind::kMin, {std::move(a), std::move(b)});
}

ProgramExpr Max(ProgramExpr a, ProgramExpr b) {
  return Node(Kind::kMax, {std::move(a), std::move(b)});
}

ProgramExpr Cos(ProgramExpr a) { return Node(Kind::kCos, {std::move(a)}); }
ProgramExpr Sin(ProgramExpr a) { return Node(Kind::kSin, {std::move(a)}); }
ProgramExpr Pow(ProgramExpr a, int power) {
  return Node(Kind::kPow, {std::move(a), Num(static_cast<double>(power))});
}

std::vector<double> EvaluateProgram(const Program& program, const std::vector<double>& inputs) {
  AEROID_CHECK(inputs.size() == program.inputs.size());
  std::map<std::string, int> index;
  std::vector<double> values = inputs;
  for (size_t i = 0; i < program.inputs.size(); ++i)
    index[program.inputs[i].name] = static_cast<int>(i);
  for (const ProgramStep& step : program.steps) {
    values.push_back(Eval(step.expr, index, values));
    index[step.name] = static_cast<int>(values.size()) - 1;
  }
  return values;
}

std::vector<double> EvaluateProgramOutputs(const Program& program,
                                           const std::vector<double>& inputs) {
  const std::vector<double> all = EvaluateProgram(program, inputs);
  std::vector<double> out;
  for (const std::string& name : program.outputs) {
    size_t i = program.inputs.size();
    for (; i < all.size(); ++i)
      if (program.steps[i - program.inputs.size()].name == name) break;
    AEROID_CHECK_MSG(i < all.size(), "program output names no step");
    out.push_back(all[i]);
  }
  return out;
}

namespace {
void Reads(const ProgramExpr& e, std::set<std::string>* names) {
  if (e.kind == Kind::kVariable) names->insert(e.name);
  for (const ProgramExpr& a : e.args) Reads(a, names);
}
}  // namespace

void PruneUnusedSteps(Program* program) {
  std::set<std::string> needed(program->outputs.begin(), program->outputs.end());
  std::vector<bool> keep(program->steps.size(), false);
  for (size_t i = program->steps.size(); i-- > 0;) {
    if (!needed.count(program->steps[i].name)) continue;
    keep[i] = true;
    Reads(program->steps[i].expr, &needed);
  }
  std::vector<ProgramStep> kept;
  for (size_t i = 0; i < program->steps.size(); ++i)
    if (keep[i]) kept.push_back(std::move(program->steps[i]));
  program->steps = std::move(kept);
}

bool IsProgramIdentifier(const std::string& name) {
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0]))) return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

std::string ExactDecimal(double value) {
  AEROID_CHECK_MSG(std::isfinite(value), "an exported number must be finite");
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, value);
  AEROID_CHECK(r.ec == std::errc());
  return std::string(buffer, r.ptr);
}

}  // namespace aeroid
