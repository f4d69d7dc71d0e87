// The estimates' bias from the data's own noise, estimated by adding that
// noise once more and seeing where the estimates go, and removed from them.
//
// The simple filter corrects its states toward the measured ones at every
// sample, so the measurement noise enters the states the next predictions
// start from, and the fit is biased the way a regression on noisy
// regressors is. On the F-16 demo archive in calm air at the demo's noise
// levels, ten noise realisations put the alpha vane's delay 4.3 ms early
// on average (1.7 of its coloured bounds) and the beta vane's 1.6 ms; noise
// on the inputs alone moved neither on average (BENCHMARKS.md, "The
// aerodynamic mode's noise bias"). Such a bias grows with the noise
// variance; simulation-extrapolation (SIMEX: Cook and Stefanski, JASA 89,
// 1994) measures it from the data. Refitted with as much noise again
// (variance doubled), the estimates move by about the bias once more; the
// linear extrapolation back to no noise subtracts that move. Here in one
// Gauss-Newton step from the converged estimate theta_hat:
//
//   d(e)  = the Gauss-Newton step from theta_hat on the data with noise e
//           added to the measured inputs and outputs (each at its level
//           estimated from the data), the locals eliminated;
//   bias  = mean over antithetic pairs (e, -e) of (d(e) + d(-e)) / 2: the
//           part of the step linear in e (zero mean, the scatter the bounds
//           count) cancels within a pair, the bias (quadratic in e) stays;
//   theta = theta_hat - bias.
//
// The pairs' scatter over their number is the bias estimate's own
// covariance, counted in the bounds (two pairs at least).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "estimation/multi_maneuver_lm.h"

namespace aeroid {

struct NoiseBias {
  int pairs = 0;                       // antithetic pairs used (0: nothing estimated)
  Eigen::VectorXd global;              // bias of each global (0 for fixed ones)
  std::vector<Eigen::VectorXd> local;  // per maneuver, of its locals
  Eigen::MatrixXd covariance;          // of `global`: the pairs' scatter / pairs
  std::string message;                 // why nothing was estimated, if so
};

// The bias at `estimate` (converged at the problem's current settings)
// from `pairs` antithetic pairs of MultiManeuverProblem::EvaluateWithAddedNoise,
// draws 0 .. pairs - 1. Each pair costs two evaluations of every maneuver
// with Jacobians. Nothing is estimated (pairs = 0 in the result, and
// `message` says why) when pairs is 0, the problem cannot add noise, or a
// maneuver diverges with it.
NoiseBias EstimateNoiseBias(const MultiManeuverProblem& problem,
                            const MultiManeuverEstimate& estimate, int pairs, int num_threads);

}  // namespace aeroid
