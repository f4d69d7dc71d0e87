// Analytic synthetic maneuvers for the kinematic stage (see kinematic_synthetic.h).
#include "estimation/kinematic_synthetic.h"

#include <cmath>
#include <random>

#include "core/error.h"

namespace aeroid {
namespace {

// a0 + sum_k a_k sin(w_k t + c_k), with derivative.
struct Sines {
  double a0 = 0.0;
  std::vector<std::array<double, 3>> terms;  // amplitude, frequency rad/s, phase
  double operator()(double t) const {
    double y = a0;
    for (const auto& [a, w, c] : terms) y += a * std::sin(w * t + c);
    return y;
  }
  double Rate(double t) const {
    double y = 0.0;
    for (const auto& [a, w, c] : terms) y += a * w * std::cos(w * t + c);
    return y;
  }
};

struct Trajectory {
  Sines phi, theta, psi, airspeed, alpha, beta;
  Eigen::Vector3d wind_ned;

  Eigen::Vector3d Euler(double t) const { return {phi(t), theta(t), psi(t)}; }
  Eigen::Vector3d Omega(double t) const {
    const double f = phi(t), th = theta(t), fd = phi.Rate(t), thd = theta.Rate(t),
                 psd = psi.Rate(t);
    // Inverse of the Euler-rate equations.
    return {fd - psd * std::sin(th), thd * std::cos(f) + psd * std::sin(f) * std::cos(th),
            -thd * std::sin(f) + psd * std::cos(f) * std::cos(th)};
  }
  Eigen::Vector3d VelAirBody(double t) const {
    return VelocityFromAirAngles(airspeed(t), alpha(t), beta(t));
  }
  Eigen::Matrix3d Rot(double t) const { return BodyFromNed(phi(t), theta(t), psi(t)); }
  Eigen::Vector3d VelBody(double t) const { return VelAirBody(t) + Rot(t) * wind_ned; }
  double ClimbRate(double t) const { return -(Rot(t).transpose() * VelBody(t))[2]; }
};

// (Returns a plain vector: an Eigen expression of the temporaries would dangle.)
template <typename F>
Eigen::Vector3d FivePointRate(const F& f, double t) {
  const double h = 1e-3;
  return ((f(t - 2 * h) - f(t + 2 * h)) + 8.0 * (f(t + h) - f(t - h))) / (12.0 * h);
}

// Integral of the climb rate over [a, b] (composite Simpson, 16 intervals).
double Climb(const Trajectory& tr, double a, double b) {
  const int n = 16;
  const double h = (b - a) / n;
  double s = tr.ClimbRate(a) + tr.ClimbRate(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * tr.ClimbRate(a + i * h);
  return s * h / 3.0;
}

Trajectory MakeTrajectory(const SyntheticKinematicOptions& o) {
  std::mt19937 rng(static_cast<unsigned>(o.seed) * 7919u + 17u);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI), spread(0.8, 1.25);
  const double a = o.amplitude;
  auto sines = [&](double a0, std::vector<std::array<double, 2>> aw) {
    Sines s{a0, {}};
    for (const auto& [amp, w] : aw)
      s.terms.push_back({amp * spread(rng), w * spread(rng), phase(rng)});
    return s;
  };
  Trajectory t;
  t.phi = sines(0.0, {{0.35 * a, 0.3}, {0.17 * a, 0.9}});
  t.theta = sines(0.05, {{0.10 * a, 0.5}, {0.04 * a, 1.3}});
  t.psi = sines(phase(rng), {{0.3 * a, 0.2}, {0.1 * a, 0.7}});
  t.airspeed = sines(o.airspeed, {{0.06 * o.airspeed * a, 0.15}, {0.02 * o.airspeed * a, 0.6}});
  t.alpha = sines(0.06, {{0.04 * a, 0.8}, {0.02 * a, 2.1}});
  t.beta = sines(0.0, {{0.03 * a, 0.6}, {0.015 * a, 1.7}});
  t.wind_ned = o.wind_ned;
  return t;
}

int NumSamples(const SyntheticKinematicOptions& o) {
  AEROID_CHECK(o.duration > 0.0 && o.sample_rate > 0.0);
  AEROID_CHECK(o.errors.size() == kin::kNumGlobal);
  return static_cast<int>(std::floor(o.duration * o.sample_rate)) + 1;
}

// True outputs (airspeed, alpha, beta at their sensors; attitude; altitude).
std::array<double, kKinOutputs> TrueOutputs(const Trajectory& tr,
                                            const SyntheticKinematicOptions& o, double t,
                                            double altitude) {
  const Eigen::Vector3d va = tr.VelAirBody(t), omega = tr.Omega(t);
  // The true positions are the nominal ones (in the maneuver) plus the offset.
  const Eigen::Vector3d d = o.errors.segment<3>(kin::kAirOffset);
  const AirAngles<double> v = AirDataAtSensor(va, omega, Eigen::Vector3d(o.r_airspeed + d));
  const AirAngles<double> al = AirDataAtSensor(va, omega, Eigen::Vector3d(o.r_alpha + d));
  const AirAngles<double> be = AirDataAtSensor(va, omega, Eigen::Vector3d(o.r_beta + d));
  return {v.airspeed, al.alpha, be.beta, tr.phi(t), tr.theta(t), tr.psi(t), altitude};
}
}  // namespace

Eigen::Matrix<double, Eigen::Dynamic, kKinStates> SyntheticKinematicStates(
    const SyntheticKinematicOptions& o) {
  const int n = NumSamples(o);
  const Trajectory tr = MakeTrajectory(o);
  Eigen::Matrix<double, Eigen::Dynamic, kKinStates> x(n, kKinStates);
  double h = o.altitude;
  for (int i = 0; i < n; ++i) {
    const double t = i / o.sample_rate;
    if (i > 0) h += Climb(tr, (i - 1) / o.sample_rate, t);
    x.row(i) << tr.VelBody(t).transpose(), tr.Euler(t).transpose(), h;
  }
  return x;
}

Maneuver SyntheticKinematicManeuver(const SyntheticKinematicOptions& o) {
  using namespace kin;
  const int n = NumSamples(o);
  const Trajectory tr = MakeTrajectory(o);
  std::mt19937 rng(static_cast<unsigned>(o.seed) * 104729u + 3u);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const Eigen::VectorXd& e = o.errors;

  Maneuver m;
  m.info.id = "synthetic_" + std::to_string(o.seed);
  m.info.aircraft = "synthetic";
  m.info.sample_rate = o.sample_rate;
  m.time.resize(n);
  std::vector<std::string> names;
  for (const char* c : kKinInputChannels) names.push_back(c);
  for (const char* c : kKinOutputChannels) names.push_back(c);
  if (o.record_angular_accelerations) names.insert(names.end(), {"pdot", "qdot", "rdot"});
  for (const auto& c : names) m.channels[c].resize(n);

  const auto states = SyntheticKinematicStates(o);
  for (int i = 0; i < n; ++i) {
    const double t = i / o.sample_rate;
    m.time[i] = t;
    const Eigen::Vector3d omega = tr.Omega(t);
    const Eigen::Vector3d omega_dot = FivePointRate([&](double s) { return tr.Omega(s); }, t);
    const Eigen::Vector3d vel = tr.VelBody(t);
    const Eigen::Vector3d vel_dot = FivePointRate([&](double s) { return tr.VelBody(s); }, t);
    const Eigen::Vector3d force_cg =
        vel_dot + omega.cross(vel) - GravityInBody(tr.phi(t), tr.theta(t), kKinGravity);
    const Eigen::Vector3d force_acc = SpecificForceAtSensor(
        force_cg, omega, omega_dot, Eigen::Vector3d(o.r_acc + e.segment<3>(kAccOffset)));
    for (int a = 0; a < kKinInputs; ++a) {
      const double truth = a < 3 ? force_acc[a] : omega[a - 3];
      m.channels[kKinInputChannels[a]][i] =
          (1.0 + e[kScaleIn + a]) * truth + e[kBiasIn + a] + o.input_noise[a] * gauss(rng);
    }
    for (int j = 0; j < kKinOutputs; ++j) {
      const double tau = e[kDelayOut + j], ts = t - tau;
      const double h = states(i, 6) - (tau != 0.0 ? Climb(tr, ts, t) : 0.0);
      const double truth = TrueOutputs(tr, o, ts, h)[j];
      m.channels[kKinOutputChannels[j]][i] =
          (1.0 + e[kScaleOut + j]) * truth + e[kBiasOut + j] + o.output_noise[j] * gauss(rng);
    }
    if (o.record_angular_accelerations) {
      const std::array<const char*, 3> acc = {"pdot", "qdot", "rdot"};
      for (int a = 0; a < 3; ++a)
        m.channels[acc[a]][i] = (1.0 + e[kScaleIn + 3 + a]) * omega_dot[a];
    }
  }
  m.sensors["airspeed_probe"].position_body = o.r_airspeed;
  m.sensors["alpha_vane"].position_body = o.r_alpha;
  m.sensors["beta_vane"].position_body = o.r_beta;
  m.sensors["accelerometer"].position_body = o.r_acc;
  return m;
}

}  // namespace aeroid
