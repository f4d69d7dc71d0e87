// TOML parsing and typed value reading for ReadOptionsToml (see options_toml.h).
#include "io/options_toml.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace aeroid {

toml::table ParseTomlString(const std::string& text, const std::string& where) {
  try {
    return toml::parse(text, where);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(where + ":" + std::to_string(b.line) + ":" + std::to_string(b.column),
                     "TOML syntax error: " + std::string(e.description()),
                     "Fix the syntax at that line");
  }
}

toml::table ParseTomlFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot open config file", "Check the path");
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseTomlString(ss.str(), path);
}

std::string TomlWhere(const std::string& where, const toml::node& node) {
  const auto& src = node.source();
  if (src.begin.line == 0) return where;
  std::string w = src.path ? std::string(*src.path) : where;
  return w + ":" + std::to_string(src.begin.line);
}

namespace internal {
namespace {
[[noreturn]] void TypeError(const std::string& where, const char* want) {
  throw InputError(where, std::string("expected ") + want, "Give a value of that type");
}
}  // namespace

void ReadTomlValue(const toml::node& n, const std::string& where, bool* out) {
  if (!n.is_boolean()) TypeError(where, "true or false");
  *out = n.as_boolean()->get();
}
void ReadTomlValue(const toml::node& n, const std::string& where, int* out) {
  if (!n.is_integer()) TypeError(where, "an integer");
  int64_t v = n.as_integer()->get();
  if (v < INT32_MIN || v > INT32_MAX) TypeError(where, "an integer in the 32-bit range");
  *out = static_cast<int>(v);
}
void ReadTomlValue(const toml::node& n, const std::string& where, double* out) {
  if (n.is_integer())
    *out = static_cast<double>(n.as_integer()->get());
  else if (n.is_floating_point())
    *out = n.as_floating_point()->get();
  else
    TypeError(where, "a number");
}
void ReadTomlValue(const toml::node& n, const std::string& where, std::string* out) {
  if (!n.is_string()) TypeError(where, "a string");
  *out = n.as_string()->get();
}
void ReadTomlValue(const toml::node& n, const std::string& where, std::vector<double>* out) {
  if (!n.is_array()) TypeError(where, "an array of numbers");
  out->clear();
  for (const auto& e : *n.as_array()) {
    double v;
    ReadTomlValue(e, where, &v);
    out->push_back(v);
  }
}
void ReadTomlValue(const toml::node& n, const std::string& where, std::vector<std::string>* out) {
  if (!n.is_array()) TypeError(where, "an array of strings");
  out->clear();
  for (const auto& e : *n.as_array()) {
    std::string v;
    ReadTomlValue(e, where, &v);
    out->push_back(v);
  }
}
}  // namespace internal

}  // namespace aeroid
