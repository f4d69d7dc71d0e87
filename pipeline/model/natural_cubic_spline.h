// A natural cubic spline through values at fixed knots, written as a fixed
// linear map from the knot values to the spline value: value(x) = sum_i
// w_i(x) * c_i. The knot values c are the identified parameters of the
// incremental model, so the weights w(x) and their slopes dw/dx are all a
// term needs: the model is linear in c and its x-derivative is sum_i
// dw_i/dx * c_i. The natural end conditions (zero second derivative at the
// first and last knot) fix the map; it is solved once per knot set.
//
//   NaturalCubicSpline s({0.0, 0.1, 0.3, 0.5});
//   double w[4], dw[4];
//   s.Weights(0.2, Extrapolation::kClamp, w, dw);   // value = w . c
//
// Outside the knot range a spline either holds its end value (kClamp: the
// safe choice for simulation, an increment identified inside the flown
// envelope does not grow outside it) or continues as a straight line with the
// end slope (kLinear).
#pragma once

#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace aeroid {

enum class Extrapolation { kClamp, kLinear };

// "clamp" / "linear".
std::string_view ExtrapolationName(Extrapolation e);
std::optional<Extrapolation> FindExtrapolation(std::string_view name);

class NaturalCubicSpline {
 public:
  // `knots` strictly increasing, at least two (two knots give a straight
  // line). Callers validate user input first; a violation here is a bug.
  explicit NaturalCubicSpline(std::vector<double> knots);

  int size() const { return static_cast<int>(knots_.size()); }
  const std::vector<double>& knots() const { return knots_; }

  // Writes size() basis weights w_i(x) and slopes dw_i/dx. At a knot the
  // weights are the unit vector of that knot; with kClamp the slopes are zero
  // outside the knot range. A NaN x gives NaN weights.
  void Weights(double x, Extrapolation extrapolation, double* w, double* dw_dx) const;

  // Value and (optionally) slope of the spline through `values` at x.
  double Evaluate(std::span<const double> values, double x, Extrapolation extrapolation,
                  double* d_dx = nullptr) const;

  // The natural-spline second derivatives at the knots are m = S * c; this is
  // S(row, col) (rows 0 and size()-1 are zero).
  double SecondDerivativeMap(int row, int col) const { return map_[row * size() + col]; }

 private:
  // Weights inside [knots.front(), knots.back()].
  void InteriorWeights(double x, double* w, double* dw_dx) const;

  std::vector<double> knots_;
  std::vector<double> map_;  // size() x size(), row-major
};

}  // namespace aeroid
