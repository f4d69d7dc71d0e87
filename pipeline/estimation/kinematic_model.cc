// Parameter names and units of the kinematic model, and the measurement-based
// initial state (see kinematic_model.h).
#include "estimation/kinematic_model.h"

#include <cmath>

#include "core/error.h"

namespace aeroid {
namespace {
constexpr std::array<const char*, kKinInputs> kInShort = {"ax", "ay", "az", "p", "q", "r"};
constexpr std::array<const char*, kKinInputs> kInUnit = {"m/s^2", "m/s^2", "m/s^2",
                                                         "rad/s", "rad/s", "rad/s"};
constexpr std::array<const char*, kKinOutputs> kOutShort = {"V",     "alpha", "beta", "phi",
                                                            "theta", "psi",   "h"};
constexpr std::array<const char*, kKinOutputs> kOutUnit = {"m/s", "rad", "rad", "rad",
                                                           "rad", "rad", "m"};

std::vector<std::string> MakeGlobalNames() {
  std::vector<std::string> n;
  for (const char* s : kInShort) n.push_back(std::string("b_") + s);
  for (const char* s : kInShort) n.push_back(std::string("k_") + s);
  for (const char* s : kOutShort) n.push_back(std::string("b_") + s);
  for (const char* s : kOutShort) n.push_back(std::string("k_") + s);
  for (const char* s : kOutShort) n.push_back(std::string("tau_") + s);
  for (const char* s : {"dx_air", "dy_air", "dz_air", "dx_acc", "dy_acc", "dz_acc"}) n.push_back(s);
  AEROID_CHECK(static_cast<int>(n.size()) == kin::kNumGlobal);
  return n;
}
}  // namespace

const std::vector<std::string>& KinematicGlobalNames() {
  static const std::vector<std::string> names = MakeGlobalNames();
  return names;
}

const std::vector<std::string>& KinematicLocalNames() {
  static const std::vector<std::string> names = {"u0",   "v0", "w0",     "phi0",   "theta0",
                                                 "psi0", "h0", "wind_n", "wind_e", "wind_d"};
  return names;
}

std::string KinematicGlobalUnit(int i) {
  using namespace kin;
  AEROID_CHECK(i >= 0 && i < kNumGlobal);
  if (i < kScaleIn) return kInUnit[i - kBiasIn];
  if (i < kBiasOut) return "1";
  if (i < kScaleOut) return kOutUnit[i - kBiasOut];
  if (i < kDelayOut) return "1";
  if (i < kAirOffset) return "s";
  return "m";
}

std::string KinematicLocalUnit(int i) {
  AEROID_CHECK(i >= 0 && i < kin::kNumLocal);
  static constexpr std::array<const char*, kin::kNumLocal> units = {
      "m/s", "m/s", "m/s", "rad", "rad", "rad", "m", "m/s", "m/s", "m/s"};
  return units[i];
}

int FindKinematicGlobal(const std::string& name) {
  const auto& n = KinematicGlobalNames();
  for (int i = 0; i < static_cast<int>(n.size()); ++i)
    if (n[i] == name) return i;
  return -1;
}

int FindKinematicLocal(const std::string& name) {
  const auto& n = KinematicLocalNames();
  for (int i = 0; i < static_cast<int>(n.size()); ++i)
    if (n[i] == name) return i;
  return -1;
}

KinState<double> KinematicStateFromMeasurements(const KinematicData& d, int i) {
  AEROID_CHECK(i >= 0 && i < d.n);
  auto value = [&](int j, double fallback) {
    const double y = d.outputs(i, j);
    return d.has_output[j] && std::isfinite(y) ? y : fallback;
  };
  const double airspeed = value(0, 100.0), alpha = value(1, 0.0), beta = value(2, 0.0);
  const Eigen::Vector3d omega = d.inputs.row(i).tail<3>().transpose();
  // Velocity at the alpha vane, moved back to the CG.
  const Eigen::Vector3d vel_sensor = VelocityFromAirAngles(airspeed, alpha, beta);
  const Eigen::Vector3d vel_cg = vel_sensor - omega.cross(d.r_alpha);
  KinState<double> x;
  x << vel_cg, value(3, 0.0), value(4, 0.0), value(5, 0.0), value(6, 0.0);
  return x;
}

}  // namespace aeroid
