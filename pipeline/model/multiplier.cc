// Parsing and evaluation of term multipliers (see multiplier.h).
#include "model/multiplier.h"

#include <charconv>
#include <cmath>
#include <map>

#include "core/error.h"

namespace aeroid {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool ParseNumber(std::string_view s, double* out) {
  if (s.empty()) return false;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(*out);
}

bool ParseInt(std::string_view s, int* out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), *out);
  return !s.empty() && ec == std::errc() && ptr == s.data() + s.size();
}

double ReferenceConstant(std::string_view name, const ReferenceGeometry& g, bool* known) {
  *known = true;
  if (name == "S") return g.wing_area;
  if (name == "b") return g.span;
  if (name == "cbar") return g.chord;
  if (name == "V0") return g.reference_speed;
  *known = false;
  return 0.0;
}

std::string VariableList() {
  std::string s;
  for (const auto& info : IncrementVariableTable())
    s += (s.empty() ? "" : ", ") + std::string(info.name);
  return s;
}

}  // namespace

Multiplier Multiplier::Parse(std::string_view text, const ReferenceGeometry& geometry,
                             const std::string& where) {
  Multiplier m;
  m.text_ = std::string(Trim(text));
  const std::string context = "multiplier '" + m.text_ + "'";
  std::map<int, int> powers;  // variable index -> power, merged
  std::string_view rest = m.text_;
  if (rest.empty()) return m;
  bool divide = false;
  while (true) {
    const size_t op = rest.find_first_of("*/");
    const std::string_view token = Trim(rest.substr(0, op));
    if (token.empty())
      throw InputError(where, context + ": empty factor",
                       "Write factors separated by '*' or '/', e.g. \"qbar*delta_a\"");
    double number = 0.0;
    if (ParseNumber(token, &number)) {
      if (divide && number == 0.0)
        throw InputError(where, context + ": division by zero", "Fix the number");
      m.scale_ *= divide ? 1.0 / number : number;
    } else {
      const size_t caret = token.find('^');
      const std::string_view name = Trim(token.substr(0, caret));
      int power = 1;
      if (caret != std::string_view::npos &&
          (!ParseInt(Trim(token.substr(caret + 1)), &power) || power == 0))
        throw InputError(where, context + ": bad power in '" + std::string(token) + "'",
                         "Write a non-zero integer power, e.g. beta^2");
      if (divide) power = -power;
      bool is_constant = false;
      const double constant = ReferenceConstant(name, geometry, &is_constant);
      if (is_constant) {
        if (constant <= 0.0)
          throw InputError(where,
                           context + ": reference constant '" + std::string(name) +
                               "' is used but the [reference] table does not give it",
                           "Add it to [reference] (wing_area, span, chord, reference_speed)");
        m.scale_ *= std::pow(constant, power);
      } else if (auto v = FindIncrementVariable(name)) {
        powers[static_cast<int>(*v)] += power;
      } else {
        throw InputError(
            where, context + ": unknown variable '" + std::string(name) + "'",
            "Known variables: " + VariableList() + "; reference constants: S, b, cbar, V0");
      }
    }
    if (op == std::string_view::npos) break;
    divide = rest[op] == '/';
    rest = rest.substr(op + 1);
  }
  for (const auto& [index, power] : powers) {
    if (power == 0) continue;
    if (m.count_ == kMaxFactors)
      throw InputError(
          where, context + ": more than " + std::to_string(kMaxFactors) + " distinct variables",
          "Simplify the multiplier");
    m.factors_[m.count_++] = {static_cast<IncrementVariable>(index), power};
  }
  return m;
}

double Multiplier::EvaluateProduct(const IncrementVariables& v,
                                   std::array<double, kMaxFactors>* d_dfactor) const {
  std::array<double, kMaxFactors> term{};
  double value = scale_;
  for (int f = 0; f < count_; ++f) {
    const double x = v[factors_[f].variable];
    const int p = factors_[f].power;
    term[f] = p == 1 ? x : p == 2 ? x * x : std::pow(x, p);
    value *= term[f];
  }
  if (d_dfactor) {
    for (int f = 0; f < count_; ++f) {
      // Product of the other factors times p x^(p-1); written without
      // dividing by x so that x = 0 gives the right derivative.
      const double x = v[factors_[f].variable];
      const int p = factors_[f].power;
      double d = scale_ * p * (p == 1 ? 1.0 : p == 2 ? x : std::pow(x, p - 1));
      for (int g = 0; g < count_; ++g)
        if (g != f) d *= term[g];
      (*d_dfactor)[f] = d;
    }
  }
  return value;
}

}  // namespace aeroid
