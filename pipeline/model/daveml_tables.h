// Breakpoint searches and table interpolation for the DAVE-ML plan, with the
// derivative with respect to each table input.
//
// Search convention: x in [bp[i], bp[i+1]) uses interval i, so at an interior
// breakpoint the derivative is the right-hand one; at the last breakpoint it
// is the left-hand (inside) one. Outside the limits the input is held (the
// min/max attributes, or the end breakpoints when extrapolate is "neither")
// and its derivative is zero; where extrapolation is allowed the end interval
// is continued linearly (cubic splines continue with their end slope).
// Per dimension: linear, discrete (nearest, midpoint up), floor (value at the
// largest breakpoint <= x), ceiling (smallest breakpoint >= x) - the last three
// are piecewise constant with zero derivative - and natural cubic spline (1-D
// tables only).
#pragma once

#include <vector>

#include "model/daveml_plan.h"

namespace aeroid {

SearchResult SearchBreakpoints(const PlanSearch& search, double x);

// Value of `table` at the searched point; `grad` (may be null) receives
// d value / d x_d per dimension (x_d the searched input, file units).
double InterpolateTable(const DaveMlPlan& plan, const PlanTable& table,
                        const SearchResult* searches, double* grad);

// Second derivatives of the natural cubic spline through (x, y).
std::vector<double> NaturalSplineSecondDerivatives(const std::vector<double>& x,
                                                   const std::vector<double>& y);

// Largest table dimension the interpolation supports.
inline constexpr int kMaxTableDimensions = 10;

}  // namespace aeroid
