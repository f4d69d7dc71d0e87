// TOML parsing and typed value reading for ReadOptionsToml (see options_toml.h).
#include "io/options_toml.h"

#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/progress.h"

namespace aeroid {

namespace {

// toml++ builds the tables of a dotted key (a.b.c = 1, [a.b.c]) by
// recursion, one level per dot, and overflowed the stack at ~100,000 levels
// (a 200 KB file, a deep input tried beside the fuzzing); its own limit
// covers nested arrays and inline tables only. So before parsing, the dots
// of each dotted key are counted: outside strings and comments, the run of
// bare-key characters, quoted parts, blanks and dots between two other
// characters. A float or a date has at most one dot.
constexpr int kMaxKeyDepth = 64;

void CheckKeyDepth(const std::string& text, const std::string& where) {
  int dots = 0, line = 1;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"' || c == '\'') {  // a string: skipped whole, part of the run
      const bool multi = text.compare(i, 3, std::string(3, c)) == 0;
      const size_t start = i;
      i += multi ? 3 : 1;
      while (i < text.size()) {
        if (text[i] == '\n') ++line;
        if (c == '"' && text[i] == '\\') {
          i += 2;
          continue;
        }
        if (text[i] == c && (!multi || text.compare(i, 3, std::string(3, c)) == 0)) break;
        if (!multi && text[i] == '\n') break;
        ++i;
      }
      if (multi && i < text.size()) i += 2;
      if (multi && i > start + 6) dots = 0;  // a multi-line string is a value, not a key
      continue;
    }
    if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
      dots = 0;
      ++line;
      continue;
    }
    if (c == '.') {
      if (++dots > kMaxKeyDepth)
        throw InputError(where + ":" + std::to_string(line),
                         "a dotted key nests more than " + std::to_string(kMaxKeyDepth) +
                             " levels",
                         "aeroid's configs nest a few levels; check the file");
      continue;
    }
    const bool key_char = std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ||
                          c == ' ' || c == '\t';
    if (!key_char) dots = 0;
    if (c == '\n') ++line;
  }
}

}  // namespace

toml::table ParseTomlString(const std::string& text, const std::string& where) {
  CheckKeyDepth(text, where);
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

void NoteRenamedKey(const std::string& where, const RenamedKey& key) {
  ProgressLine("note: " + where + ": '" + key.old_name + "' is the old name of '" + key.new_name +
               "'; read as '" + key.new_name + "' (rename it, the old name will go)");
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
