// Value formatting for the Options visitor (see options.h): TOML syntax,
// round-trip exact for doubles.
#include "core/options.h"

#include <fmt/format.h>
#include <cmath>

namespace aeroid {

std::string FormatOptionValue(bool v) { return v ? "true" : "false"; }
std::string FormatOptionValue(int v) { return std::to_string(v); }
std::string FormatOptionValue(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  std::string s = fmt::format("{}", v);  // shortest round-trip form
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}
std::string FormatOptionValue(const std::string& v) {
  std::string s = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') s += '\\';
    if (c == '\n') {
      s += "\\n";
      continue;
    }
    s += c;
  }
  return s + "\"";
}
std::string FormatOptionValue(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + FormatOptionValue(v[i]);
  return s + "]";
}
std::string FormatOptionValue(const std::vector<std::string>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + FormatOptionValue(v[i]);
  return s + "]";
}

}  // namespace aeroid
