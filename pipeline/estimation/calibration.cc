// Applying a kinematic calibration to a maneuver (see calibration.h).
#include <algorithm>
#include "estimation/calibration.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "core/error.h"
#include "estimation/kinematic_data.h"

namespace aeroid {
namespace {
// y(t_i + tau) by linear interpolation, held at the ends.
Eigen::VectorXd Advance(const Eigen::VectorXd& y, double tau, double dt) {
  const Eigen::Index n = y.size();
  Eigen::VectorXd out(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = std::clamp(i + tau / dt, 0.0, static_cast<double>(n - 1));
    const Eigen::Index lo = std::min<Eigen::Index>(static_cast<Eigen::Index>(s), n - 2);
    const double f = s - lo;
    out[i] = y[lo] + (y[lo + 1] - y[lo]) * f;
  }
  return out;
}

Eigen::Vector3d SensorOrCg(const Maneuver& m, const char* name) {
  auto it = m.sensors.find(name);
  return it == m.sensors.end() ? Eigen::Vector3d::Zero() : it->second.position_body;
}
}  // namespace

double Calibration::Value(const std::string& name) const {
  const int i = FindKinematicGlobal(name);
  AEROID_CHECK_MSG(i >= 0, "unknown calibration parameter " + name);
  return value[i];
}

double VelocityTauFromGusts(const Calibration& cal, double airspeed_mps, double dt) {
  const double inf = std::numeric_limits<double>::infinity();
  if (!(std::isfinite(cal.gust_scale_length) && cal.gust_scale_length > 0.0) || !(dt > 0.0) ||
      !(airspeed_mps > 1.0))
    return inf;
  // Measurement noise of each velocity axis, m/s: airspeed; V alpha; V beta.
  const std::array<double, 3> noise = {cal.output_noise[0], airspeed_mps * cal.output_noise[1],
                                       airspeed_mps * cal.output_noise[2]};
  const double t_u = cal.gust_scale_length / airspeed_mps;
  const std::array<double, 3> tc = {t_u, 0.5 * t_u, 0.5 * t_u};
  double tau = inf;
  for (int a = 0; a < 3; ++a) {
    const double sigma = cal.gust_rms[a], r = noise[a] * noise[a];
    if (!(std::isfinite(sigma) && sigma > 0.0 && r > 0.0)) continue;
    const double phi = std::exp(-dt / tc[a]);
    const double q = sigma * sigma * (1.0 - phi * phi);
    // Scalar Riccati recursion to its fixed point: prior p, gain p / (p + r).
    double p = q;
    for (int it = 0; it < 10000; ++it) {
      const double post = p * r / (p + r);
      const double next = phi * phi * post + q;
      if (std::abs(next - p) <= 1e-14 * std::max(p, 1e-300)) {
        p = next;
        break;
      }
      p = next;
    }
    const double gain = p / (p + r);
    if (gain <= 0.0 || gain >= 1.0) continue;
    tau = std::min(tau, -dt / std::log(1.0 - gain));
  }
  return tau;
}

bool CalibrationSawTurbulence(const Calibration& cal) {
  for (double g : cal.gust_rms)
    if (std::isfinite(g) && g > kTurbulentGustRms) return true;
  return false;
}

void MarkKnownBiases(Calibration* cal) {
  cal->biased.assign(kin::kNumGlobal, 0);
  if (!CalibrationSawTurbulence(*cal)) return;
  for (const char* name : {"tau_V", "tau_alpha", "tau_beta"}) {
    const int g = FindKinematicGlobal(name);
    cal->biased[g] = cal->free[g] && cal->identifiable[g] ? 1 : 0;
  }
}

bool AirDataDelaysTrusted(const Calibration& cal) {
  if (!CalibrationSawTurbulence(cal)) return true;
  for (const char* name : {"tau_V", "tau_alpha", "tau_beta"}) {
    const int g = FindKinematicGlobal(name);
    if (cal.free[g]) return false;  // (from_model delays are held: free 0)
  }
  return true;
}

std::array<double, 3> AirDataDelays(const Calibration& cal) {
  if (!AirDataDelaysTrusted(cal)) return {0.0, 0.0, 0.0};
  return {std::max(0.0, cal.Value("tau_V")), std::max(0.0, cal.Value("tau_alpha")),
          std::max(0.0, cal.Value("tau_beta"))};
}

std::vector<Eigen::VectorXd> CalibrationCovarianceFactors(const Calibration& cal) {
  std::vector<int> idx;
  for (int i = 0; i < kin::kNumGlobal; ++i)
    if (cal.free[i] && cal.identifiable[i] && std::isfinite(cal.crlb_colored[i]) &&
        cal.crlb_colored[i] > 0.0)
      idx.push_back(i);
  std::vector<Eigen::VectorXd> out;
  const int n = static_cast<int>(idx.size());
  if (n == 0) return out;
  // Eigen-decomposition of the correlation (well scaled), then scaled back.
  Eigen::MatrixXd r(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const double c = cal.correlation(idx[a], idx[b]);
      r(a, b) = a == b ? 1.0 : (std::isfinite(c) ? c : 0.0);
    }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(r);
  const double top = eig.eigenvalues().maxCoeff();
  for (int j = n - 1; j >= 0; --j) {  // largest first
    const double lambda = eig.eigenvalues()[j];
    if (!(lambda > 1e-12 * top)) continue;
    Eigen::VectorXd c = Eigen::VectorXd::Zero(kin::kNumGlobal);
    for (int a = 0; a < n; ++a)
      c[idx[a]] = cal.crlb_colored[idx[a]] * std::sqrt(lambda) * eig.eigenvectors()(a, j);
    out.push_back(c);
  }
  return out;
}

void ApplyCalibration(const Calibration& cal, Maneuver* m, const CalibrationUse& how) {
  using namespace kin;
  for (const QualityIssue& q : m->quality)
    if (q.check == "calibrated")
      throw InputError("maneuver " + m->info.id, "the calibration has been applied already",
                       "Apply a calibration once, to maneuvers as ingest wrote them");
  const int n = m->num_samples();
  if (n < 2) return;
  const double dt = (m->time[n - 1] - m->time[0]) / (n - 1);
  const Eigen::VectorXd& g = cal.value;
  for (int a = 0; a < kKinInputs; ++a) {
    auto it = m->channels.find(kKinInputChannels[a]);
    if (it == m->channels.end()) continue;
    it->second = (it->second.array() - g[kBiasIn + a]) / (1.0 + g[kScaleIn + a]);
  }
  const std::array<const char*, 3> accel = {"pdot", "qdot", "rdot"};
  for (int a = 0; a < 3; ++a)
    if (m->has(accel[a])) m->channels[accel[a]] /= (1.0 + g[kScaleIn + 3 + a]);
  for (int j = 0; j < kKinOutputs; ++j) {
    auto it = m->channels.find(kKinOutputChannels[j]);
    if (it == m->channels.end()) continue;
    Eigen::VectorXd y = g[kDelayOut + j] != 0.0 && how.advance_delays
                            ? Advance(it->second, g[kDelayOut + j], dt)
                            : it->second;
    it->second = (y.array() - g[kBiasOut + j]) / (1.0 + g[kScaleOut + j]);
  }

  // Air data to the CG: solve the sensor equations for the CG air velocity
  // (Newton on the model's own output equations, exact Jacobian).
  const bool rates = m->has("p") && m->has("q") && m->has("r");
  const Eigen::Vector3d air_offset = g.segment<3>(kAirOffset);
  if (!how.move_to_cg) {
    for (const char* s : {"airspeed_probe", "alpha_vane", "beta_vane"})
      m->sensors[s].position_body += air_offset;
    m->sensors["accelerometer"].position_body += g.segment<3>(kAccOffset);
    for (const char* s : {"airspeed_probe", "alpha_vane", "beta_vane", "accelerometer"})
      if (m->sensors[s].position_body.isZero()) m->sensors.erase(s);
    m->quality.push_back({Severity::kInfo, "calibrated", "",
                          std::string("kinematic calibration applied: instrument errors removed") +
                              (how.advance_delays ? ", air-data delays undone" : "") +
                              "; sensors left where they are",
                          0});
    return;
  }
  if (rates && m->has("airspeed") && m->has("alpha") && m->has("beta")) {
    KinematicData d;
    d.r_airspeed = SensorOrCg(*m, "airspeed_probe") + air_offset;
    d.r_alpha = SensorOrCg(*m, "alpha_vane") + air_offset;
    d.r_beta = SensorOrCg(*m, "beta_vane") + air_offset;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(kNumGlobal);
    Eigen::VectorXd& v = m->channels["airspeed"];
    Eigen::VectorXd& al = m->channels["alpha"];
    Eigen::VectorXd& be = m->channels["beta"];
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(v[i]) || !std::isfinite(al[i]) || !std::isfinite(be[i])) continue;
      const Eigen::Vector3d omega(m->at("p")[i], m->at("q")[i], m->at("r")[i]);
      const Eigen::Vector3d target(v[i], al[i], be[i]);
      KinState<double> x = KinState<double>::Zero();
      x.head<3>() = VelocityFromAirAngles(v[i], al[i], be[i]) - omega.cross(d.r_alpha);
      for (int it = 0; it < 8; ++it) {
        Eigen::Matrix<double, 7, 7> c;
        const KinOutputVec<double> y =
            KinematicOutputs<double>(d, x, omega, Eigen::Vector3d::Zero(), zero.data(), &c);
        const Eigen::Vector3d step = c.topLeftCorner<3, 3>().lu().solve(target - y.head<3>());
        x.head<3>() += step;
        if (step.norm() < 1e-10 * (1.0 + x.head<3>().norm())) break;
      }
      const AirAngles<double> at_cg = AirAnglesFromVelocity(Eigen::Vector3d(x.head<3>()));
      v[i] = at_cg.airspeed, al[i] = at_cg.alpha, be[i] = at_cg.beta;
    }
    for (const char* s : {"airspeed_probe", "alpha_vane", "beta_vane"}) m->sensors.erase(s);
  }
  if (rates && m->has("ax") && m->has("ay") && m->has("az")) {
    const Eigen::Vector3d r_acc = SensorOrCg(*m, "accelerometer") + g.segment<3>(kAccOffset);
    const bool recorded = m->has("pdot") && m->has("qdot") && m->has("rdot");
    std::array<Eigen::VectorXd, 3> omega_dot;
    const std::array<const char*, 3> rate = {"p", "q", "r"};
    for (int a = 0; a < 3; ++a)
      omega_dot[a] = recorded ? m->at(accel[a]) : DifferentiateUniform(m->at(rate[a]), dt);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d omega(m->at("p")[i], m->at("q")[i], m->at("r")[i]);
      const Eigen::Vector3d wdot(omega_dot[0][i], omega_dot[1][i], omega_dot[2][i]);
      const Eigen::Vector3d f(m->at("ax")[i], m->at("ay")[i], m->at("az")[i]);
      const Eigen::Vector3d f_cg = SpecificForceAtCg(f, omega, wdot, r_acc);
      m->channels["ax"][i] = f_cg[0], m->channels["ay"][i] = f_cg[1],
      m->channels["az"][i] = f_cg[2];
    }
    m->sensors.erase("accelerometer");
  }
  m->quality.push_back({Severity::kInfo, "calibrated", "",
                        "kinematic calibration applied: instrument errors removed, air data and "
                        "accelerations at the CG",
                        0});
}

}  // namespace aeroid
