// The truth of an identified spline knot when the model structure is not the
// truth's: the truth increment's own value at that knot. A knot's parameter
// is the value there of its term's spline, the coefficient's part that goes
// with the term's multiplier, so it can be graded against the sum of the
// truth's terms of the same coefficient and multiplier evaluated at the same
// point. This grades the general subsonic preset's CL.alpha_mach[2,3]
// against a truth in CL.alpha (the truth's CL.alpha spline at the knot's
// alpha; the truth does not vary with Mach), and its CL.de[1] against 0 (the
// truth has no CL term on delta_e).
//
//   std::string why;
//   if (auto t = TruthAtKnot(identified, j, truth, &why)) ... else why says why not
#pragma once

#include <optional>
#include <string>

#include "model/increment_model.h"

namespace aeroid {

// The truth of parameter `j` of `identified`, or nullopt with `why` when it
// has none: the two structures' reference geometries differ, either has a
// Mach switch (regimes), the identified model has more than one term of that
// coefficient and multiplier (a knot is then not the sum's value), or a
// truth term of that coefficient and multiplier varies with a variable the
// knot does not fix. Multipliers are the same when their factors are
// (variables and powers); a constant scale is taken into account.
std::optional<double> TruthAtKnot(const IncrementModel& identified, int j,
                                  const IncrementModel& truth, std::string* why);

}  // namespace aeroid
