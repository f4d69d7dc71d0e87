// Cross-reference checks, topological ordering and lowering (see daveml_compiler.h).
#include "model/daveml_compiler.h"

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "core/error.h"
#include "model/daveml_plan_builder.h"
#include "model/daveml_tables.h"
#include "model/daveml_units.h"

namespace aeroid {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

// Not in the anonymous namespace: DaveMlModel befriends it to fill its fields.
class DaveMlCompiler {
 public:
  explicit DaveMlCompiler(const DaveMlDocument& doc) : doc_(doc) {}

  DaveMlModel Run() {
    IndexEverything();
    const int n = static_cast<int>(doc_.variables.size());
    reg_.assign(n, -1);
    state_.assign(n, kUnvisited);
    // Inputs get their registers first, in file order.
    for (int v = 0; v < n; ++v)
      if (IsInput(v)) {
        input_vars_.push_back(v);
        input_regs_.push_back(builder_.NewInput());
      }
    order_state_.assign(n, kUnvisited);
    for (int v = 0; v < n; ++v) Order(v);
    return MakeModel();
  }

 private:
  enum State { kUnvisited, kInProgress, kDone };

  std::string VarWhere(int v) const {
    return doc_.source + ":" + std::to_string(doc_.variables[v].line) + " <variableDef varID=\"" +
           doc_.variables[v].var_id + "\">";
  }
  std::string LineWhere(int line, const std::string& element) const {
    return doc_.source + ":" + std::to_string(line) + " <" + element + ">";
  }

  bool IsInput(int v) const {
    const DaveMlVariable& var = doc_.variables[v];
    if (var.is_input) return true;
    // DAVE-ML 1.x: a variable nothing defines and with no value is an input.
    return !var.calculation && function_of_.count(v) == 0 && !var.initial_value;
  }

  void IndexEverything() {
    for (int v = 0; v < static_cast<int>(doc_.variables.size()); ++v) {
      const DaveMlVariable& var = doc_.variables[v];
      auto [it, inserted] = var_index_.try_emplace(var.var_id, v);
      if (!inserted)
        throw InputError(VarWhere(v),
                         "varID '" + var.var_id + "' is already defined on line " +
                             std::to_string(doc_.variables[it->second].line),
                         "Give every variableDef its own varID");
      if (var.is_input && var.calculation)
        throw InputError(VarWhere(v), "an input (isInput) cannot also have a calculation",
                         "Remove isInput or the calculation");
    }
    for (const DaveMlBreakpoints& bp : doc_.breakpoints) {
      std::string where = LineWhere(bp.line, "breakpointDef bpID=\"" + bp.bp_id + "\"");
      if (!bp_index_.try_emplace(bp.bp_id, &bp).second)
        throw InputError(where, "bpID '" + bp.bp_id + "' is defined twice", "Rename one");
      if (bp.values.empty()) throw InputError(where, "has no breakpoints", "List at least one");
      for (size_t i = 1; i < bp.values.size(); ++i)
        if (!(bp.values[i] > bp.values[i - 1]))
          throw InputError(
              where,
              "breakpoints are not strictly increasing (value " + std::to_string(i + 1) + ")",
              "Sort them and remove duplicates");
    }
    for (const DaveMlGriddedTable& t : doc_.gridded_tables)
      if (!gt_index_.try_emplace(t.gt_id, &t).second)
        throw InputError(LineWhere(t.line, "griddedTableDef"),
                         "gtID '" + t.gt_id + "' is defined twice", "Rename one");
    for (const DaveMlUngriddedTable& t : doc_.ungridded_tables)
      if (!ut_index_.try_emplace(t.ut_id, &t).second)
        throw InputError(LineWhere(t.line, "ungriddedTableDef"),
                         "utID '" + t.ut_id + "' is defined twice", "Rename one");
    for (int f = 0; f < static_cast<int>(doc_.functions.size()); ++f) {
      const DaveMlFunction& fn = doc_.functions[f];
      std::string where = LineWhere(fn.line, "function name=\"" + fn.name + "\"");
      int v = FindVar(fn.dependent_var_id, where, "dependentVarRef");
      if (doc_.variables[v].calculation || doc_.variables[v].is_input)
        throw InputError(where,
                         "its output '" + fn.dependent_var_id + "' is also " +
                             (doc_.variables[v].is_input ? "an input" : "calculated"),
                         "Define each variable once");
      auto [it, inserted] = function_of_.try_emplace(v, f);
      if (!inserted)
        throw InputError(where,
                         "'" + fn.dependent_var_id +
                             "' is already the output of the function "
                             "on line " +
                             std::to_string(doc_.functions[it->second].line),
                         "Define each variable once");
      for (const DaveMlIndependentRef& ref : fn.independents)
        FindVar(ref.var_id, LineWhere(ref.line, "independentVarRef"), "independentVarRef");
    }
  }

  int FindVar(const std::string& var_id, const std::string& where, const std::string& what) const {
    auto it = var_index_.find(var_id);
    if (it == var_index_.end())
      throw InputError(where, what + " varID '" + var_id + "' names no variableDef",
                       "Define the variable or correct the varID");
    return it->second;
  }

  // The variables v uses, in the order Visit meets them: the ci of its
  // calculation, depth first, or its function's independentVarRefs.
  void CollectCi(const DaveMlExpr& e, std::vector<int>* out) const {
    if (e.kind == DaveMlExpr::Kind::kVariable)
      out->push_back(FindVar(e.name, LineWhere(e.line, "ci"), "ci"));
    for (const DaveMlExpr& a : e.args) CollectCi(a, out);  // depth bounded by the MathML parser
  }
  std::vector<int> Dependencies(int v) const {
    std::vector<int> deps;
    const DaveMlVariable& var = doc_.variables[v];
    if (IsInput(v)) return deps;
    if (var.calculation) {
      CollectCi(*var.calculation, &deps);
    } else if (function_of_.count(v)) {
      for (const DaveMlIndependentRef& ref : doc_.functions[function_of_.at(v)].independents)
        deps.push_back(
            FindVar(ref.var_id, LineWhere(ref.line, "independentVarRef"), "independentVarRef"));
    }
    return deps;
  }

  // Visits `root` and what it depends on, dependencies first, with an
  // explicit stack: Visit's own recursion went as deep as the longest chain
  // of dependencies, and a 3 MB file of 20,000 variables, each using the one
  // defined after it, overflowed the stack (found while fuzzing the reader).
  // Visit then finds every dependency done and recurses one level at most.
  void Order(int root) {
    if (order_state_[root] != kUnvisited) return;
    struct Frame {
      int v;
      std::vector<int> deps;
      size_t next = 0;
    };
    std::vector<Frame> frames;
    order_state_[root] = kInProgress;
    frames.push_back({root, Dependencies(root)});
    while (!frames.empty()) {
      Frame& f = frames.back();
      if (f.next == f.deps.size()) {
        const int v = f.v;
        frames.pop_back();
        order_state_[v] = kDone;
        Visit(v);
        continue;
      }
      const int u = f.deps[f.next++];
      if (order_state_[u] == kDone) continue;
      if (order_state_[u] == kInProgress) {
        std::string cycle;
        bool on = false;
        for (const Frame& g : frames) {
          on = on || g.v == u;
          if (on) cycle += doc_.variables[g.v].var_id + " -> ";
        }
        throw InputError(VarWhere(u), "cyclic dependency: " + cycle + doc_.variables[u].var_id,
                         "Break the cycle: a variable cannot depend on itself");
      }
      order_state_[u] = kInProgress;
      frames.push_back({u, Dependencies(u)});
    }
  }

  void Visit(int v) {
    if (state_[v] == kDone) return;
    if (state_[v] == kInProgress) {
      std::string cycle;
      bool on = false;
      for (int u : stack_) {
        on = on || u == v;
        if (on) cycle += doc_.variables[u].var_id + " -> ";
      }
      throw InputError(VarWhere(v), "cyclic dependency: " + cycle + doc_.variables[v].var_id,
                       "Break the cycle: a variable cannot depend on itself");
    }
    state_[v] = kInProgress;
    stack_.push_back(v);
    const DaveMlVariable& var = doc_.variables[v];
    int reg = -1;
    if (IsInput(v)) {
      for (size_t i = 0; i < input_vars_.size(); ++i)
        if (input_vars_[i] == v) reg = input_regs_[i];
    } else if (var.calculation) {
      reg = builder_.EmitExpression(*var.calculation, [&](const std::string& id, int line) {
        int u = FindVar(id, LineWhere(line, "ci"), "ci");
        Visit(u);
        return reg_[u];
      });
    } else if (function_of_.count(v)) {
      reg = CompileFunction(doc_.functions[function_of_.at(v)]);
    } else {
      reg = builder_.Constant(*var.initial_value);
    }
    if (var.min_value > -kInf || var.max_value < kInf)
      reg = builder_.EmitClamp(reg, var.min_value, var.max_value);
    reg_[v] = reg;
    stack_.pop_back();
    state_[v] = kDone;
  }

  int CompileFunction(const DaveMlFunction& fn);
  DaveMlModel MakeModel();

  const DaveMlDocument& doc_;
  PlanBuilder builder_;
  std::map<std::string, int> var_index_;
  std::map<std::string, const DaveMlBreakpoints*> bp_index_;
  std::map<std::string, const DaveMlGriddedTable*> gt_index_;
  std::map<std::string, const DaveMlUngriddedTable*> ut_index_;
  std::map<int, int> function_of_;  // variable -> function computing it
  std::vector<int> reg_, state_, stack_, input_vars_, input_regs_, order_state_;
};

int DaveMlCompiler::CompileFunction(const DaveMlFunction& fn) {
  const std::string where = LineWhere(fn.line, "function name=\"" + fn.name + "\"");
  std::vector<int> inputs;
  for (const DaveMlIndependentRef& ref : fn.independents) {
    int u = FindVar(ref.var_id, LineWhere(ref.line, "independentVarRef"), "independentVarRef");
    Visit(u);
    inputs.push_back(reg_[u]);
  }
  const size_t dims = fn.independents.size();
  std::vector<std::vector<double>> breakpoints;
  PlanTable table;
  table.name = fn.name;
  if (!fn.gridded_table_id.empty()) {
    auto it = gt_index_.find(fn.gridded_table_id);
    if (it == gt_index_.end())
      throw InputError(
          where, "griddedTableRef gtID '" + fn.gridded_table_id + "' names no griddedTableDef",
          "Define the table or correct the gtID");
    const DaveMlGriddedTable& gt = *it->second;
    const std::string table_where = LineWhere(gt.line, "griddedTableDef gtID=\"" + gt.gt_id + "\"");
    if (gt.bp_ids.size() != dims)
      throw InputError(table_where,
                       "the table has " + std::to_string(gt.bp_ids.size()) +
                           " breakpoint sets but function '" + fn.name + "' has " +
                           std::to_string(dims) + " independent variables",
                       "Give one bpRef per independentVarRef, in the same order");
    size_t expected = 1;
    std::string shape;
    for (const std::string& id : gt.bp_ids) {
      auto bp = bp_index_.find(id);
      if (bp == bp_index_.end())
        throw InputError(table_where, "bpRef bpID '" + id + "' names no breakpointDef",
                         "Define the breakpoint set or correct the bpID");
      breakpoints.push_back(bp->second->values);
      expected *= bp->second->values.size();
      shape += (shape.empty() ? "" : " x ") + std::to_string(bp->second->values.size());
    }
    if (gt.data.size() != expected)
      throw InputError(table_where,
                       "dataTable holds " + std::to_string(gt.data.size()) +
                           " values but its breakpoints (" + shape + ") need " +
                           std::to_string(expected),
                       "Give one value per breakpoint combination, last breakpoint fastest");
    table.data = gt.data;
  } else {
    auto it = ut_index_.find(fn.ungridded_table_id);
    if (it == ut_index_.end())
      throw InputError(
          where,
          "ungriddedTableRef utID '" + fn.ungridded_table_id + "' names no ungriddedTableDef",
          "Define the table or correct the utID");
    const DaveMlUngriddedTable& ut = *it->second;
    const std::string table_where = LineWhere(ut.line, "ungriddedTableDef");
    if (dims != 1)
      throw InputError(
          table_where,
          "scattered (ungridded) tables of " + std::to_string(dims) + " inputs are not supported",
          "Resample the data onto a griddedTableDef (1-input ungridded tables work)");
    std::map<double, double> points;
    for (const std::vector<double>& p : ut.points) {
      if (p.size() != 2 || !points.emplace(p[0], p[1]).second)
        throw InputError(table_where,
                         "a dataPoint must hold one input and one output value, "
                         "with no input value repeated",
                         "Fix the dataPoints");
    }
    if (points.empty()) throw InputError(table_where, "has no dataPoint", "Add data points");
    breakpoints.emplace_back();
    for (auto [x, y] : points) breakpoints[0].push_back(x), table.data.push_back(y);
  }
  std::vector<PlanSearch> searches(dims);
  table.strides.assign(dims, 1);
  for (size_t d = dims; d-- > 0;)
    table.strides[d] =
        d + 1 == dims ? 1 : table.strides[d + 1] * static_cast<int>(breakpoints[d + 1].size());
  // A single-breakpoint dimension reads the same value at both corners.
  for (size_t d = 0; d < dims; ++d)
    if (breakpoints[d].size() == 1) table.strides[d] = 0;
  for (size_t d = 0; d < dims; ++d) {
    const DaveMlIndependentRef& ref = fn.independents[d];
    const bool continuous = ref.interpolation == Interpolation::kLinear ||
                            ref.interpolation == Interpolation::kCubicSpline;
    if (ref.interpolation == Interpolation::kCubicSpline && dims != 1)
      throw InputError(LineWhere(ref.line, "independentVarRef"),
                       "cubicSpline interpolation is supported on 1-D tables only",
                       "Use linear interpolation for multi-dimensional tables");
    searches[d].breakpoints = breakpoints[d];
    searches[d].input = inputs[d];
    searches[d].lo = ref.min;
    searches[d].hi = ref.max;
    searches[d].extrapolate_below = continuous && ref.extrapolate_below;
    searches[d].extrapolate_above = continuous && ref.extrapolate_above;
    table.interpolation.push_back(ref.interpolation);
  }
  if (dims == 1 && table.interpolation[0] == Interpolation::kCubicSpline)
    table.second_derivatives = NaturalSplineSecondDerivatives(breakpoints[0], table.data);
  return builder_.EmitTable(std::move(table), searches);
}

DaveMlModel DaveMlCompiler::MakeModel() {
  DaveMlModel m;
  std::vector<int> outputs;
  for (int v = 0; v < static_cast<int>(doc_.variables.size()); ++v)
    if (doc_.variables[v].is_output) outputs.push_back(v);
  if (outputs.empty())  // nothing marked: every computed variable is an output
    for (int v = 0; v < static_cast<int>(doc_.variables.size()); ++v)
      if (doc_.variables[v].calculation || function_of_.count(v)) outputs.push_back(v);
  auto signal = [&](int v) {
    const DaveMlVariable& var = doc_.variables[v];
    DaveMlSignal s;
    s.name = var.name.empty() ? var.var_id : var.name;
    s.var_id = var.var_id;
    s.units = var.units;
    s.si_unit = DaveMlSiUnit(var.units, VarWhere(v) + " units");
    s.to_si = DaveMlUnitToSi(var.units, VarWhere(v) + " units");
    return s;
  };
  m.plan_ = builder_.Finish();
  m.plan_.input_registers = input_regs_;
  for (int v : input_vars_) {
    m.inputs_.push_back(signal(v));
    const auto& initial = doc_.variables[v].initial_value;
    m.default_inputs_si_.push_back(initial ? m.inputs_.back().to_si.ToSi(*initial) : 0.0);
  }
  for (int v : outputs) {
    m.outputs_.push_back(signal(v));
    m.plan_.output_registers.push_back(reg_[v]);
  }
  m.plan_.variable_registers = reg_;
  for (const DaveMlVariable& var : doc_.variables) m.variable_ids_.push_back(var.var_id);
  m.static_shots_ = doc_.static_shots;
  m.source_ = doc_.source;
  m.title_ = doc_.title;
  return m;
}

DaveMlModel CompileDaveMl(const DaveMlDocument& doc) { return DaveMlCompiler(doc).Run(); }

}  // namespace aeroid
