// Reads an Options struct (core/options.h) from a TOML table: config keys are
// exactly the field names (and the old names of renamed ones, with a
// deprecation note); an unknown key, a wrong type or an Options that fails
// IsValid() is an InputError naming the file, line and key.
//   toml::table config = ParseTomlFile("workflow.toml");
//   IngestOptions options;
//   ReadOptionsToml(*config["ingest"].as_table(), "workflow.toml [ingest]", &options);
#pragma once

#include <map>
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "core/error.h"
#include "core/options.h"
#include "core/renamed_key.h"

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
  std::map<std::string, std::string> old_name_of = {};  // renamed keys: name now -> old name
  template <typename T>
  void operator()(const char* name, T& value, const char*, const char*) {
    known.insert(name);
    std::string key = name;
    const toml::node* n = table.get(name);
    if (const auto it = old_name_of.find(name); it != old_name_of.end()) {
      known.insert(it->second);
      if (!n && (n = table.get(it->second))) key = it->second;
    }
    if (n) ReadTomlValue(*n, TomlWhere(where, *n) + " key '" + key + "'", &value);
  }
};
}  // namespace internal

void NoteRenamedKey(const std::string& where, const RenamedKey& key);

// The renamed keys of Options (its kRenamedKeys) as name now -> old name,
// for TomlFieldReader; a deprecation note to the progress sink for each old
// name `table` uses, an InputError when it gives both spellings.
template <typename Options>
std::map<std::string, std::string> RenamedKeysOf(const toml::table& table,
                                                 const std::string& where) {
  std::map<std::string, std::string> old_name_of;
  if constexpr (requires { Options::kRenamedKeys; }) {
    for (const RenamedKey& k : Options::kRenamedKeys) {
      old_name_of[k.new_name] = k.old_name;
      const toml::node* old_node = table.get(k.old_name);
      if (!old_node) continue;
      if (table.contains(k.new_name))
        throw InputError(TomlWhere(where, *old_node),
                         std::string("both '") + k.old_name + "' and '" + k.new_name +
                             "' are given",
                         std::string("Keep '") + k.new_name + "' ('" + k.old_name +
                             "' is its old name)");
      NoteRenamedKey(TomlWhere(where, *old_node), k);
    }
  }
  return old_name_of;
}

template <typename Options>
void ReadOptionsToml(const toml::table& table, const std::string& where, Options* options) {
  internal::TomlFieldReader reader{table, where, {}, RenamedKeysOf<Options>(table, where)};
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
