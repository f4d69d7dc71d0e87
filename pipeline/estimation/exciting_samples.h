// Which global parameters the archive's data excite, sample by sample: the
// estimate stage holds a knot no maneuver reaches at its start value
// instead of estimating its neighbours' extrapolation.
//   const std::vector<long> n = CountExcitingSamples(problem, 2);
#pragma once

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

}  // namespace aeroid
