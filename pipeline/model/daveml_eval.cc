// The plan interpreter: one pass over the instruction list, values and, when
// asked, forward-mode tangents (see daveml_plan.h). Each instruction computes
// its value and its exact local partials pa, pb, pc with respect to its
// operands; the tangent row of the result is pa*T[a] + pb*T[b] + pc*T[c].
#include <cmath>

#include "model/daveml_plan.h"
#include "model/daveml_tables.h"

namespace aeroid {
namespace {

struct Partials {
  double a = 0.0, b = 0.0, c = 0.0;
};

template <bool kTangent>
inline double Step(const DaveMlPlan& plan, const PlanInstruction& ins, const double* r,
                   SearchResult* searches, Partials* p, double* table_grad) {
  const double a = r[ins.a], b = r[ins.b];
  switch (ins.op) {
    case PlanOp::kCopy:
      p->a = 1.0;
      return a;
    case PlanOp::kNeg:
      p->a = -1.0;
      return -a;
    case PlanOp::kAdd:
      p->a = 1.0, p->b = 1.0;
      return a + b;
    case PlanOp::kSub:
      p->a = 1.0, p->b = -1.0;
      return a - b;
    case PlanOp::kMulAdd:
      p->a = b, p->b = a, p->c = 1.0;
      return a * b + r[ins.c];
    case PlanOp::kMul:
      p->a = b, p->b = a;
      return a * b;
    case PlanOp::kDiv: {
      const double v = a / b;
      if (kTangent) p->a = 1.0 / b, p->b = -v / b;
      return v;
    }
    case PlanOp::kPow: {
      const double v = std::pow(a, b);
      if (kTangent) {
        p->a = b == 0.0 ? 0.0 : b * std::pow(a, b - 1.0);
        p->b = a > 0.0 ? v * std::log(a) : 0.0;
      }
      return v;
    }
    case PlanOp::kAbs:
      p->a = a < 0.0 ? -1.0 : 1.0;
      return std::abs(a);
    case PlanOp::kMin:
      p->a = a <= b ? 1.0 : 0.0, p->b = 1.0 - p->a;
      return a <= b ? a : b;
    case PlanOp::kMax:
      p->a = a >= b ? 1.0 : 0.0, p->b = 1.0 - p->a;
      return a >= b ? a : b;
    case PlanOp::kSin:
      if (kTangent) p->a = std::cos(a);
      return std::sin(a);
    case PlanOp::kCos:
      if (kTangent) p->a = -std::sin(a);
      return std::cos(a);
    case PlanOp::kTan: {
      const double v = std::tan(a);
      p->a = 1.0 + v * v;
      return v;
    }
    case PlanOp::kAsin:
      if (kTangent) p->a = 1.0 / std::sqrt(1.0 - a * a);
      return std::asin(a);
    case PlanOp::kAcos:
      if (kTangent) p->a = -1.0 / std::sqrt(1.0 - a * a);
      return std::acos(a);
    case PlanOp::kAtan:
      p->a = 1.0 / (1.0 + a * a);
      return std::atan(a);
    case PlanOp::kAtan2: {  // atan2(a = y, b = x)
      const double rr = a * a + b * b;
      if (kTangent) p->a = b / rr, p->b = -a / rr;
      return std::atan2(a, b);
    }
    case PlanOp::kSinh:
      if (kTangent) p->a = std::cosh(a);
      return std::sinh(a);
    case PlanOp::kCosh:
      if (kTangent) p->a = std::sinh(a);
      return std::cosh(a);
    case PlanOp::kTanh: {
      const double v = std::tanh(a);
      p->a = 1.0 - v * v;
      return v;
    }
    case PlanOp::kExp: {
      const double v = std::exp(a);
      p->a = v;
      return v;
    }
    case PlanOp::kLn:
      p->a = 1.0 / a;
      return std::log(a);
    case PlanOp::kSqrt: {
      const double v = std::sqrt(a);
      if (kTangent) p->a = 0.5 / v;
      return v;
    }
    case PlanOp::kFloor:
      return std::floor(a);
    case PlanOp::kCeil:
      return std::ceil(a);
    case PlanOp::kLt:
      return a < b ? 1.0 : 0.0;
    case PlanOp::kLe:
      return a <= b ? 1.0 : 0.0;
    case PlanOp::kGt:
      return a > b ? 1.0 : 0.0;
    case PlanOp::kGe:
      return a >= b ? 1.0 : 0.0;
    case PlanOp::kEq:
      return a == b ? 1.0 : 0.0;
    case PlanOp::kNeq:
      return a != b ? 1.0 : 0.0;
    case PlanOp::kAnd:
      return (a != 0.0 && b != 0.0) ? 1.0 : 0.0;
    case PlanOp::kOr:
      return (a != 0.0 || b != 0.0) ? 1.0 : 0.0;
    case PlanOp::kXor:
      return ((a != 0.0) != (b != 0.0)) ? 1.0 : 0.0;
    case PlanOp::kNot:
      return a == 0.0 ? 1.0 : 0.0;
    case PlanOp::kSelect:
      if (a != 0.0) {
        p->b = 1.0;
        return b;
      }
      p->c = 1.0;
      return r[ins.c];
    case PlanOp::kClamp:
      if (a < ins.lo) return ins.lo;
      if (a > ins.hi) return ins.hi;
      p->a = 1.0;
      return a;
    case PlanOp::kSearch:
      searches[ins.aux] = SearchBreakpoints(plan.searches[ins.aux], a);
      return a;  // dst is a;  the result lives in `searches`
    case PlanOp::kTable:
      return InterpolateTable(plan, plan.tables[ins.aux], searches,
                              kTangent ? table_grad : nullptr);
  }
  return 0.0;
}

}  // namespace

void RunInstruction(const DaveMlPlan& plan, const PlanInstruction& ins, double* regs,
                    SearchResult* searches) {
  Partials p;
  const double v = Step<false>(plan, ins, regs, searches, &p, nullptr);
  if (ins.op != PlanOp::kSearch) regs[ins.dst] = v;
}

namespace {

// The tangent pass with the row length known at compile time when kN > 0
// (the loops over inputs then unroll and vectorise); kN == 0 is the general case.
template <int kN>
void RunWithTangents(const DaveMlPlan& plan, double* regs, SearchResult* searches, double* tangents,
                     int n_dynamic) {
  const int n = kN > 0 ? kN : n_dynamic;
  double grad[kMaxTableDimensions];
  for (const PlanInstruction& ins : plan.instructions) {
    Partials p;
    const double v = Step<true>(plan, ins, regs, searches, &p, grad);
    if (ins.op == PlanOp::kSearch) continue;
    regs[ins.dst] = v;
    double* out = tangents + static_cast<size_t>(ins.dst) * n;
    for (int k = 0; k < n; ++k) out[k] = 0.0;
    // Terms with a zero partial are skipped, not multiplied: an unselected
    // piecewise branch or a held table input may carry an infinite tangent
    // (0 * inf would be NaN).
    if (ins.op == PlanOp::kTable) {
      const PlanTable& table = plan.tables[ins.aux];
      for (size_t d = 0; d < table.searches.size(); ++d) {
        if (grad[d] == 0.0) continue;
        const double* in =
            tangents + static_cast<size_t>(plan.searches[table.searches[d]].input) * n;
        for (int k = 0; k < n; ++k) out[k] += grad[d] * in[k];
      }
      continue;
    }
    const double* ta = tangents + static_cast<size_t>(ins.a) * n;
    const double* tb = tangents + static_cast<size_t>(ins.b) * n;
    const double* tc = tangents + static_cast<size_t>(ins.c) * n;
    if (p.a != 0.0)
      for (int k = 0; k < n; ++k) out[k] += p.a * ta[k];
    if (p.b != 0.0)
      for (int k = 0; k < n; ++k) out[k] += p.b * tb[k];
    if (p.c != 0.0)
      for (int k = 0; k < n; ++k) out[k] += p.c * tc[k];
  }
}

}  // namespace

void RunPlan(const DaveMlPlan& plan, double* regs, SearchResult* searches, double* tangents,
             int n) {
  if (tangents == nullptr) {
    for (const PlanInstruction& ins : plan.instructions) {
      Partials p;
      const double v = Step<false>(plan, ins, regs, searches, &p, nullptr);
      if (ins.op != PlanOp::kSearch) regs[ins.dst] = v;
    }
    return;
  }
  switch (n) {
    case 1:
      return RunWithTangents<1>(plan, regs, searches, tangents, n);
    case 2:
      return RunWithTangents<2>(plan, regs, searches, tangents, n);
    case 3:
      return RunWithTangents<3>(plan, regs, searches, tangents, n);
    case 4:
      return RunWithTangents<4>(plan, regs, searches, tangents, n);
    case 6:
      return RunWithTangents<6>(plan, regs, searches, tangents, n);
    case 8:
      return RunWithTangents<8>(plan, regs, searches, tangents, n);
    case 9:
      return RunWithTangents<9>(plan, regs, searches, tangents, n);
    case 12:
      return RunWithTangents<12>(plan, regs, searches, tangents, n);
    default:
      return RunWithTangents<0>(plan, regs, searches, tangents, n);
  }
}

}  // namespace aeroid
