// IncrementAtPoint (increment_point.h): the variables of a flight condition,
// one evaluation, the rotation to body axes (increment_forces.h) and the
// chain rule of the derived rates back onto p, q, r, alpha and airspeed
// (increment_variables.h), over the few variables and coefficients the
// model uses: the general ToBodyAxes and ChainDerivedVariables pass over
// all 23 variable columns and 10 coefficient rows, and were a fifth of the
// filter's time. The tests hold this to the bound increment's Jacobian.
#include "estimation/increment_point.h"

#include <cmath>

#include "core/error.h"

namespace aeroid {
namespace {
using V = IncrementVariable;
// The primary increment variables the flight condition carries.
constexpr std::pair<V, FlightVariable> kFlightVariables[] = {
    {V::kAlpha, FlightVariable::kAlpha},
    {V::kBeta, FlightVariable::kBeta},
    {V::kMach, FlightVariable::kMach},
    {V::kQbar, FlightVariable::kQbar},
    {V::kAirspeed, FlightVariable::kAirspeed},
    {V::kP, FlightVariable::kP},
    {V::kQ, FlightVariable::kQ},
    {V::kR, FlightVariable::kR}};
}  // namespace

IncrementAtPoint::IncrementAtPoint(const Aircraft& aircraft, const IncrementModel& model,
                                   std::span<const double> theta)
    : model_(model), theta_(theta), eval_(model.MakeEvaluation()) {
  AEROID_CHECK(static_cast<int>(theta.size()) == model.parameter_count());
  for (const IncrementVariableInfo& info : IncrementVariableTable()) {
    if (info.derived || static_cast<int>(info.id) <= static_cast<int>(V::kR)) continue;
    const int i = aircraft.InputIndex(info.name);
    if (i >= 0) controls_.emplace_back(info.id, i);
  }
  std::vector<bool> var_used(kIncrementVariableCount, false), coef_used(kCoefficientCount, false);
  for (int t = 0; t < model.term_count(); ++t) {
    const IncrementTermSpec& term = model.term(t);
    coef_used[static_cast<int>(term.coefficient)] = true;
    for (const SplineInput& in : term.inputs) var_used[static_cast<int>(in.variable)] = true;
    for (int f = 0; f < term.multiplier.factor_count(); ++f)
      var_used[static_cast<int>(term.multiplier.factor(f).variable)] = true;
  }
  for (int i = 0; i < kIncrementVariableCount; ++i)
    if (var_used[i]) used_variables_.push_back(static_cast<IncrementVariable>(i));
  for (int k = 0; k < kCoefficientCount; ++k)
    if (coef_used[k]) used_coefficients_.push_back(k);
  // The columns Evaluate's switch below adds to, variable by variable.
  using F = FlightVariable;
  flight_columns_ = FlightColumn(F::kAlpha);  // the rotation's turn
  for (IncrementVariable iv : used_variables_) {
    for (const auto& [primary, fv] : kFlightVariables)
      if (iv == primary) flight_columns_ |= FlightColumn(fv);
    if (iv == V::kPHat) flight_columns_ |= FlightColumn(F::kP) | FlightColumn(F::kAirspeed);
    if (iv == V::kQHat) flight_columns_ |= FlightColumn(F::kQ) | FlightColumn(F::kAirspeed);
    if (iv == V::kRHat) flight_columns_ |= FlightColumn(F::kR) | FlightColumn(F::kAirspeed);
    if (iv == V::kVRatio) flight_columns_ |= FlightColumn(F::kAirspeed);
    if (iv == V::kPStabHat || iv == V::kRStabHat)
      flight_columns_ |= FlightColumn(F::kP) | FlightColumn(F::kR) | FlightColumn(F::kAlpha) |
                         FlightColumn(F::kAirspeed);
  }
}

void IncrementAtPoint::Evaluate(const FlightCondition<double>& fc, const InputVector& u,
                                Eigen::Matrix<double, 6, 1>* coefficients,
                                Eigen::Matrix<double, 6, kFlightVariableCount>* d_flight) {
  IncrementVariables v;
  for (const auto& [iv, fv] : kFlightVariables) v[iv] = fc[fv];
  for (const auto& [iv, input] : controls_) v[iv] = u[input];
  const double alpha = v[V::kAlpha];
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  FillDerivedVariables(model_.reference(), ca, sa, &v);
  model_.Evaluate(v, theta_, &eval_);
  rotation_ = BodyFromCoefficients(ca, sa);
  const Eigen::Map<const Eigen::Matrix<double, kCoefficientCount, 1>> c(eval_.coefficient.data());
  *coefficients = rotation_ * c;

  // d body / d variable, one used variable at a time, taken to the flight
  // variables: primary ones directly, derived ones by the chain rule.
  d_flight->setZero();
  auto col = [&](FlightVariable f) { return d_flight->col(static_cast<int>(f)); };
  const ReferenceGeometry& g = model_.reference();
  const double speed = v[V::kAirspeed], inv2v = 1.0 / (2.0 * speed);
  const double inv2v2 = 1.0 / (2.0 * speed * speed);
  const double ps = v[V::kP] * ca + v[V::kR] * sa, rs = v[V::kR] * ca - v[V::kP] * sa;
  for (IncrementVariable iv : used_variables_) {
    Eigen::Matrix<double, 6, 1> d = Eigen::Matrix<double, 6, 1>::Zero();
    for (int k : used_coefficients_) {
      const double dk = eval_.d_coefficient_d_variable(k, static_cast<int>(iv));
      if (dk != 0.0) d += dk * rotation_.col(k);
    }
    switch (iv) {
      case V::kAlpha:
        col(FlightVariable::kAlpha) += d;
        break;
      case V::kBeta:
        col(FlightVariable::kBeta) += d;
        break;
      case V::kMach:
        col(FlightVariable::kMach) += d;
        break;
      case V::kQbar:
        col(FlightVariable::kQbar) += d;
        break;
      case V::kAirspeed:
        col(FlightVariable::kAirspeed) += d;
        break;
      case V::kP:
        col(FlightVariable::kP) += d;
        break;
      case V::kQ:
        col(FlightVariable::kQ) += d;
        break;
      case V::kR:
        col(FlightVariable::kR) += d;
        break;
      case V::kPHat:
        col(FlightVariable::kP) += d * (g.span * inv2v);
        col(FlightVariable::kAirspeed) -= d * (v[V::kP] * g.span * inv2v2);
        break;
      case V::kQHat:
        col(FlightVariable::kQ) += d * (g.chord * inv2v);
        col(FlightVariable::kAirspeed) -= d * (v[V::kQ] * g.chord * inv2v2);
        break;
      case V::kRHat:
        col(FlightVariable::kR) += d * (g.span * inv2v);
        col(FlightVariable::kAirspeed) -= d * (v[V::kR] * g.span * inv2v2);
        break;
      case V::kVRatio:
        if (g.reference_speed > 0.0) col(FlightVariable::kAirspeed) += d / g.reference_speed;
        break;
      case V::kPStabHat:  // (p ca + r sa) b / (2 V); d/d alpha = r_s b / (2 V)
        col(FlightVariable::kP) += d * (ca * g.span * inv2v);
        col(FlightVariable::kR) += d * (sa * g.span * inv2v);
        col(FlightVariable::kAlpha) += d * (rs * g.span * inv2v);
        col(FlightVariable::kAirspeed) -= d * (ps * g.span * inv2v2);
        break;
      case V::kRStabHat:  // (r ca - p sa) b / (2 V); d/d alpha = -p_s b / (2 V)
        col(FlightVariable::kP) -= d * (sa * g.span * inv2v);
        col(FlightVariable::kR) += d * (ca * g.span * inv2v);
        col(FlightVariable::kAlpha) -= d * (ps * g.span * inv2v);
        col(FlightVariable::kAirspeed) -= d * (rs * g.span * inv2v2);
        break;
      default:
        break;  // controls: inputs, not states
    }
  }
  // The rotation's own alpha dependence (d/d alpha of increment_forces.h's
  // T(alpha)); the body-axis coefficients do not turn.
  const auto cf = [&](Coefficient k) { return c[static_cast<int>(k)]; };
  Eigen::Matrix<double, 6, 1> turn;
  turn << ca * cf(Coefficient::kCL) + sa * cf(Coefficient::kCD), 0.0,
      sa * cf(Coefficient::kCL) - ca * cf(Coefficient::kCD), 0.0, 0.0, 0.0;
  turn[3] = -sa * cf(Coefficient::kClStab) - ca * cf(Coefficient::kCnStab);
  turn[5] = ca * cf(Coefficient::kClStab) - sa * cf(Coefficient::kCnStab);
  col(FlightVariable::kAlpha) += turn;
}

}  // namespace aeroid
