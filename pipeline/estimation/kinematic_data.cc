// Canonical maneuver -> KinematicData (see kinematic_data.h).
#include "estimation/kinematic_data.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/QR>

#include "core/error.h"
#include "estimation/kinematic_force_model.h"

namespace aeroid {
namespace {
std::string Where(const Maneuver& m) {
  return m.info.source_file.empty() ? "maneuver " + m.info.id : m.info.source_file;
}

const Eigen::VectorXd& FiniteChannel(const Maneuver& m, const std::string& name) {
  const Eigen::VectorXd& y = m.Require(name, "the kinematic consistency check");
  for (Eigen::Index i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i]))
      throw InputError(Where(m) + " channel '" + name + "'",
                       "sample " + std::to_string(i) +
                           " is not finite (the inputs drive the "
                           "kinematics and may not have gaps)",
                       "Repair or cut the gap at ingest, or leave this maneuver out");
  }
  return y;
}

// The force model's coefficients of one axis fitted by least squares to the
// maneuver's measured channels (air data as recorded, delays and gusts
// ignored: a start, not an estimate), into d's force_start / force_sigma
// (broad: half the value plus ten standard errors, so the filter's own
// estimate dominates). A control column that is all zero is held at 0.
void FitForceAxis(const Maneuver& m, int axis, KinematicData* d) {
  const char* angle_name = axis == 0 ? "alpha" : "beta";
  const char* force_name = axis == 0 ? "az" : "ay";
  const char* rate_name = axis == 0 ? "q" : "r";
  if (!m.has("airspeed") || !m.has(angle_name)) return;
  const Eigen::VectorXd& ang = m.at(angle_name);
  const Eigen::VectorXd& f = m.at(force_name);
  const Eigen::VectorXd& rate = m.at(rate_name);
  Eigen::MatrixXd x(d->n, kKinForceSlots);
  Eigen::VectorXd y(d->n);
  int rows = 0;
  for (int i = 0; i < d->n; ++i) {
    const double q2 = d->force_scale(i, 0), q1 = d->force_scale(i, 1);
    if (!std::isfinite(q2) || !std::isfinite(ang[i])) continue;
    x.row(rows) << q2, q2 * ang[i], q2 * d->controls(i, axis), q1 * rate[i];
    y[rows++] = f[i];
  }
  if (rows < 20) return;
  const bool has_control = d->controls.col(axis).cwiseAbs().maxCoeff() > 0.0;
  std::array<int, kKinForceSlots> cols;
  int nc = 0;
  for (int c = 0; c < kKinForceSlots; ++c)
    if (c != 2 || has_control) cols[nc++] = c;
  Eigen::MatrixXd xs(rows, nc);
  for (int c = 0; c < nc; ++c) xs.col(c) = x.col(cols[c]).head(rows);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(xs);
  if (qr.rank() < nc) return;
  const Eigen::VectorXd beta = qr.solve(y.head(rows));
  const Eigen::VectorXd res = y.head(rows) - xs * beta;
  const double s2 = res.squaredNorm() / std::max(1, rows - nc);
  const Eigen::MatrixXd cov = s2 * (xs.transpose() * xs).inverse();
  double angle_coefficient = 0.0;
  for (int c = 0; c < nc; ++c)
    if (cols[c] == 1) angle_coefficient = beta[c];
  for (int c = 0; c < nc; ++c) {
    const int k = kKinForceSlots * axis + cols[c];
    d->force_start[k] = beta[c];
    d->force_sigma[k] = 0.5 * std::abs(beta[c]) + 10.0 * std::sqrt(cov(c, c));
    // The fit used the vanes as recorded, so its constant carries their bias
    // (and its angle term their scale factor): the constant's sigma covers a
    // vane bias of 0.05 rad, so that the force does not hand the vanes'
    // calibration back to them (b_beta went to 0 from -0.0044 otherwise).
    if (cols[c] == 0) d->force_sigma[k] += 0.05 * std::abs(angle_coefficient);
  }
  d->force_fit_rms[axis] = std::sqrt(s2);
  d->has_force[axis] = true;
}

Eigen::Vector3d SensorOrCg(const Maneuver& m, const char* name) {
  auto it = m.sensors.find(name);
  return it == m.sensors.end() ? Eigen::Vector3d::Zero() : it->second.position_body;
}
}  // namespace

Eigen::VectorXd DifferentiateUniform(const Eigen::VectorXd& y, double dt) {
  const Eigen::Index n = y.size();
  Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
  if (n < 2) return d;
  for (Eigen::Index i = 1; i + 1 < n; ++i) d[i] = (y[i + 1] - y[i - 1]) / (2.0 * dt);
  d[0] = (y[1] - y[0]) / dt;
  d[n - 1] = (y[n - 1] - y[n - 2]) / dt;
  return d;
}

KinematicData KinematicDataFromManeuver(const Maneuver& m, const std::vector<std::string>& outputs,
                                        bool use_angular_accelerations) {
  KinematicData d;
  d.id = m.info.id;
  d.n = m.num_samples();
  if (d.n < 10)
    throw InputError(Where(m), "only " + std::to_string(d.n) + " samples",
                     "The kinematic check needs at least 10 samples per maneuver");
  d.start_time = m.time[0];
  d.dt = (m.time[d.n - 1] - m.time[0]) / (d.n - 1);
  for (int i = 1; i < d.n; ++i) {
    const double step = m.time[i] - m.time[i - 1];
    if (!(std::abs(step - d.dt) <= 1e-3 * d.dt))
      throw InputError(Where(m) + " channel 'time'",
                       "the time grid is not uniform at sample " + std::to_string(i) + " (step " +
                           std::to_string(step) + " s, mean " + std::to_string(d.dt) + " s)",
                       "Resample the maneuver at ingest");
  }
  d.inputs.resize(d.n, kKinInputs);
  for (int a = 0; a < kKinInputs; ++a) d.inputs.col(a) = FiniteChannel(m, kKinInputChannels[a]);
  d.omega_dot_raw.resize(d.n, 3);
  const bool recorded = m.has("pdot") && m.has("qdot") && m.has("rdot");
  const std::array<const char*, 3> accel = {"pdot", "qdot", "rdot"};
  for (int a = 0; a < 3; ++a) {
    d.omega_dot_raw.col(a) = use_angular_accelerations && recorded
                                 ? FiniteChannel(m, accel[a])
                                 : DifferentiateUniform(d.inputs.col(3 + a), d.dt);
  }
  d.outputs.setConstant(d.n, kKinOutputs, std::nan(""));
  for (const std::string& name : outputs) {
    int j = -1;
    for (int c = 0; c < kKinOutputs; ++c)
      if (name == kKinOutputChannels[c]) j = c;
    if (j < 0)
      throw InputError("kinematic outputs",
                       "'" + name + "' is not an output of the kinematic model",
                       "Use some of: airspeed, alpha, beta, phi, theta, psi, altitude");
    if (!m.has(name)) continue;
    d.outputs.col(j) = m.at(name);
    d.has_output[j] = true;
  }
  if (m.has("airspeed")) {
    double sum = 0.0;
    int count = 0;
    const Eigen::VectorXd& v = m.at("airspeed");
    for (Eigen::Index i = 0; i < v.size(); ++i)
      if (std::isfinite(v[i])) sum += v[i], ++count;
    d.mean_airspeed = count ? sum / count : 0.0;
  }
  d.controls.setZero(d.n, 2);
  const std::array<const char*, 2> controls = {"delta_e", "delta_r"};
  for (int c = 0; c < 2; ++c) {
    if (!m.has(controls[c])) continue;
    const Eigen::VectorXd& u = m.at(controls[c]);
    for (int i = 0; i < d.n; ++i) d.controls(i, c) = std::isfinite(u[i]) ? u[i] : 0.0;
  }
  if (d.mean_airspeed > 1.0) d.force_v0 = d.mean_airspeed;
  if (m.has("altitude") && std::isfinite(m.at("altitude")[0]))
    d.force_density0 = TroposphereDensityRatio(m.at("altitude")[0]);
  d.force_scale.setConstant(d.n, 2, std::nan(""));
  if (m.has("airspeed")) {
    const Eigen::VectorXd& v = m.at("airspeed");
    for (int i = 0; i < d.n; ++i) {
      const double h = m.has("altitude") ? m.at("altitude")[i] : 0.0;
      if (!std::isfinite(v[i]) || !std::isfinite(h) || !(v[i] > 1.0)) continue;
      const double sr = TroposphereDensityRatio(h) / d.force_density0, vr = v[i] / d.force_v0;
      d.force_scale(i, 0) = sr * vr * vr;
      d.force_scale(i, 1) = sr * vr;
    }
  }
  for (int axis = 0; axis < 2; ++axis) FitForceAxis(m, axis, &d);
  d.r_airspeed = SensorOrCg(m, "airspeed_probe");
  d.r_alpha = SensorOrCg(m, "alpha_vane");
  d.r_beta = SensorOrCg(m, "beta_vane");
  d.r_acc = SensorOrCg(m, "accelerometer");
  return d;
}

}  // namespace aeroid
