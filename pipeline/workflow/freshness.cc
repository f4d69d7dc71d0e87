// Up-to-date checks of `aeroid run` (see freshness.h).
#include "workflow/freshness.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "core/error.h"
#include "core/sha256.h"
#include "core/version.h"
#include "io/artifact.h"
#include "io/artifact_atomic.h"

namespace aeroid {
namespace {

namespace fs = std::filesystem;

std::string Short(const std::string& value) {
  return value.size() <= 60 ? value : value.substr(0, 57) + "...";
}

}  // namespace

const std::string& FileHashes::Of(const std::string& path) {
  auto it = hashes_.find(path);
  if (it != hashes_.end()) return it->second;
  std::string sha;
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) {
    try {
      sha = Sha256OfFile(path);
    } catch (const InputError&) {
      sha.clear();
    }
  }
  return hashes_.emplace(path, std::move(sha)).first->second;
}

std::optional<CompletionRecord> ReadCompletionRecord(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error&) {
    return std::nullopt;
  }
  CompletionRecord r;
  r.unit = t["unit"].value_or(std::string());
  if (const toml::array* outs = t["output"].as_array()) {
    for (const toml::node& n : *outs) {
      const toml::table* o = n.as_table();
      if (!o) return std::nullopt;
      r.outputs.push_back({(*o)["path"].value_or(std::string()),
                           (*o)["sha256"].value_or(std::string())});
      if (r.outputs.back().path.empty()) return std::nullopt;
    }
  }
  if (const toml::array* ins = t["input"].as_array()) {
    for (const toml::node& n : *ins) {
      const toml::table* o = n.as_table();
      if (!o) return std::nullopt;
      r.inputs.push_back({(*o)["path"].value_or(std::string()),
                          (*o)["sha256"].value_or(std::string())});
    }
  }
  if (const toml::table* o = t["options"].as_table())
    for (const auto& [k, v] : *o) r.options.push_back({std::string(k.str()), "", v.value_or(std::string()), "", ""});
  if (const toml::array* f = t["failures"].as_array())
    for (const toml::node& n : *f) r.failures.push_back(n.value_or(std::string()));
  return r;
}

void WriteCompletionRecord(const std::string& path, const CompletionRecord& record) {
  fs::create_directories(fs::path(path).parent_path());
  toml::table t;
  t.insert("unit", record.unit);
  toml::array outputs;
  for (const OutputRecord& o : record.outputs)
    outputs.push_back(toml::table{{"path", o.path}, {"sha256", o.sha256}});
  t.insert("output", std::move(outputs));
  toml::array inputs;
  for (const OutputRecord& o : record.inputs)
    inputs.push_back(toml::table{{"path", o.path}, {"sha256", o.sha256}});
  t.insert("input", std::move(inputs));
  toml::table options;
  for (const OptionField& f : record.options) options.insert(f.name, f.value);
  t.insert("options", std::move(options));
  toml::array failures;
  for (const std::string& f : record.failures) failures.push_back(f);
  t.insert("failures", std::move(failures));
  std::ostringstream text;
  text << "# aeroid run: unit '" << record.unit
       << "' finished; the files it wrote and their SHA-256 (schemas/workflow.md)\n"
       << t << "\n";
  const std::string temp = TemporaryPathFor(path);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out << text.str();
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(temp, ec);
      throw InputError(path, "cannot write the completion record",
                       "Check that the output folder is writable and has free space");
    }
  }
  PublishFile(temp, path);
}

std::string RecordStaleReason(const CompletionRecord& record,
                              const std::vector<OptionField>& options, FileHashes* hashes) {
  std::map<std::string, std::string> recorded;
  for (const OptionField& f : record.options) recorded[f.name] = f.value;
  for (const OptionField& f : options) {
    auto it = recorded.find(f.name);
    if (it == recorded.end()) return "option '" + f.name + "' is new";
    if (it->second != f.value)
      return "option '" + f.name + "' changed (" + Short(it->second) + " -> " + Short(f.value) +
             ")";
    recorded.erase(it);
  }
  if (!recorded.empty()) return "option '" + recorded.begin()->first + "' is gone";
  for (const OutputRecord& o : record.outputs) {
    const std::string& sha = hashes->Of(o.path);
    if (sha.empty()) return "output " + o.path + " is missing";
    if (sha != o.sha256) return "output " + o.path + " changed since it was written";
  }
  for (const OutputRecord& in : record.inputs) {
    const std::string& sha = hashes->Of(in.path);
    if (sha.empty()) return "input " + in.path + " is gone";
    if (sha != in.sha256) return "input " + in.path + " changed";
  }
  return "";
}

std::string ProvenanceStaleReason(const std::string& artifact, const ExpectedProvenance& expected,
                                  FileHashes* hashes) {
  Provenance p;
  std::string version;
  try {
    ArtifactReader r(artifact, expected.schema, expected.schema_version);
    version = r.aeroid_version();
    p = r.ReadProvenance();
  } catch (const InputError& e) {
    return "output " + artifact + " is unreadable (" + e.problem() + ")";
  }
  if (version != kAeroidVersion)
    return "aeroid version changed (" + version + " -> " + kAeroidVersion + ")";
  bool aircraft_seen = expected.aircraft.empty();
  for (const InputRecord& in : p.inputs) {
    if (in.role == "aircraft") {
      if (in.path != expected.aircraft)
        return "aircraft config changed (" + in.path + " -> " + expected.aircraft + ")";
      aircraft_seen = true;
    }
    const std::string& sha = hashes->Of(in.path);
    if (sha.empty()) return in.role + " input " + in.path + " is gone";
    if (sha != in.sha256) return in.role + " input " + in.path + " changed";
  }
  if (!aircraft_seen) return "the artifact records no aircraft config (" + expected.aircraft + ")";
  return "";
}

}  // namespace aeroid
