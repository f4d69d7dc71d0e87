// Planning and evaluation of the incremental model (see increment_model.h).
// Build() deduplicates spline inputs into bases (a distinct variable, knot
// set and extrapolation), so a sample computes each basis once however many
// terms share it (the F-14 form has dozens of terms over a few bases).
#include "model/increment_model.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.h"

namespace aeroid {
namespace {
constexpr std::array<std::string_view, kCoefficientCount> kCoefficientNames = {
    "CL", "CD", "CY", "Cl_stab", "Cm", "Cn_stab", "CX", "CZ", "Cl", "Cn"};
}  // namespace

std::string_view CoefficientName(Coefficient c) { return kCoefficientNames[static_cast<int>(c)]; }

std::optional<Coefficient> FindCoefficient(std::string_view name) {
  for (int i = 0; i < kCoefficientCount; ++i)
    if (kCoefficientNames[i] == name) return static_cast<Coefficient>(i);
  return std::nullopt;
}

std::string_view RegimeName(Regime r) {
  return r == Regime::kAll ? "all" : r == Regime::kLow ? "low" : "high";
}

std::optional<Regime> FindRegime(std::string_view name) {
  if (name == "all") return Regime::kAll;
  if (name == "low") return Regime::kLow;
  if (name == "high") return Regime::kHigh;
  return std::nullopt;
}

IncrementModel IncrementModel::Build(IncrementModelSpec spec) {
  IncrementModel m;
  m.spec_ = std::move(spec);
  const auto& s = m.spec_;
  if (s.mach_switch && !(std::isfinite(*s.mach_switch) && *s.mach_switch > 0.0))
    throw InputError(s.where, "mach_switch must be a positive Mach number",
                     "Give e.g. mach_switch = 0.3, or leave it out for a single regime");
  std::set<std::string> seen;
  for (const auto& t : s.terms) {
    const std::string full = std::string(CoefficientName(t.coefficient)) + "." + t.name;
    const std::string where = t.where.empty() ? s.where : t.where;
    if (t.name.empty() || !std::all_of(t.name.begin(), t.name.end(), [](char c) {
          return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
        }))
      throw InputError(where, "term name '" + t.name + "' is empty or not [A-Za-z0-9_]",
                       "Name terms like alpha_mach or dr_qbar");
    if (!seen.insert(full).second)
      throw InputError(where, "duplicate term '" + full + "'",
                       "Give each term of a coefficient its own name");
    if (t.regime != Regime::kAll && !s.mach_switch)
      throw InputError(where,
                       "term '" + full + "' has regime '" + std::string(RegimeName(t.regime)) +
                           "' but the model has no mach_switch",
                       "Set [reference] mach_switch or use regime = \"all\"");
    if (t.inputs.size() > 2)
      throw InputError(where, "term '" + full + "' has more than two spline inputs",
                       "Use at most two inputs (a 2-D tensor spline)");
    TermPlan plan;
    plan.first = m.parameter_count();
    plan.dims = static_cast<int>(t.inputs.size());
    plan.count = 1;
    for (int d = 0; d < plan.dims; ++d) {
      const SplineInput& in = t.inputs[d];
      if (in.variable == IncrementVariable::kCount)
        throw InputError(where, "term '" + full + "' has an input without a variable",
                         "Name the input variable");
      if (in.knots.size() < 2)
        throw InputError(where,
                         "term '" + full + "': input '" +
                             std::string(VariableInfo(in.variable).name) +
                             "' has fewer than two knots",
                         "Give at least two knots (or make the term a constant)");
      for (size_t i = 0; i < in.knots.size(); ++i)
        if (!std::isfinite(in.knots[i]) || (i > 0 && !(in.knots[i] > in.knots[i - 1])))
          throw InputError(where,
                           "term '" + full + "': knots of input '" +
                               std::string(VariableInfo(in.variable).name) +
                               "' are not finite and strictly increasing",
                           "List the knots in increasing order without repeats");
      int b = 0;
      for (; b < static_cast<int>(m.bases_.size()); ++b)
        if (m.bases_[b].variable == in.variable && m.bases_[b].extrapolation == in.extrapolation &&
            m.bases_[b].spline.knots() == in.knots)
          break;
      if (b == static_cast<int>(m.bases_.size())) {
        m.bases_.push_back(
            {in.variable, in.extrapolation, NaturalCubicSpline(in.knots), m.weight_count_});
        m.weight_count_ += static_cast<int>(in.knots.size());
      }
      plan.basis[d] = b;
      plan.size[d] = static_cast<int>(in.knots.size());
      plan.count *= plan.size[d];
    }
    if (!t.initial.empty() && static_cast<int>(t.initial.size()) != plan.count)
      throw InputError(where,
                       "term '" + full + "' has " + std::to_string(t.initial.size()) +
                           " initial values but " + std::to_string(plan.count) + " parameters",
                       "Give one initial value per knot (row-major for 2-D), or none for zeros");
    if (!t.free.empty() && static_cast<int>(t.free.size()) != plan.count)
      throw InputError(where,
                       "term '" + full + "' has " + std::to_string(t.free.size()) +
                           " free flags but " + std::to_string(plan.count) + " parameters",
                       "Give one flag per parameter, or a single true/false");
    for (double v : t.initial)
      if (!std::isfinite(v))
        throw InputError(where, "term '" + full + "' has a non-finite initial value",
                         "Give finite numbers");
    for (int k = 0; k < plan.count; ++k) {
      std::string name = full;
      if (plan.dims == 1) name += "[" + std::to_string(k) + "]";
      if (plan.dims == 2)
        name +=
            "[" + std::to_string(k / plan.size[1]) + "," + std::to_string(k % plan.size[1]) + "]";
      m.names_.push_back(std::move(name));
      m.term_of_.push_back(static_cast<int>(m.plans_.size()));
      m.values_.push_back(t.initial.empty() ? 0.0 : t.initial[k]);
      m.free_.push_back(t.free.empty() ? true : bool(t.free[k]));
    }
    m.plans_.push_back(plan);
  }
  // Evaluate's short loop, when every term is a scalar one: per term the
  // general loop's operations on fewer loads (it was most of the
  // evaluation of the HFB-320 textbook model's eleven terms).
  bool scalar = !s.mach_switch && !s.terms.empty();
  for (size_t t = 0; t < s.terms.size() && scalar; ++t) {
    const Multiplier& mult = s.terms[t].multiplier;
    scalar = m.plans_[t].dims == 0 &&
             (mult.factor_count() == 0 || (mult.factor_count() == 1 && mult.factor(0).power == 1));
    if (!scalar) break;
    ScalarTerm st;
    st.row = static_cast<int>(s.terms[t].coefficient);
    st.constant = mult.factor_count() == 0;
    if (!st.constant) st.variable = mult.factor(0).variable;
    st.scale = mult.scale();
    st.parameter = m.plans_[t].first;
    m.scalar_terms_.push_back(st);
  }
  if (!scalar) m.scalar_terms_.clear();
  return m;
}

std::optional<int> IncrementModel::FindParameter(std::string_view name) const {
  for (int j = 0; j < parameter_count(); ++j)
    if (names_[j] == name) return j;
  return std::nullopt;
}

bool IncrementModel::Active(Regime r, bool low) const {
  return r == Regime::kAll || (r == Regime::kLow) == low;
}

bool IncrementModel::UsesVariable(IncrementVariable v) const {
  for (const IncrementTermSpec& term : spec_.terms) {
    for (const SplineInput& in : term.inputs)
      if (in.variable == v) return true;
    for (int f = 0; f < term.multiplier.factor_count(); ++f)
      if (term.multiplier.factor(f).variable == v) return true;
  }
  return false;
}

int IncrementModel::ParameterCount(Coefficient c, Regime regime) const {
  int n = 0;
  for (int t = 0; t < term_count(); ++t) {
    const auto& term = spec_.terms[t];
    if (term.coefficient != c) continue;
    if (regime == Regime::kAll || Active(term.regime, regime == Regime::kLow)) n += plans_[t].count;
  }
  return n;
}

void IncrementModel::SetParameterValues(std::span<const double> values) {
  AEROID_CHECK(static_cast<int>(values.size()) == parameter_count());
  values_.assign(values.begin(), values.end());
}

std::vector<int> IncrementModel::FreeParameters() const {
  std::vector<int> out;
  for (int j = 0; j < parameter_count(); ++j)
    if (free_[j]) out.push_back(j);
  return out;
}

void IncrementModel::SetFree(int j, bool free) {
  AEROID_CHECK(j >= 0 && j < parameter_count());
  free_[j] = free;
}

void IncrementModel::SetFree(std::string_view name, bool free) {
  auto j = FindParameter(name);
  if (!j)
    throw InputError(spec_.where, "no parameter named '" + std::string(name) + "'",
                     "Parameter names look like CL.alpha_mach[2,3], Cm.q_hat[1] or CD.beta_beta");
  free_[*j] = free;
}

void IncrementModel::SetFreeSet(std::span<const int> free_indices) {
  std::fill(free_.begin(), free_.end(), false);
  for (int j : free_indices) SetFree(j, true);
}

IncrementEvaluation IncrementModel::MakeEvaluation() const {
  IncrementEvaluation e;
  e.d_coefficient_d_variable.setZero();
  e.d_coefficient_d_parameter.assign(parameter_count(), 0.0);
  e.weights.assign(weight_count_, 0.0);
  e.slopes.assign(weight_count_, 0.0);
  return e;
}

IncrementVariables IncrementModel::PrepareBases(const IncrementVariables& v_in,
                                                IncrementEvaluation* out) const {
  IncrementVariables v = v_in;
  out->low_regime = spec_.mach_switch && v[IncrementVariable::kMach] <= *spec_.mach_switch;
  if (out->low_regime) v[IncrementVariable::kMach] = *spec_.mach_switch;
  for (const Basis& b : bases_)
    b.spline.Weights(v[b.variable], b.extrapolation, &out->weights[b.offset],
                     &out->slopes[b.offset]);
  return v;
}

void IncrementModel::Evaluate(const IncrementVariables& v_in, std::span<const double> theta,
                              IncrementEvaluation* out) const {
  AEROID_CHECK(static_cast<int>(theta.size()) == parameter_count());
  AEROID_CHECK(static_cast<int>(out->d_coefficient_d_parameter.size()) == parameter_count() &&
               static_cast<int>(out->weights.size()) == weight_count_);
  if (!scalar_terms_.empty()) {
    // The general loop below on scalar terms, operation for operation: the
    // multiplier scale * x (or scale), its derivative scale, the gradient m,
    // the coefficient c m and the variable's entry c scale.
    out->low_regime = false;
    out->coefficient.fill(0.0);
    out->d_coefficient_d_variable.setZero();
    double* grad = out->d_coefficient_d_parameter.data();
    for (const ScalarTerm& st : scalar_terms_) {
      const double c = theta[st.parameter];
      const double m = st.constant ? st.scale : st.scale * v_in[st.variable];
      grad[st.parameter] = m;
      out->coefficient[st.row] += c * m;
      if (!st.constant)
        out->d_coefficient_d_variable(st.row, static_cast<int>(st.variable)) += c * st.scale;
    }
    return;
  }
  const IncrementVariables v = PrepareBases(v_in, out);
  const bool low = out->low_regime;
  out->coefficient.fill(0.0);
  out->d_coefficient_d_variable.setZero();
  double* grad = out->d_coefficient_d_parameter.data();
  std::array<double, Multiplier::kMaxFactors> dm;
  for (int t = 0; t < term_count(); ++t) {
    const IncrementTermSpec& term = spec_.terms[t];
    const TermPlan& p = plans_[t];
    if (!Active(term.regime, low)) {
      std::fill(grad + p.first, grad + p.first + p.count, 0.0);
      continue;
    }
    const double m = term.multiplier.Evaluate(v, &dm);
    const double* c = theta.data() + p.first;
    double s = 0.0, sx = 0.0, sy = 0.0;
    if (p.dims == 0) {
      s = c[0];
      grad[p.first] = m;
    } else if (p.dims == 1) {
      const double* w = &out->weights[bases_[p.basis[0]].offset];
      const double* dw = &out->slopes[bases_[p.basis[0]].offset];
      for (int i = 0; i < p.size[0]; ++i) {
        s += w[i] * c[i];
        sx += dw[i] * c[i];
        grad[p.first + i] = w[i] * m;
      }
    } else {
      const double* wx = &out->weights[bases_[p.basis[0]].offset];
      const double* dwx = &out->slopes[bases_[p.basis[0]].offset];
      const double* wy = &out->weights[bases_[p.basis[1]].offset];
      const double* dwy = &out->slopes[bases_[p.basis[1]].offset];
      const int ny = p.size[1];
      for (int i = 0; i < p.size[0]; ++i) {
        double row = 0.0, row_dy = 0.0;  // sum_j wy_j c_ij, sum_j dwy_j c_ij
        for (int j = 0; j < ny; ++j) {
          row += wy[j] * c[i * ny + j];
          row_dy += dwy[j] * c[i * ny + j];
          grad[p.first + i * ny + j] = wx[i] * wy[j] * m;
        }
        s += wx[i] * row;
        sx += dwx[i] * row;
        sy += wx[i] * row_dy;
      }
    }
    const int row = static_cast<int>(term.coefficient);
    out->coefficient[row] += s * m;
    auto jac = out->d_coefficient_d_variable.row(row);
    if (p.dims >= 1) jac[static_cast<int>(bases_[p.basis[0]].variable)] += sx * m;
    if (p.dims == 2) jac[static_cast<int>(bases_[p.basis[1]].variable)] += sy * m;
    for (int f = 0; f < term.multiplier.factor_count(); ++f)
      jac[static_cast<int>(term.multiplier.factor(f).variable)] += s * dm[f];
  }
  // Below the switch the model does not depend on the true Mach number.
  if (low) out->d_coefficient_d_variable.col(static_cast<int>(IncrementVariable::kMach)).setZero();
}

void IncrementModel::EvaluateCoefficients(const IncrementVariables& v_in,
                                          std::span<const double> theta,
                                          IncrementEvaluation* out) const {
  AEROID_CHECK(static_cast<int>(theta.size()) == parameter_count());
  AEROID_CHECK(static_cast<int>(out->weights.size()) == weight_count_);
  // The same weights (their slopes are needed for linear extrapolation) and
  // the same sums in the same order as Evaluate.
  const IncrementVariables v = PrepareBases(v_in, out);
  const bool low = out->low_regime;
  out->coefficient.fill(0.0);
  for (int t = 0; t < term_count(); ++t) {
    const IncrementTermSpec& term = spec_.terms[t];
    const TermPlan& p = plans_[t];
    if (!Active(term.regime, low)) continue;
    const double m = term.multiplier.Evaluate(v, nullptr);
    const double* c = theta.data() + p.first;
    double s = 0.0;
    if (p.dims == 0) {
      s = c[0];
    } else if (p.dims == 1) {
      const double* w = &out->weights[bases_[p.basis[0]].offset];
      for (int i = 0; i < p.size[0]; ++i) s += w[i] * c[i];
    } else {
      const double* wx = &out->weights[bases_[p.basis[0]].offset];
      const double* wy = &out->weights[bases_[p.basis[1]].offset];
      const int ny = p.size[1];
      for (int i = 0; i < p.size[0]; ++i) {
        double row = 0.0;
        for (int j = 0; j < ny; ++j) row += wy[j] * c[i * ny + j];
        s += wx[i] * row;
      }
    }
    out->coefficient[static_cast<int>(term.coefficient)] += s * m;
  }
}

}  // namespace aeroid
