// Resampling of flight-data channels onto a uniform time grid by linear
// interpolation, used by ingest when a file's sample intervals are not uniform
// (data-system jitter) or a gap is to be bridged.
//   Eigen::VectorXd grid = UniformGrid(t.front(), 0.025, n);
//   Eigen::VectorXd x_grid = InterpolateLinear(t, x, grid);
#pragma once

#include <span>

#include <Eigen/Core>

namespace aeroid {

// t0, t0 + dt, ..., t0 + (n-1) dt (each computed as t0 + k*dt, no accumulation).
Eigen::VectorXd UniformGrid(double t0, double dt, int n);

// Number of grid points of step dt that fit in [t_begin, t_end] (with a
// relative slack of 1e-9 dt so an end sample that falls on the grid counts).
int UniformGridSize(double t_begin, double t_end, double dt);

// Linear interpolation of samples x(t) (t strictly increasing) at the points
// `at` (any order); points outside [t.front(), t.back()] take the end values.
Eigen::VectorXd InterpolateLinear(std::span<const double> t, std::span<const double> x,
                                  const Eigen::VectorXd& at);

}  // namespace aeroid
