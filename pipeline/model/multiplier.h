// The multiplier of an incremental-model term: a constant times a product of
// variables to integer powers, parsed from the model structure text.
//   "beta^2"        beta squared
//   "qbar*delta_a"  dynamic pressure times aileron
//   "q*cbar/V0"     pitch rate times chord over reference speed (the classic
//                   dimensionless rate of linear-derivative models)
//   "qbar/1e4"      dynamic pressure in units of 10 kPa (parameter scaling)
// Factors are separated by '*' or '/'; each is a variable name
// (increment_variables.h) with an optional "^n" (n a non-zero integer), a
// number, or a reference constant S, b, cbar, V0 (folded into the scale at
// load). An empty text is the constant 1. A negative power of a variable
// that is zero gives inf (as the arithmetic says); use such powers only for
// variables that stay away from zero (airspeed, mach).
//   Multiplier m = Multiplier::Parse("qbar*delta_a", geometry, "f14.toml:41");
//   double value = m.Evaluate(vars, d_dfactor);
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "model/increment_variables.h"

namespace aeroid {

struct MultiplierFactor {
  IncrementVariable variable = IncrementVariable::kCount;
  int power = 0;
};

class Multiplier {
 public:
  static constexpr int kMaxFactors = 6;

  Multiplier() = default;  // the constant 1
  // Throws InputError naming `where` for an unknown name, a malformed power
  // or number, a reference constant the geometry does not give, or more than
  // kMaxFactors distinct variables. Repeated variables merge (beta*beta =
  // beta^2); factors whose powers cancel drop out.
  static Multiplier Parse(std::string_view text, const ReferenceGeometry& geometry,
                          const std::string& where);

  // The multiplier's value; d_dfactor[f] = d value / d variable of factor f.
  // A constant and a single variable to the first power (the linear
  // derivatives' "alpha", "q*cbar/V0") are answered inline, with the bits
  // of the general product: scale * x, and d = scale * 1 * 1.
  double Evaluate(const IncrementVariables& v,
                  std::array<double, kMaxFactors>* d_dfactor = nullptr) const {
    if (count_ == 0) return scale_;
    if (count_ == 1 && factors_[0].power == 1) {
      if (d_dfactor) (*d_dfactor)[0] = scale_;
      return scale_ * v[factors_[0].variable];
    }
    return EvaluateProduct(v, d_dfactor);
  }

  double scale() const { return scale_; }
  int factor_count() const { return count_; }
  const MultiplierFactor& factor(int i) const { return factors_[i]; }
  bool is_one() const { return count_ == 0 && scale_ == 1.0; }
  // The text it was parsed from (empty for the constant 1).
  const std::string& text() const { return text_; }

 private:
  // Evaluate's general form: any number of factors and powers.
  double EvaluateProduct(const IncrementVariables& v,
                         std::array<double, kMaxFactors>* d_dfactor) const;

  double scale_ = 1.0;
  int count_ = 0;
  std::array<MultiplierFactor, kMaxFactors> factors_{};
  std::string text_;
};

}  // namespace aeroid
