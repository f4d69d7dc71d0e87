// Reads an Options struct (core/options.h) from a TOML table: config keys are
// exactly the field names; an unknown key, a wrong type or an Options that
// fails IsValid() is an InputError naming the file, line and key.
//   toml::table config = ParseTomlFile("workflow.toml");
//   IngestOptions options;
//   ReadOptionsToml(*config["ingest"].as_table(), "workflow.toml [ingest]", &options);
#pragma once

#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/error.h"
#include "core/options.h"

namespace aeroid {

// Parses a TOML file; a syntax error is an InputError with file:line:column.
toml::table ParseTomlFile(const std::string& path);
toml::table ParseTomlString(const std::string& text, const std::string& where);

// "file:line" of a TOML node, for messages.
std::string TomlWhere(const std::string& where, const toml::node& node);

namespace internal {
void ReadTomlValue(const toml::node& n, const std::string& where, bool* out);
void ReadTomlValue(const toml::node& n, const std::string& where, int* out);
void ReadTomlValue(const toml::node& n, const std::string& where, double* out);
void ReadTomlValue(const toml::node& n, const std::string& where, std::string* out);
void ReadTomlValue(const toml::node& n, const std::string& where, std::vector<double>* out);
void ReadTomlValue(const toml::node& n, const std::string& where, std::vector<std::string>* out);

struct TomlFieldReader {
  const toml::table& table;
  const std::string& where;
  std::set<std::string> known;
  template <typename T>
  void operator()(const char* name, T& value, const char*, const char*) {
    known.insert(name);
    if (const toml::node* n = table.get(name))
      ReadTomlValue(*n, TomlWhere(where, *n) + " key '" + name + "'", &value);
  }
};
}  // namespace internal

template <typename Options>
void ReadOptionsToml(const toml::table& table, const std::string& where, Options* options) {
  internal::TomlFieldReader reader{table, where, {}};
  options->VisitFields(reader);
  for (const auto& [key, node] : table) {
    if (!reader.known.count(std::string(key.str()))) {
      std::string list;
      for (const auto& k : reader.known) list += (list.empty() ? "" : ", ") + k;
      throw InputError(TomlWhere(where, node), "unknown key '" + std::string(key.str()) + "'",
                       "Known keys here: " + list);
    }
  }
  std::string error;
  if (!options->IsValid(&error)) throw InputError(where, error, "Fix this value in the config");
}

}  // namespace aeroid
