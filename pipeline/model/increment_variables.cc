// The variable table and the derived dimensionless rates (see
// increment_variables.h).
#include "model/increment_variables.h"

#include <cmath>

#include "core/error.h"

namespace aeroid {
namespace {
using V = IncrementVariable;
constexpr std::array<IncrementVariableInfo, kIncrementVariableCount> kTable = {{
    {V::kAlpha, "alpha", "rad", false, "angle of attack"},
    {V::kBeta, "beta", "rad", false, "angle of sideslip"},
    {V::kMach, "mach", "1", false, "Mach number (frozen at mach_switch in the low regime)"},
    {V::kQbar, "qbar", "Pa", false, "dynamic pressure"},
    {V::kAirspeed, "airspeed", "m/s", false, "true airspeed V"},
    {V::kP, "p", "rad/s", false, "roll rate, body x"},
    {V::kQ, "q", "rad/s", false, "pitch rate, body y"},
    {V::kR, "r", "rad/s", false, "yaw rate, body z"},
    {V::kPHat, "p_hat", "1", true, "dimensionless roll rate p b / (2 V)"},
    {V::kQHat, "q_hat", "1", true, "dimensionless pitch rate q cbar / (2 V)"},
    {V::kRHat, "r_hat", "1", true, "dimensionless yaw rate r b / (2 V)"},
    {V::kVRatio, "v_ratio", "1", true, "airspeed over the reference speed, V / V0"},
    {V::kPStabHat, "p_stab_hat", "1", true,
     "dimensionless stability-axis roll rate (p cos(alpha) + r sin(alpha)) b / (2 V), the paper's "
     "p'"},
    {V::kRStabHat, "r_stab_hat", "1", true,
     "dimensionless stability-axis yaw rate (r cos(alpha) - p sin(alpha)) b / (2 V), the paper's "
     "r'"},
    {V::kDeltaE, "delta_e", "rad", false, "elevator / symmetric tail"},
    {V::kDeltaA, "delta_a", "rad", false, "aileron / differential tail"},
    {V::kDeltaR, "delta_r", "rad", false, "rudder"},
    {V::kDeltaF, "delta_f", "rad", false, "trailing-edge flap"},
    {V::kDeltaLef, "delta_lef", "rad", false, "leading-edge flap / slat"},
    {V::kDeltaSb, "delta_sb", "rad", false, "speed brake"},
    {V::kDeltaSp, "delta_sp", "rad", false, "spoiler"},
    {V::kDeltaSweep, "delta_sweep", "rad", false, "wing sweep change from the nominal program"},
    {V::kGear, "gear", "1", false, "landing gear position, 0 up to 1 down"},
}};
}  // namespace

std::span<const IncrementVariableInfo> IncrementVariableTable() { return kTable; }

const IncrementVariableInfo& VariableInfo(IncrementVariable v) {
  AEROID_CHECK(v != IncrementVariable::kCount);
  return kTable[static_cast<int>(v)];
}

std::optional<IncrementVariable> FindIncrementVariable(std::string_view name) {
  if (name == "delta_s") return IncrementVariable::kDeltaE;
  for (const auto& info : kTable)
    if (info.name == name) return info.id;
  return std::nullopt;
}

void FillDerivedVariables(const ReferenceGeometry& g, IncrementVariables* v) {
  const double alpha = (*v)[V::kAlpha];
  FillDerivedVariables(g, std::cos(alpha), std::sin(alpha), v);
}

void FillDerivedVariables(const ReferenceGeometry& g, double ca, double sa, IncrementVariables* v) {
  IncrementVariables& x = *v;
  const double airspeed = x[V::kAirspeed];
  x[V::kPHat] = x[V::kP] * g.span / (2.0 * airspeed);
  x[V::kQHat] = x[V::kQ] * g.chord / (2.0 * airspeed);
  x[V::kRHat] = x[V::kR] * g.span / (2.0 * airspeed);
  x[V::kVRatio] = g.reference_speed > 0.0 ? airspeed / g.reference_speed : 0.0;
  x[V::kPStabHat] = (x[V::kP] * ca + x[V::kR] * sa) * g.span / (2.0 * airspeed);
  x[V::kRStabHat] = (x[V::kR] * ca - x[V::kP] * sa) * g.span / (2.0 * airspeed);
}

void ChainDerivedVariables(const ReferenceGeometry& g, const IncrementVariables& x,
                           Eigen::Ref<Eigen::MatrixXd> jacobian) {
  AEROID_CHECK(jacobian.cols() == kIncrementVariableCount);
  auto col = [&](V v) { return jacobian.col(static_cast<int>(v)); };
  const double speed = x[V::kAirspeed];
  const double inv2v = 1.0 / (2.0 * speed), inv2v2 = 1.0 / (2.0 * speed * speed);
  col(V::kP) += col(V::kPHat) * (g.span * inv2v);
  col(V::kQ) += col(V::kQHat) * (g.chord * inv2v);
  col(V::kR) += col(V::kRHat) * (g.span * inv2v);
  col(V::kAirspeed) -= col(V::kPHat) * (x[V::kP] * g.span * inv2v2) +
                       col(V::kQHat) * (x[V::kQ] * g.chord * inv2v2) +
                       col(V::kRHat) * (x[V::kR] * g.span * inv2v2);
  if (g.reference_speed > 0.0) col(V::kAirspeed) += col(V::kVRatio) / g.reference_speed;
  // Stability-axis rates: ps = p ca + r sa, rs = r ca - p sa, so
  // d ps / d alpha = rs and d rs / d alpha = -ps.
  const double ca = std::cos(x[V::kAlpha]), sa = std::sin(x[V::kAlpha]);
  const double ps = x[V::kP] * ca + x[V::kR] * sa, rs = x[V::kR] * ca - x[V::kP] * sa;
  const double k = g.span * inv2v;
  col(V::kP) += (col(V::kPStabHat) * ca - col(V::kRStabHat) * sa) * k;
  col(V::kR) += (col(V::kPStabHat) * sa + col(V::kRStabHat) * ca) * k;
  col(V::kAlpha) += (col(V::kPStabHat) * rs - col(V::kRStabHat) * ps) * k;
  col(V::kAirspeed) -= (col(V::kPStabHat) * ps + col(V::kRStabHat) * rs) * (g.span * inv2v2);
  for (V v : {V::kPHat, V::kQHat, V::kRHat, V::kVRatio, V::kPStabHat, V::kRStabHat})
    col(v).setZero();
}

}  // namespace aeroid
