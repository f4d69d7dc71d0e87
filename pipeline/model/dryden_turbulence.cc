// Dryden turbulence filters, discretised exactly (see dryden_turbulence.h).
#include "model/dryden_turbulence.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/error.h"
#include "core/units.h"

namespace aeroid {
namespace {

DrydenTurbulence::Scales LowAltitude(const DrydenTurbulence::Intensity& in, double h_ft) {
  h_ft = std::max(h_ft, 10.0);
  const double k = 0.177 + 0.000823 * h_ft;
  DrydenTurbulence::Scales s;
  s.length_w = h_ft * kFtToM;
  s.length_u = s.length_v = h_ft / std::pow(k, 1.2) * kFtToM;
  s.sigma_w = 0.1 * in.wind_speed_20ft_mps;
  s.sigma_u = s.sigma_v = s.sigma_w / std::pow(k, 0.4);
  return s;
}

DrydenTurbulence::Scales HighAltitude(const DrydenTurbulence::Intensity& in) {
  const double l = 1750.0 * kFtToM;
  return {in.sigma_high_mps, in.sigma_high_mps, in.sigma_high_mps, l, l, l};
}

}  // namespace

DrydenTurbulence::Scales DrydenTurbulence::ScalesAt(const Intensity& in, double altitude_m) {
  const double h_ft = altitude_m / kFtToM;
  if (h_ft >= 2000.0) return HighAltitude(in);
  if (h_ft <= 1000.0) return LowAltitude(in, h_ft);
  const double f = (h_ft - 1000.0) / 1000.0;
  Scales lo = LowAltitude(in, 1000.0), hi = HighAltitude(in);
  auto mix = [f](double a, double b) { return (1 - f) * a + f * b; };
  return {mix(lo.sigma_u, hi.sigma_u),   mix(lo.sigma_v, hi.sigma_v),
          mix(lo.sigma_w, hi.sigma_w),   mix(lo.length_u, hi.length_u),
          mix(lo.length_v, hi.length_v), mix(lo.length_w, hi.length_w)};
}

DrydenTurbulence::DrydenTurbulence(const Intensity& intensity, double airspeed_mps,
                                   double altitude_m, double dt_s, uint64_t seed)
    : DrydenTurbulence(ScalesAt(intensity, altitude_m), airspeed_mps, dt_s, seed) {}

DrydenTurbulence::DrydenTurbulence(const Scales& scales, double v, double dt, uint64_t seed)
    : scales_(scales), rng_(seed) {
  AEROID_CHECK(v > 0 && dt > 0);
  // u: first-order (Ornstein-Uhlenbeck) with variance sigma_u^2, exact in discrete time.
  a_u_ = std::exp(-v * dt / scales.length_u);
  b_u_ = scales.sigma_u * std::sqrt(1.0 - a_u_ * a_u_);
  v_ = MakeSecondOrder(scales.sigma_v, scales.length_v, v, dt);
  w_ = MakeSecondOrder(scales.sigma_w, scales.length_w, v, dt);
  // Start in the stationary distribution.
  x_u_ = scales.sigma_u * normal_(rng_);
  for (SecondOrder* f : {&v_, &w_}) {
    Eigen::Vector2d n(normal_(rng_), normal_(rng_));
    f->x = f->stationary_chol * n;
  }
}

DrydenTurbulence::SecondOrder DrydenTurbulence::MakeSecondOrder(double sigma, double length,
                                                                double v, double dt) {
  // (1 + sqrt3 T s) / (1 + T s)^2 in controllable canonical form, T = L / V,
  // driven by unit-intensity white noise; rescaled afterwards so the
  // stationary output variance is sigma^2 (which fixes the Dryden gain).
  const double t = length / v;
  Eigen::Matrix2d a;
  a << 0, 1, -1 / (t * t), -2 / t;
  Eigen::Vector2d b(0, 1);
  Eigen::RowVector2d c(1 / (t * t), std::sqrt(3.0) / t);
  // Van Loan: exp([[-A, BB'], [0, A']] dt) = [[., Phi^-1 Qd], [0, Phi']].
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m.topLeftCorner<2, 2>() = -a * dt;
  m.topRightCorner<2, 2>() = b * b.transpose() * dt;
  m.bottomRightCorner<2, 2>() = a.transpose() * dt;
  Eigen::Matrix4d e = m.exp();
  SecondOrder f;
  f.phi = e.bottomRightCorner<2, 2>().transpose();
  Eigen::Matrix2d qd = f.phi * e.topRightCorner<2, 2>();
  qd = 0.5 * (qd + qd.transpose()).eval();
  // Stationary covariance of the discrete system, P = Phi P Phi' + Qd, solved
  // directly: (I - Phi (x) Phi) vec(P) = vec(Qd).
  Eigen::Matrix4d kron;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) kron.block<2, 2>(2 * i, 2 * j) = f.phi(i, j) * f.phi;
  Eigen::Vector4d vec_q(qd(0, 0), qd(1, 0), qd(0, 1), qd(1, 1));
  Eigen::Vector4d vec_p = (Eigen::Matrix4d::Identity() - kron).partialPivLu().solve(vec_q);
  Eigen::Matrix2d p;
  p << vec_p[0], vec_p[2], vec_p[1], vec_p[3];
  p = 0.5 * (p + p.transpose()).eval();
  f.stationary_chol = Eigen::LLT<Eigen::Matrix2d>(p).matrixL();
  f.stationary_cov = p;
  const double var = (c * p * c.transpose())(0, 0);
  f.c = c * (sigma / std::sqrt(var));
  f.noise_chol = Eigen::LLT<Eigen::Matrix2d>(qd).matrixL();
  return f;
}

double DrydenTurbulence::StepSecondOrder(SecondOrder* f) {
  Eigen::Vector2d n(normal_(rng_), normal_(rng_));
  f->x = f->phi * f->x + f->noise_chol * n;
  return (f->c * f->x)(0, 0);
}

double DrydenTurbulence::Autocorrelation(int axis, int lag) const {
  AEROID_CHECK(axis >= 0 && axis < 3 && lag >= 0);
  if (axis == 0) return scales_.sigma_u * scales_.sigma_u * std::pow(a_u_, lag);
  const SecondOrder& f = axis == 1 ? v_ : w_;
  Eigen::Matrix2d phi_k = Eigen::Matrix2d::Identity();
  for (int i = 0; i < lag; ++i) phi_k = phi_k * f.phi;
  return (f.c * phi_k * f.stationary_cov * f.c.transpose())(0, 0);
}

Eigen::Vector3d DrydenTurbulence::Next() {
  x_u_ = a_u_ * x_u_ + b_u_ * normal_(rng_);
  const double gv = StepSecondOrder(&v_);
  const double gw = StepSecondOrder(&w_);
  return {x_u_, gv, gw};
}

}  // namespace aeroid
