// Which global parameters the archive's data excite, sample by sample: the
// estimate stage holds a knot no maneuver reaches at its start value
// instead of estimating its neighbours' extrapolation. And the flown
// envelope of the spline inputs, and which knots lie beyond it: the
// structure stage keeps those with their term instead of letting the search
// hold one at zero, which bends the rest of its natural spline.
//   const std::vector<long> n = CountExcitingSamples(problem, 2);
//   const FlownEnvelope e = FindFlownEnvelope(problem, 0.005, 2);
//   const std::vector<bool> beyond = KnotsBeyondEnvelope(problem.model(), e);
#pragma once

#include <string>
#include <vector>

#include "estimation/aero_problem.h"

namespace aeroid {

// How many samples of the archive excite each global parameter (FilterColumns
// order): the flight condition computed directly from the measurements
// (h^-1, so independent of the model) lies in the parameter's knot support
// (between the knots either side of its own, or beyond an end knot; both
// inputs for a 2-D term) and the parameter's gradient d C / d theta is not
// zero there (a zero multiplier or an inactive regime does not excite it).
// Constants count every sample with a non-zero gradient, K_e every sample.
// A knot the maneuvers never reach gets 0: its value would be the
// extrapolation of its neighbours, not an estimate.
std::vector<long> CountExcitingSamples(const AeroProblem& problem, int num_threads);

// The range of each spline input variable that holds all but `tail_share` of
// the archive's samples at either end (the flight condition computed from the
// measurements, as above; SI). Only the variables some term's spline reads.
struct FlownEnvelope {
  double tail_share = 0.0;
  long samples = 0;
  std::vector<IncrementVariable> variables;
  std::vector<double> low, high;  // parallel to `variables`
  // "alpha -1.2 to 18.9 deg, mach 0.25 to 0.80" (display units).
  std::string Text() const;
};
// `tail_share` in [0, 0.5).
FlownEnvelope FindFlownEnvelope(const AeroProblem& problem, double tail_share, int num_threads);

// Per increment parameter (model order): a spline knot with a coordinate
// outside `envelope`'s range of its variable. A knot there has no data beyond
// it: its value is the spline's extrapolation of the data inside, and fixing
// it (at zero, say) moves the spline inside too. Constants: false.
std::vector<bool> KnotsBeyondEnvelope(const IncrementModel& model, const FlownEnvelope& envelope);

}  // namespace aeroid
