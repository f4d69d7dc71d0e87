// Noise levels of the kinematic filter: a start from the data alone, the
// innovations likelihood over all maneuvers, its maximisation over the
// measurement-noise and input-noise diagonals, and the channel weights W_j of
// the Eq. 5 cost.
//
// Likelihood: -ln L = 1/2 sum_k sum_i (v' S^-1 v + ln det S) (EKF innovations
// v, covariances S). Maximisation: coordinate-wise search (Brent's method,
// brent_minimise.h) on ln(rms) of each noise level (outputs, inputs, and the
// gust rms per axis when the filter has gust states), each bracketed to a
// factor 10 either side of its current value and started there, a few sweeps; the instrument parameters stay at their
// current values. Alternating this with Levenberg-Marquardt on the instrument
// parameters is the stage's outer loop.
#pragma once

#include <array>

#include "estimation/kinematic_problem.h"

namespace aeroid {

// Measurement noise from the difference-based estimate of each output channel
// (median over maneuvers), input noise likewise from the input channels,
// initial-state sigmas as given. Channels no maneuver has get 1.
KinematicNoise InitialKinematicNoise(const std::vector<KinematicData>& data,
                                     const std::array<double, kKinStates>& initial_sigma);

// Sum over maneuvers (in maneuver order) of the filter's -ln L at the
// problem's held parameters and `noise`; +inf if any maneuver diverges.
double KinematicNegLogLikelihood(const KinematicProblem& problem, const KinematicNoise& noise,
                                 int num_threads);

struct NoiseSearchOptions {
  int sweeps = 2;                  // passes over all noise levels, >= 1
  // Each level's search ends when ln(rms) is bracketed to about 2 tolerance
  // (2 %), or after this many filter runs of the archive, >= 1.
  double tolerance = 1e-2;
  int evaluations_per_level = 10;
  int num_threads = 0;             // 0 = all cores
};

struct NoiseSearchResult {
  KinematicNoise noise;
  double initial_nll = 0.0, final_nll = 0.0;
  int evaluations = 0;  // -ln L evaluations of the whole archive, the start's included
};

// Maximises the likelihood over output_rms (channels some maneuver has),
// input_rms and (with gust states) gust_rms, starting from problem.noise().
// Deterministic for any thread count.
NoiseSearchResult MaximiseNoiseLikelihood(const KinematicProblem& problem,
                                          const NoiseSearchOptions& options);

// W_j = sqrt(mean over all samples of all maneuvers of S_jj) at the problem's
// held parameters and noise: the innovation rms the filter expects. Channels
// no maneuver has keep weight 1.
std::array<double, kKinOutputs> InnovationWeights(const KinematicProblem& problem, int num_threads);
// The same for the force pseudo-measurements (z, y), 1 where none is used.
std::array<double, 2> ForceInnovationWeights(const KinematicProblem& problem, int num_threads);

}  // namespace aeroid
