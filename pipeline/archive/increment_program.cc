// Writing an IncrementModel out as an export Program (see increment_program.h).
// Step names: the inputs are the variables' own names (alpha, qbar, ...);
// s<b>_* are the steps of spline basis b (clamped input, interval fractions,
// weights), t<n>_* the terms, sum_<coefficient> the sums per coefficient and
// inc_CX ... inc_Cn the body-axis outputs. Steps nothing reads are left out.
#include "archive/increment_program.h"

#include <string>

#include "core/error.h"
#include "model/increment_forces.h"

namespace aeroid {
namespace {

using V = IncrementVariable;

bool IsDerived(V v) { return VariableInfo(v).derived; }

std::string Name(V v) { return std::string(VariableInfo(v).name); }

class Builder {
 public:
  Builder(const IncrementModel& model, std::span<const double> values)
      : model_(model), values_(values) {}

  IncrementProgram Build() {
    IncrementProgram out;
    out.variables = IncrementInputVariables(model_);
    for (V v : out.variables)
      program_.inputs.push_back({Name(v), DaveMlVariableUnits(v), StandardVariableName(v),
                                 std::string(VariableInfo(v).description)});
    const ReferenceGeometry& g = model_.reference();
    Step("cos_alpha", Cos(Var("alpha")), "nd", "cos(alpha)");
    Step("sin_alpha", Sin(Var("alpha")), "nd", "sin(alpha)");
    if (const auto sw = model_.spec().mach_switch) {
      Step("low_regime", Select(Less(Num(*sw), Var("mach")), Num(0.0), Num(1.0)), "nd",
           "1 at or below mach_switch " + ExactDecimal(*sw) + " (the low-Mach form), else 0");
      Step("mach_model", Select(Var("low_regime"), Num(*sw), Var("mach")), "nd",
           "Mach number the terms see: frozen at mach_switch in the low regime");
    }
    if (Uses(V::kPHat)) Step("p_hat", RateHat(Var("p"), g.span), "nd", "p b / (2 V)");
    if (Uses(V::kQHat)) Step("q_hat", RateHat(Var("q"), g.chord), "nd", "q cbar / (2 V)");
    if (Uses(V::kRHat)) Step("r_hat", RateHat(Var("r"), g.span), "nd", "r b / (2 V)");
    if (Uses(V::kVRatio))
      Step("v_ratio",
           g.reference_speed > 0.0 ? Div(Var("airspeed"), Num(g.reference_speed)) : Num(0.0), "nd",
           "V / V0");
    if (Uses(V::kPStabHat))
      Step("p_stab_hat",
           RateHat(Add({Mul({Var("p"), Var("cos_alpha")}), Mul({Var("r"), Var("sin_alpha")})}),
                   g.span),
           "nd", "stability-axis roll rate p' = (p cos(alpha) + r sin(alpha)) b / (2 V)");
    if (Uses(V::kRStabHat))
      Step("r_stab_hat",
           RateHat(Sub(Mul({Var("r"), Var("cos_alpha")}), Mul({Var("p"), Var("sin_alpha")})),
                   g.span),
           "nd", "stability-axis yaw rate r' = (r cos(alpha) - p sin(alpha)) b / (2 V)");
    std::vector<std::vector<std::string>> by_coefficient(kCoefficientCount);
    for (int t = 0; t < model_.term_count(); ++t)
      by_coefficient[static_cast<int>(model_.term(t).coefficient)].push_back(Term(t));
    std::vector<bool> present(kCoefficientCount, false);
    for (int c = 0; c < kCoefficientCount; ++c) {
      if (by_coefficient[c].empty()) continue;
      std::vector<ProgramExpr> terms;
      for (const std::string& t : by_coefficient[c]) terms.push_back(Var(t));
      Step(CoefficientStep(c), Add(std::move(terms)), "nd",
           "increment " + std::string(CoefficientName(static_cast<Coefficient>(c))));
      present[c] = true;
    }
    auto coef = [&](Coefficient c, const char* axis_factor) -> std::optional<ProgramExpr> {
      if (!present[static_cast<int>(c)]) return std::nullopt;
      ProgramExpr v = Var(CoefficientStep(static_cast<int>(c)));
      if (!axis_factor) return v;
      return Mul({Var(axis_factor), v});
    };
    using C = Coefficient;
    // Body axes (increment_forces.h): CX = CL sin - CD cos + CX_body, ...
    BodyOutput("inc_CX", "CX", {coef(C::kCL, "sin_alpha"), coef(C::kCX, nullptr)},
               {coef(C::kCD, "cos_alpha")});
    BodyOutput("inc_CY", "CY", {coef(C::kCY, nullptr)}, {});
    BodyOutput("inc_CZ", "CZ", {coef(C::kCZ, nullptr)},
               {coef(C::kCL, "cos_alpha"), coef(C::kCD, "sin_alpha")});
    BodyOutput("inc_Cl", "Cl", {coef(C::kClStab, "cos_alpha"), coef(C::kCl, nullptr)},
               {coef(C::kCnStab, "sin_alpha")});
    BodyOutput("inc_Cm", "Cm", {coef(C::kCm, nullptr)}, {});
    BodyOutput(
        "inc_Cn", "Cn",
        {coef(C::kClStab, "sin_alpha"), coef(C::kCnStab, "cos_alpha"), coef(C::kCn, nullptr)}, {});
    program_.output_standard_names = {
        "aeroBodyForceCoefficientIncrement_X",      "aeroBodyForceCoefficientIncrement_Y",
        "aeroBodyForceCoefficientIncrement_Z",      "aeroBodyMomentCoefficientIncrement_Roll",
        "aeroBodyMomentCoefficientIncrement_Pitch", "aeroBodyMomentCoefficientIncrement_Yaw"};
    out.program = std::move(program_);
    return out;
  }

 private:
  static std::string CoefficientStep(int c) {
    return "sum_" + std::string(CoefficientName(static_cast<Coefficient>(c)));
  }

  bool Uses(V derived) const { return model_.UsesVariable(derived); }

  // The name a term reads a variable by: mach is the frozen one under a switch.
  std::string Ref(V v) const {
    if (v == V::kMach && model_.spec().mach_switch) return "mach_model";
    return Name(v);
  }

  static ProgramExpr RateHat(ProgramExpr rate, double length) {
    // As FillDerivedVariables: rate * length / (2 V).
    return Div(Mul({std::move(rate), Num(length)}), Mul({Num(2.0), Var("airspeed")}));
  }

  void Step(const std::string& name, ProgramExpr e, const std::string& units,
            const std::string& description) {
    AEROID_CHECK(IsProgramIdentifier(name));
    program_.steps.push_back({name, std::move(e), units, description});
  }

  void BodyOutput(const std::string& name, const char* axis,
                  std::vector<std::optional<ProgramExpr>> plus,
                  std::vector<std::optional<ProgramExpr>> minus) {
    std::vector<ProgramExpr> p, m;
    for (auto& e : plus)
      if (e) p.push_back(std::move(*e));
    for (auto& e : minus)
      if (e) m.push_back(std::move(*e));
    ProgramExpr value = m.empty() ? Add(std::move(p)) : Sub(Add(std::move(p)), Add(std::move(m)));
    Step(name, std::move(value), "nd",
         std::string("body-axis increment ") + axis + " (added to the baseline's)");
    program_.outputs.push_back(name);
  }

  // The basis weights of one spline input; returns the weights' step names.
  // Bases are shared by terms as in IncrementModel (same variable, knots,
  // extrapolation).
  std::vector<std::string> Basis(const SplineInput& in) {
    for (size_t b = 0; b < bases_.size(); ++b)
      if (bases_[b].variable == in.variable && bases_[b].knots == in.knots &&
          bases_[b].extrapolation == in.extrapolation)
        return basis_weights_[b];
    const std::string s = "s" + std::to_string(bases_.size()) + "_";
    const NaturalCubicSpline spline(in.knots);
    const std::vector<double>& x = in.knots;
    const int n = spline.size();
    const std::string var = Ref(in.variable);
    const std::string what = Name(in.variable) + " spline " + std::to_string(bases_.size());
    Step(s + "x", Max(Num(x.front()), Min(Num(x.back()), Var(var))),
         DaveMlVariableUnits(in.variable), what + ": input clamped to the knots");
    for (int k = 0; k + 1 < n; ++k) {
      const double h = x[k + 1] - x[k];
      const std::string kk = std::to_string(k);
      Step(s + "t" + kk, Div(Sub(Var(s + "x"), Num(x[k])), Num(h)), "nd",
           what + ": fraction of interval " + kk);
      Step(s + "u" + kk, Sub(Num(1.0), Var(s + "t" + kk)), "nd", "1 - " + s + "t" + kk);
      auto cubic = [&](const std::string& f) {  // (f^3 - f) h^2 / 6
        return Div(Mul({Sub(Mul({Var(f), Var(f), Var(f)}), Var(f)), Num(h), Num(h)}), Num(6.0));
      };
      Step(s + "a" + kk, cubic(s + "u" + kk), "nd", what + ": curvature weight of knot " + kk);
      Step(s + "b" + kk, cubic(s + "t" + kk), "nd",
           what + ": curvature weight of knot " + std::to_string(k + 1));
    }
    // Slopes at the ends, for linear extrapolation.
    std::vector<double> w(n), slope_lo(n), slope_hi(n);
    spline.Weights(x.front(), Extrapolation::kLinear, w.data(), slope_lo.data());
    spline.Weights(x.back(), Extrapolation::kLinear, w.data(), slope_hi.data());
    std::vector<std::string> names;
    for (int i = 0; i < n; ++i) {
      auto interval = [&](int k) {
        std::vector<ProgramExpr> parts;
        const std::string kk = std::to_string(k);
        if (spline.SecondDerivativeMap(k, i) != 0.0)
          parts.push_back(Mul({Var(s + "a" + kk), Num(spline.SecondDerivativeMap(k, i))}));
        if (spline.SecondDerivativeMap(k + 1, i) != 0.0)
          parts.push_back(Mul({Var(s + "b" + kk), Num(spline.SecondDerivativeMap(k + 1, i))}));
        if (i == k) parts.push_back(Var(s + "u" + kk));
        if (i == k + 1) parts.push_back(Var(s + "t" + kk));
        return Add(std::move(parts));
      };
      ProgramExpr weight = interval(n - 2);
      for (int k = n - 3; k >= 0; --k)
        weight = Select(Less(Var(s + "x"), Num(x[k + 1])), interval(k), std::move(weight));
      if (in.extrapolation == Extrapolation::kLinear && (slope_lo[i] != 0.0 || slope_hi[i] != 0.0))
        weight =
            Add({std::move(weight),
                 Select(Less(Var(var), Num(x.front())),
                        Mul({Num(slope_lo[i]), Sub(Var(var), Num(x.front()))}),
                        Select(Less(Num(x.back()), Var(var)),
                               Mul({Num(slope_hi[i]), Sub(Var(var), Num(x.back()))}), Num(0.0)))});
      const std::string name = s + "w" + std::to_string(i);
      Step(name, std::move(weight), "nd",
           what + ": natural-spline weight of knot " + std::to_string(i) + " (" +
               ExactDecimal(x[i]) + ")");
      names.push_back(name);
    }
    bases_.push_back(in);
    basis_weights_.push_back(names);
    return names;
  }

  // One term's step; returns its name.
  std::string Term(int t) {
    const IncrementTermSpec& term = model_.term(t);
    const int first = model_.term_first_parameter(t);
    const std::string name = "t" + std::to_string(t) + "_" +
                             std::string(CoefficientName(term.coefficient)) + "_" + term.name;
    ProgramExpr sum;
    if (term.inputs.empty()) {
      sum = Num(values_[first]);
    } else if (term.inputs.size() == 1) {
      const std::vector<std::string> w = Basis(term.inputs[0]);
      std::vector<ProgramExpr> parts;
      for (size_t i = 0; i < w.size(); ++i)
        if (values_[first + i] != 0.0) parts.push_back(Mul({Var(w[i]), Num(values_[first + i])}));
      sum = Add(std::move(parts));
    } else {
      const std::vector<std::string> wx = Basis(term.inputs[0]);
      const std::vector<std::string> wy = Basis(term.inputs[1]);
      std::vector<ProgramExpr> rows;
      for (size_t i = 0; i < wx.size(); ++i) {
        std::vector<ProgramExpr> row;
        for (size_t j = 0; j < wy.size(); ++j) {
          const double c = values_[first + i * wy.size() + j];
          if (c != 0.0) row.push_back(Mul({Var(wy[j]), Num(c)}));
        }
        if (!row.empty()) rows.push_back(Mul({Var(wx[i]), Add(std::move(row))}));
      }
      sum = Add(std::move(rows));
    }
    const Multiplier& m = term.multiplier;
    ProgramExpr value = std::move(sum);
    if (!m.is_one()) {
      std::vector<ProgramExpr> factors = {Num(m.scale())};
      for (int f = 0; f < m.factor_count(); ++f) {
        const MultiplierFactor& factor = m.factor(f);
        const std::string v = Ref(factor.variable);
        if (factor.power == 1)
          factors.push_back(Var(v));
        else if (factor.power == 2)
          factors.push_back(Mul({Var(v), Var(v)}));
        else
          factors.push_back(Pow(Var(v), factor.power));
      }
      value = Mul({std::move(value), Mul(std::move(factors))});
    }
    if (term.regime == Regime::kLow) value = Select(Var("low_regime"), std::move(value), Num(0.0));
    if (term.regime == Regime::kHigh) value = Select(Var("low_regime"), Num(0.0), std::move(value));
    std::string description = std::string(CoefficientName(term.coefficient)) + "." + term.name;
    if (!m.is_one()) description += " times " + m.text();
    if (term.regime != Regime::kAll)
      description += " (" + std::string(RegimeName(term.regime)) + "-Mach regime only)";
    if (!term.description.empty()) description += ": " + term.description;
    Step(name, std::move(value), "nd", description);
    return name;
  }

  const IncrementModel& model_;
  std::span<const double> values_;
  Program program_;
  std::vector<SplineInput> bases_;
  std::vector<std::vector<std::string>> basis_weights_;
};

}  // namespace

std::vector<IncrementVariable> IncrementInputVariables(const IncrementModel& model) {
  std::vector<bool> used(kIncrementVariableCount, false);
  auto mark = [&](V v) {
    if (!IsDerived(v)) {
      used[static_cast<int>(v)] = true;
      return;
    }
    used[static_cast<int>(V::kAirspeed)] = true;
    if (v == V::kPHat || v == V::kPStabHat || v == V::kRStabHat)
      used[static_cast<int>(V::kP)] = true;
    if (v == V::kQHat) used[static_cast<int>(V::kQ)] = true;
    if (v == V::kRHat || v == V::kPStabHat || v == V::kRStabHat)
      used[static_cast<int>(V::kR)] = true;
  };
  for (int t = 0; t < model.term_count(); ++t) {
    const IncrementTermSpec& term = model.term(t);
    for (const SplineInput& in : term.inputs) mark(in.variable);
    for (int f = 0; f < term.multiplier.factor_count(); ++f)
      mark(term.multiplier.factor(f).variable);
  }
  // As the aircraft binding (estimation/increment_binding.cc): alpha for the
  // axis rotation, the airspeed always, mach under a switch.
  used[static_cast<int>(V::kAlpha)] = true;
  used[static_cast<int>(V::kAirspeed)] = true;
  if (model.spec().mach_switch) used[static_cast<int>(V::kMach)] = true;
  std::vector<V> out;
  for (int i = 0; i < kIncrementVariableCount; ++i)
    if (used[i]) out.push_back(static_cast<V>(i));
  return out;
}

IncrementProgram BuildIncrementProgram(const IncrementModel& model,
                                       std::span<const double> values) {
  AEROID_CHECK(static_cast<int>(values.size()) == model.parameter_count());
  IncrementProgram p = Builder(model, values).Build();
  PruneUnusedSteps(&p.program);
  return p;
}

std::array<double, 6> EvaluateIncrementBody(const IncrementModel& model,
                                            std::span<const double> values,
                                            const std::vector<IncrementVariable>& variables,
                                            const std::vector<double>& inputs) {
  AEROID_CHECK(variables.size() == inputs.size());
  IncrementVariables v;
  for (size_t i = 0; i < variables.size(); ++i) v[variables[i]] = inputs[i];
  model.FillDerivedVariables(&v);
  IncrementEvaluation eval = model.MakeEvaluation();
  model.Evaluate(v, values, &eval);
  const BodyIncrement body = ToBodyAxes(eval, v);
  std::array<double, 6> out;
  for (int i = 0; i < 6; ++i) out[i] = body.coefficient[i];
  return out;
}

const char* StandardVariableName(IncrementVariable v) {
  switch (v) {
    case V::kAlpha:
      return "angleOfAttack";
    case V::kBeta:
      return "angleOfSideslip";
    case V::kMach:
      return "mach";
    case V::kQbar:
      return "dynamicPressure";
    case V::kAirspeed:
      return "trueAirspeed";
    case V::kP:
      return "bodyAngularRate_Roll";
    case V::kQ:
      return "bodyAngularRate_Pitch";
    case V::kR:
      return "bodyAngularRate_Yaw";
    case V::kDeltaE:
      return "elevatorDeflection";
    case V::kDeltaA:
      return "aileronDeflection";
    case V::kDeltaR:
      return "rudderDeflection";
    case V::kDeltaF:
      return "trailingEdgeFlapDeflection";
    case V::kDeltaLef:
      return "leadingEdgeFlapDeflection";
    case V::kDeltaSb:
      return "speedBrakeDeflection";
    case V::kDeltaSp:
      return "spoilerDeflection";
    case V::kDeltaSweep:
      return "wingSweepChange";
    case V::kGear:
      return "landingGearPosition";
    default:
      break;
  }
  AEROID_CHECK_MSG(false, "derived variables are no program inputs");
  return "";
}

const char* DaveMlVariableUnits(IncrementVariable v) {
  const std::string_view unit = VariableInfo(v).unit;
  if (unit == "rad") return "rad";
  if (unit == "rad/s") return "rad_s";
  if (unit == "m/s") return "m_s";
  if (unit == "Pa") return "Pa";
  return "nd";
}

}  // namespace aeroid
