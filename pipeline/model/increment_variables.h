// The named variables an incremental-model term may depend on: spline inputs
// (alpha, mach, ...) and multipliers (delta_a, qbar, beta^2, ...). The list is
// fixed, each variable has an index into IncrementVariables, and its name is
// the canonical channel name (core/channels.h) with the same SI unit wherever
// such a channel exists. The derived ones (p_hat, q_hat, r_hat, v_ratio,
// p_stab_hat, r_stab_hat) come from the primary ones and the reference
// geometry:
//   p_hat = p b / (2 V),  q_hat = q cbar / (2 V),  r_hat = r b / (2 V),
//   v_ratio = V / V0,
//   p_stab_hat = (p cos(alpha) + r sin(alpha)) b / (2 V)    the paper's p'
//   r_stab_hat = (r cos(alpha) - p sin(alpha)) b / (2 V)    the paper's r'
// (dimensionless stability-axis roll and yaw rates, METHOD.md "Model").
//
//   IncrementVariables v;
//   v[IncrementVariable::kAlpha] = state.alpha;   // rad
//   v[IncrementVariable::kAirspeed] = state.airspeed; ...
//   FillDerivedVariables(geometry, &v);
//
// A Jacobian with respect to the variables (one column per variable) is taken
// back to the primary variables with ChainDerivedVariables.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string_view>

#include <Eigen/Core>

namespace aeroid {

enum class IncrementVariable : int {
  kAlpha,
  kBeta,
  kMach,
  kQbar,
  kAirspeed,
  kP,
  kQ,
  kR,
  kPHat,
  kQHat,
  kRHat,
  kVRatio,
  kPStabHat,
  kRStabHat,
  kDeltaE,
  kDeltaA,
  kDeltaR,
  kDeltaF,
  kDeltaLef,
  kDeltaSb,
  kDeltaSp,
  kDeltaSweep,
  kGear,
  kCount
};
inline constexpr int kIncrementVariableCount = static_cast<int>(IncrementVariable::kCount);

struct IncrementVariableInfo {
  IncrementVariable id;
  std::string_view name;  // as written in model structure files
  std::string_view unit;  // SI unit string (core/units.h)
  bool derived;           // computed by FillDerivedVariables
  std::string_view description;
};

// All variables, in index order.
std::span<const IncrementVariableInfo> IncrementVariableTable();
const IncrementVariableInfo& VariableInfo(IncrementVariable v);
// By name; also accepts the alias "delta_s" (symmetric tail) for delta_e.
std::optional<IncrementVariable> FindIncrementVariable(std::string_view name);

// Values of all variables, SI, indexed by IncrementVariable. Zero-initialised.
struct IncrementVariables {
  std::array<double, kIncrementVariableCount> value{};
  double& operator[](IncrementVariable v) { return value[static_cast<int>(v)]; }
  double operator[](IncrementVariable v) const { return value[static_cast<int>(v)]; }
};

// Jacobian of quantities with respect to the variables: one column each.
template <int kRows>
using VariableJacobian = Eigen::Matrix<double, kRows, kIncrementVariableCount>;

// Reference geometry of the aircraft (SI). Zero means "not given".
struct ReferenceGeometry {
  double wing_area = 0.0;        // S, m^2
  double span = 0.0;             // b, m
  double chord = 0.0;            // mean aerodynamic chord cbar, m
  double reference_speed = 0.0;  // V0 of v_ratio, m/s
};

// Sets p_hat, q_hat, r_hat, v_ratio, p_stab_hat and r_stab_hat from p, q, r,
// alpha and airspeed (which must be positive). Geometry values that are not given leave their variables 0.
void FillDerivedVariables(const ReferenceGeometry& geometry, IncrementVariables* v);
// The same with the cosine and sine of v's alpha at hand (the filter's point
// evaluation needs them for the rotation too: one sincos instead of two).
void FillDerivedVariables(const ReferenceGeometry& geometry, double cos_alpha, double sin_alpha,
                          IncrementVariables* v);

// `jacobian` has one column per variable (kIncrementVariableCount columns).
// Moves the columns of the derived variables onto p, q, r, alpha and airspeed by the
// chain rule and zeroes them, so the result is a Jacobian with respect to the
// primary variables.
void ChainDerivedVariables(const ReferenceGeometry& geometry, const IncrementVariables& v,
                           Eigen::Ref<Eigen::MatrixXd> jacobian);

}  // namespace aeroid
