// The incremental aerodynamic model (METHOD.md "Model"): per coefficient a sum
// of terms, each a constant, a 1-D natural cubic spline C^(n)(x) or a 2-D
// tensor spline C^(n,m)(x,y), optionally times a multiplier (multiplier.h).
// The parameters are the spline values at the knots, so each coefficient is
// linear in them. Coefficients are those of the paper: CL and CD along and
// normal to the stability x axis, CY on body y, Cl_stab and Cn_stab about the
// stability axes, Cm; and the body-axis ones of the textbook models (SIDPAC's
// CZ and Cm, FVSysID's CX CZ Cl Cn): CX, CZ along body x and z (forward,
// down), Cl, Cn about body x and z. A model may mix both (a term names its
// coefficient); increment_forces.h turns them into body axes and
// dimensional forces and moments.
//
// The structure is data (model_structure.h reads it from TOML); one global
// parameter vector holds every term's knot values in a contiguous slice
// (row-major for 2-D: index = i*m + j for knot i of the first input and j of
// the second), named like "CL.alpha_mach[2,3]".
//
//   IncrementModel model = LoadModelStructure("workflows/structures/f14_table5.toml");
//   IncrementEvaluation eval = model.MakeEvaluation();   // once per thread
//   model.FillDerivedVariables(&vars);
//   model.Evaluate(vars, theta, &eval);                   // per sample, no allocation
//   double cl = eval.value(Coefficient::kCL);
//
// Low-Mach regime: when the model has a mach_switch, at M <= mach_switch every
// term sees mach frozen at the switch value (so the total is continuous in
// Mach there), terms with regime "high" switch off and terms with regime
// "low" switch on. A low-only term is continuous across the switch only when
// its multiplier vanishes there (e.g. gear up); that is the user's choice.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "model/increment_variables.h"
#include "model/multiplier.h"
#include "model/natural_cubic_spline.h"

namespace aeroid {

enum class Coefficient : int { kCL, kCD, kCY, kClStab, kCm, kCnStab, kCX, kCZ, kCl, kCn };
inline constexpr int kCoefficientCount = 10;
// "CL", "CD", "CY", "Cl_stab", "Cm", "Cn_stab", "CX", "CZ", "Cl", "Cn".
std::string_view CoefficientName(Coefficient c);
std::optional<Coefficient> FindCoefficient(std::string_view name);

enum class Regime { kAll, kLow, kHigh };
std::string_view RegimeName(Regime r);  // "all", "low", "high"
std::optional<Regime> FindRegime(std::string_view name);

// One spline input of a term: the variable and its knots (SI, increasing).
struct SplineInput {
  IncrementVariable variable = IncrementVariable::kAlpha;
  std::vector<double> knots;
  Extrapolation extrapolation = Extrapolation::kClamp;
};

// A term as declared. `where` ("file:line") names it in error messages.
struct IncrementTermSpec {
  Coefficient coefficient = Coefficient::kCL;
  std::string name;                 // unique within its coefficient, [A-Za-z0-9_]
  std::vector<SplineInput> inputs;  // 0 (a constant), 1 or 2
  Multiplier multiplier;            // default: 1
  Regime regime = Regime::kAll;
  std::vector<double> initial;  // empty = all 0 (no increment), else one per parameter
  std::vector<bool> free;       // empty = all free, else one per parameter
  std::string description;
  std::string where;
};

struct IncrementModelSpec {
  std::string name;
  std::string description;
  ReferenceGeometry reference;
  std::optional<double> mach_switch;  // enables the low/high regimes
  std::vector<IncrementTermSpec> terms;
  std::string where;  // the file
};

// Per-sample output of IncrementModel::Evaluate; make it with MakeEvaluation.
struct IncrementEvaluation {
  // Increment coefficients, indexed by Coefficient (stability-axis ones and
  // body-axis ones; the body-axis sum is increment_forces.h's ToBodyAxes).
  std::array<double, kCoefficientCount> coefficient{};
  double value(Coefficient c) const { return coefficient[static_cast<int>(c)]; }
  // d coefficient / d variable (rows by Coefficient). Derived variables have
  // their own columns; ChainDerivedVariables moves them onto p, q, r, V.
  VariableJacobian<kCoefficientCount> d_coefficient_d_variable;
  // d coefficient(j) / d theta_j for each parameter j; each parameter belongs
  // to exactly one coefficient (IncrementModel::parameter_coefficient), so
  // this one vector is the whole parameter Jacobian. Zero for terms of the
  // inactive regime.
  std::vector<double> d_coefficient_d_parameter;
  bool low_regime = false;
  // Scratch: basis weights and slopes of every distinct spline input.
  std::vector<double> weights, slopes;
};

class IncrementModel {
 public:
  // Validates and plans the model; throws InputError naming the term's
  // `where` for bad knots, wrong counts, duplicate names, or a regime without
  // mach_switch.
  static IncrementModel Build(IncrementModelSpec spec);

  const IncrementModelSpec& spec() const { return spec_; }
  const ReferenceGeometry& reference() const { return spec_.reference; }
  int term_count() const { return static_cast<int>(spec_.terms.size()); }
  const IncrementTermSpec& term(int t) const { return spec_.terms[t]; }
  int term_first_parameter(int t) const { return plans_[t].first; }
  int term_parameter_count(int t) const { return plans_[t].count; }

  int parameter_count() const { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& parameter_names() const { return names_; }
  std::optional<int> FindParameter(std::string_view name) const;
  Coefficient parameter_coefficient(int j) const { return spec_.terms[term_of_[j]].coefficient; }
  int parameter_term(int j) const { return term_of_[j]; }
  // Parameters of one coefficient (counting only terms active in `regime`:
  // kAll counts every term, kHigh those of the high-Mach form, kLow those of
  // the low-Mach form).
  int ParameterCount(Coefficient c, Regime regime = Regime::kAll) const;
  // Whether some term reads `v`, as a spline input or a multiplier factor.
  bool UsesVariable(IncrementVariable v) const;

  // Current values (initially the spec's `initial`); the estimator passes
  // its own trial vectors to Evaluate and stores results here.
  const std::vector<double>& parameter_values() const { return values_; }
  void SetParameterValues(std::span<const double> values);

  // Free set (the parameters the estimator adjusts).
  const std::vector<bool>& free_mask() const { return free_; }
  std::vector<int> FreeParameters() const;
  void SetFree(int j, bool free);
  // Throws InputError if no parameter has that name.
  void SetFree(std::string_view name, bool free);
  // Exactly these parameters free, all others fixed.
  void SetFreeSet(std::span<const int> free_indices);

  void FillDerivedVariables(IncrementVariables* v) const {
    aeroid::FillDerivedVariables(spec_.reference, v);
  }

  IncrementEvaluation MakeEvaluation() const;
  // Coefficients and their derivatives at `v` (derived variables filled) for
  // parameters `theta` (parameter_count() values). No heap allocation.
  void Evaluate(const IncrementVariables& v, std::span<const double> theta,
                IncrementEvaluation* out) const;
  // The coefficients alone (out->coefficient and low_regime; the derivatives
  // are left as they were), bit for bit those of Evaluate: a filter run
  // without Jacobians (a trial point, a perturbed calibration, an
  // input-noise draw) needs no parameter gradients or variable Jacobian,
  // about half of Evaluate's arithmetic on a spline model.
  void EvaluateCoefficients(const IncrementVariables& v, std::span<const double> theta,
                            IncrementEvaluation* out) const;

 private:
  struct Basis {  // a distinct (variable, knots, extrapolation)
    IncrementVariable variable;
    Extrapolation extrapolation;
    NaturalCubicSpline spline;
    int offset;  // into IncrementEvaluation::weights
  };
  struct TermPlan {
    int first = 0, count = 0;
    int dims = 0;
    int basis[2] = {-1, -1};
    int size[2] = {1, 1};
  };
  // What Evaluate and EvaluateCoefficients share: `v` with Mach held at the
  // switch in the low regime (out->low_regime), and every basis's weights
  // and slopes at it in out's scratch. Returns the variables the terms use.
  IncrementVariables PrepareBases(const IncrementVariables& v_in, IncrementEvaluation* out) const;
  bool Active(Regime r, bool low) const;
  // A term that is one parameter times a constant or one variable to the
  // first power (the linear derivatives: CD0, CLalpha * alpha, ...), in the
  // compact form of Evaluate's short loop.
  struct ScalarTerm {
    int row = 0;  // Coefficient
    bool constant = true;
    IncrementVariable variable = IncrementVariable::kCount;  // unless constant
    double scale = 1.0;                                      // the multiplier's
    int parameter = 0;
  };

  IncrementModelSpec spec_;
  // Every term when each one is scalar and the model has one regime, else
  // empty (Evaluate then takes its general loop).
  std::vector<ScalarTerm> scalar_terms_;
  std::vector<Basis> bases_;
  std::vector<TermPlan> plans_;
  std::vector<std::string> names_;
  std::vector<int> term_of_;
  std::vector<double> values_;
  std::vector<bool> free_;
  int weight_count_ = 0;
};

}  // namespace aeroid
