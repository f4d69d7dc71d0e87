// Dryden atmospheric turbulence (MIL-F-8785C), the process noise of the
// synthetic flight-test archive: gust velocities along body x, y, z with the
// Dryden spectra
//   H_u(s) = sigma_u sqrt(2 L_u / (pi V)) / (1 + L_u s / V)
//   H_v(s) = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) L_v s / V) / (1 + L_v s / V)^2  (likewise w)
// discretised exactly at the sample interval (Van Loan), so the samples have
// the Dryden autocorrelation and variance sigma^2 at any dt. Scale lengths and
// intensities follow MIL-F-8785C from altitude: above 2000 ft L = 1750 ft and
// sigma is isotropic; below 1000 ft L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2
// (ft), sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4;
// linear blend in between. The filters are built for one airspeed and
// altitude (the maneuver's trim point) and seeded, so a seed gives the same
// gusts on any machine and thread count.
//   DrydenTurbulence gusts(DrydenTurbulence::Intensity{1.5, 7.5}, 150.0, 3000.0, 0.05, seed);
//   Eigen::Vector3d gust_body = gusts.Next();   // m/s, once per sample
#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace aeroid {

class DrydenTurbulence {
 public:
  struct Intensity {
    double sigma_high_mps = 1.5;       // rms gust above 2000 ft (light: ~1.5, moderate: ~3)
    double wind_speed_20ft_mps = 7.5;  // W20, sets the low-altitude intensity
  };
  struct Scales {
    double sigma_u, sigma_v, sigma_w;     // m/s
    double length_u, length_v, length_w;  // m
  };
  // MIL-F-8785C scale lengths and intensities at an altitude (m).
  static Scales ScalesAt(const Intensity& intensity, double altitude_m);

  DrydenTurbulence(const Intensity& intensity, double airspeed_mps, double altitude_m, double dt_s,
                   uint64_t seed);
  DrydenTurbulence(const Scales& scales, double airspeed_mps, double dt_s, uint64_t seed);

  // Gust velocity (u, v, w) in body axes for the next sample, m/s.
  Eigen::Vector3d Next();
  const Scales& scales() const { return scales_; }
  // Autocorrelation E[g(t) g(t + lag dt)] of the discrete gust process on axis
  // 0, 1, 2 (u, v, w), from the filter itself: equals the Dryden
  // autocorrelation at the sample times, since the discretisation is exact.
  double Autocorrelation(int axis, int lag) const;

 private:
  struct SecondOrder {
    Eigen::Matrix2d phi;
    Eigen::Matrix2d noise_chol;       // lower Cholesky factor of the discrete noise covariance
    Eigen::Matrix2d stationary_chol;  // of the stationary state covariance (start state)
    Eigen::RowVector2d c;
    Eigen::Vector2d x = Eigen::Vector2d::Zero();
    Eigen::Matrix2d stationary_cov;
  };
  static SecondOrder MakeSecondOrder(double sigma, double length, double v, double dt);
  double StepSecondOrder(SecondOrder* f);

  Scales scales_;
  double a_u_ = 0.0, b_u_ = 0.0, x_u_ = 0.0;
  SecondOrder v_, w_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace aeroid
