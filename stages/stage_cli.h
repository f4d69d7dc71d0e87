// The one command-line interface of the stage executables, made from the
// stage's Options field visitor (core/options.h): every field is a flag of
// the same name as its config key (--max_iterations; the dashed spelling
// --max-iterations is accepted too), with its documentation, unit and
// default in --help; the positional arguments fill the stage's input list;
// --config FILE reads the file's [<stage>] table (and `aircraft`; the old
// name of a renamed option, Options::kRenamedKeys, is read with a note, and
// stays a flag of it); flags
// given override the config; the result is validated by the Options' own
// IsValid. --version prints the aeroid version. Exit codes (stages/batch.h):
// 0 ok, 1 some inputs failed, 2 bad usage, 3 bad input.
//   int main(int argc, char** argv) {
//     StageCli<KinematicOptions> cli({"kinematic", "aeroid-kinematic: ...", "maneuvers"});
//     if (int code; !cli.Parse(argc, argv, &code)) return code;
//     return StageMain("aeroid-kinematic", [&] {
//       const KinematicOptions o = cli.Resolve();
//       ...; return kExitOk;
//     });
//   }
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/version.h"
#include "core/options.h"
#include "io/options_toml.h"
#include "stages/batch.h"

namespace aeroid {

struct StageCliSpec {
  std::string stage;        // config table and messages: "kinematic"
  std::string description;  // the --help title
  std::string positional;   // field filled by the positional arguments ("inputs" of ingest, "maneuvers")
  bool aircraft = false;    // also --aircraft / `aircraft = "..."` in the config
  // Extra spellings of a field's flag, kept from earlier versions: {"output", "-o"}.
  std::multimap<std::string, std::string> aliases;
};

// Runs a stage main's body (with glibc's allocator told to keep its memory:
// a stage is a short process); an InputError is printed as "<program>: ..." and
// gives exit code 3 (bad input).
int StageMain(const std::string& program, const std::function<int()>& body);

template <typename Options>
class StageCli {
 public:
  explicit StageCli(StageCliSpec spec) : spec_(std::move(spec)), app_(spec_.description) {
    app_.set_version_flag("--version", std::string(kAeroidVersion));
    app_.add_option("--config", config_,
                    "workflow TOML: its [" + spec_.stage + "] table gives the options" +
                        (spec_.aircraft ? " (and aircraft = \"...\")" : ""));
    if (spec_.aircraft)
      app_.add_option("--aircraft", aircraft_, "aircraft config (TOML, schemas/aircraft.md)");
    Registrar r{this};
    flags_.VisitFields(r);
  }

  CLI::App& app() { return app_; }

  // False when the program should exit now with *exit_code: --help or
  // --version (0), or a usage error (2, the message printed).
  bool Parse(int argc, char** argv, int* exit_code) {
    try {
      app_.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      *exit_code = app_.exit(e) == 0 ? kExitOk : kExitBadUsage;
      return false;
    }
    return true;
  }

  // Defaults, then the config's table, then the flags given; validated.
  // InputError for a bad config or value (naming the file, line, key or flag).
  Options Resolve() {
    Options options;
    if (!config_.empty()) {
      const toml::table t = ParseTomlFile(config_);
      const toml::table* table = t[spec_.stage].as_table();
      if (!table)
        throw InputError(config_, "no [" + spec_.stage + "] table",
                         "Add one, or leave out --config");
      const std::string where = config_ + " [" + spec_.stage + "]";
      Options from_config;
      // The config's values only; validated once the flags are in. Old
      // names of renamed keys are read, with a note.
      internal::TomlFieldReader reader{*table, where, {}, RenamedKeysOf<Options>(*table, where)};
      from_config.VisitFields(reader);
      for (const auto& [key, node] : *table)
        if (!reader.known.count(std::string(key.str())))
          throw InputError(TomlWhere(config_, node), "unknown key '" + std::string(key.str()) + "'",
                           "The keys are the option names aeroid-" + spec_.stage + " --help lists");
      options = from_config;
      if (spec_.aircraft && aircraft_.empty()) {
        if (const toml::node* a = t.get("aircraft")) {
          if (!a->is_string())
            throw InputError(TomlWhere(config_, *a), "'aircraft' must be a string (a TOML path)");
          aircraft_ = *a->value<std::string>();
        }
      }
    }
    Copier c{this, 0};
    options.VisitFields(c);
    std::string error;
    if (!options.IsValid(&error))
      throw InputError(config_.empty() ? "command line" : config_ + " with the command line",
                       error, "Fix the value (aeroid-" + spec_.stage + " --help)");
    return options;
  }

  // The aircraft config (--aircraft, or the config's `aircraft`), after Resolve.
  const std::string& aircraft() const { return aircraft_; }

 private:
  struct Registrar {
    StageCli* cli;
    template <typename T>
    void operator()(const char* name, T& value, const char* doc, const char* unit) {
      std::string names = std::string("--") + name;
      std::string dashed = name;
      for (char& ch : dashed)
        if (ch == '_') ch = '-';
      if (dashed != name) names += ",--" + dashed;
      auto [lo, hi] = cli->spec_.aliases.equal_range(name);
      for (auto it = lo; it != hi; ++it) names += "," + it->second;
      // The old names of a renamed option stay flags of it.
      if constexpr (requires { Options::kRenamedKeys; })
        for (const RenamedKey& k : Options::kRenamedKeys)
          if (std::string(k.new_name) == name) names += std::string(",--") + k.old_name;
      if (cli->spec_.positional == name) names = std::string(name) + "," + names;
      std::string help = doc;
      if (*unit && std::string(unit) != "1") help += " [" + std::string(unit) + "]";
      help += " (default: " + FormatOptionValue(value) + ")";
      if constexpr (std::is_same_v<T, bool>) help += "; --" + std::string(name) + "=false turns it off";
      CLI::Option* o;
      if constexpr (std::is_same_v<T, bool>)
        o = cli->app_.add_flag(names, value, help);
      else
        o = cli->app_.add_option(names, value, help);
      cli->given_.push_back(o);
      cli->pointers_.push_back(&value);
    }
  };
  struct Copier {
    StageCli* cli;
    size_t i;
    template <typename T>
    void operator()(const char*, T& value, const char*, const char*) {
      if (cli->given_[i]->count() > 0) value = *static_cast<const T*>(cli->pointers_[i]);
      ++i;
    }
  };

  StageCliSpec spec_;
  CLI::App app_;
  Options flags_;  // what the flags parse into
  std::string config_, aircraft_;
  std::vector<CLI::Option*> given_;  // per field, in visit order
  std::vector<const void*> pointers_;
};

}  // namespace aeroid
