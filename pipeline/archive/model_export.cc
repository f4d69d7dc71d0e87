// Exporting an archived model version (see model_export.h).
#include "archive/model_export.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "archive/c_export.h"
#include "archive/daveml_total.h"
#include "core/error.h"
#include "core/sha256.h"
#include "estimation/model_artifact.h"
#include "io/artifact_atomic.h"
#include "model/aircraft_config.h"
#include "model/model_structure.h"

namespace aeroid {
namespace {

namespace fs = std::filesystem;

void WriteTextAtomically(const std::string& path, const std::string& text) {
  const std::string temp = TemporaryPathFor(path);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(temp, ec);
      throw InputError(path, "cannot be written", "Check the folder exists and is writable");
    }
  }
  PublishFile(temp, path);
}

std::string Beside(const std::string& output, const std::string& name) {
  return (fs::path(output).parent_path() / name).string();
}

std::string Stem(const std::string& output) { return fs::path(output).stem().string(); }

}  // namespace

bool ExportOptions::IsValid(std::string* error) const {
  if (format != "daveml" && format != "c" && format != "structure") {
    *error = "format must be daveml, c or structure, not '" + format + "'";
    return false;
  }
  if (output.empty()) {
    *error = "output is empty: give the file to write";
    return false;
  }
  if (check_points < 1 || check_points > 10000) {
    *error = "check_points must be in 1..10000";
    return false;
  }
  return true;
}

std::string ExportSummary::BriefReport() const {
  std::string s = "export: " + termination;
  if (!message.empty()) s += " (" + message + ")";
  s += "\n";
  for (const std::string& f : files) s += "  wrote " + f + "\n";
  return s;
}

LoadedIncrement LoadIncrement(const std::string& artifact_path) {
  const ModelArtifact a = ReadModelArtifact(artifact_path);
  LoadedIncrement out{
      LoadModelStructureString(a.structure_toml, artifact_path + ":/structure"), {}, {}};
  out.values.assign(a.parameter_values.data(),
                    a.parameter_values.data() + a.parameter_values.size());
  if (static_cast<int>(out.values.size()) != out.model.parameter_count())
    throw InputError(artifact_path, "its structure and parameter values differ in size",
                     "The file is damaged; run the estimate stage again");
  for (size_t j = 0; j < out.values.size(); ++j)
    if (!std::isfinite(out.values[j]))
      throw InputError(artifact_path + ":/parameters/values",
                       "parameter '" + out.model.parameter_names()[j] + "' is not finite",
                       "A model with NaN or Inf values cannot be exported; estimate it again");
  out.program = BuildIncrementProgram(out.model, out.values);
  return out;
}

std::mt19937_64 VersionRng(const ModelVersion& version) {
  return std::mt19937_64(std::stoull(version.id.substr(0, 15), nullptr, 16));
}

std::vector<double> EnvelopePoint(const ModelVersion& version,
                                  const std::vector<IncrementVariable>& variables,
                                  std::mt19937_64* rng) {
  std::vector<double> x;
  for (IncrementVariable v : variables) {
    const std::string name(VariableInfo(v).name);
    double lo = 0.0, hi = 0.0;
    bool found = false;
    for (const EnvelopeRange& r : version.envelope)
      if (r.variable == name) {
        lo = r.min;
        hi = r.max;
        found = true;
      }
    if (!found)
      throw InputError(version.id, "has no envelope range for '" + name + "'",
                       "Register the model again with this aeroid (aeroid models register)");
    x.push_back(std::uniform_real_distribution<double>(lo, hi)(*rng));
  }
  return x;
}

ExportHeader VersionHeader(const ModelVersion& v, const std::string& title) {
  ExportHeader h;
  h.title = title;
  h.file_version = v.id;
  h.creation_date = v.created_utc.substr(0, 10);
  std::string d;
  d += "Identified by aeroid (" + v.tool_version + "), stage " + v.stage + ".\n";
  d += "model version: " + v.id + "\n";
  d += "parent version: " + (v.parent.empty() ? std::string("none") : v.parent) + "\n";
  d += "aircraft: " + v.aircraft + "; structure: " + v.structure_name + "\n";
  d += "registered: " + v.created_utc + "; artifact: " + v.source_path + "\n";
  d += "options sha256: " + v.options_sha256 + "\n";
  for (const VersionInput& in : v.inputs)
    d += in.role + " " + in.path + " sha256 " + in.sha256 + "\n";
  if (v.metrics.empty()) {
    d += "validation: none recorded\n";
  } else {
    d += "validation " + v.metrics_source + " (held-out maneuvers, identified model):\n";
    for (const VersionMetric& m : v.metrics)
      if (m.name.rfind("held_out.", 0) == 0 && m.name.size() > 6 &&
          (m.name.ends_with(".theil") || m.name.ends_with(".improvement")))
        d += "  " + m.name + " = " + ExactDecimal(m.value) + "\n";
  }
  d += "Units: SI inputs; coefficients dimensionless, body axes (x forward, y right, z down).";
  h.description = d;
  return h;
}

ExportSummary ExportModelVersion(const ModelArchive& archive, const ModelVersion& version,
                                 const ExportOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("aeroid models export", error);
  const std::string artifact = archive.ModelPath(version.id);
  ExportSummary s;
  if (options.format == "structure") {
    const ModelArtifact a = ReadModelArtifact(artifact);
    WriteTextAtomically(options.output, a.structure_toml);
    s.files.push_back(options.output);
    s.message =
        "estimating from this structure records " + version.id.substr(0, 12) + " as the parent";
    return s;
  }
  const LoadedIncrement inc = LoadIncrement(artifact);
  std::mt19937_64 rng = VersionRng(version);
  std::vector<ExportShot> shots;
  for (int k = 0; k < options.check_points; ++k) {
    const std::vector<double> x = EnvelopePoint(version, inc.program.variables, &rng);
    const std::array<double, 6> c =
        EvaluateIncrementBody(inc.model, inc.values, inc.program.variables, x);
    ExportShot shot{"aeroid check " + std::to_string(k + 1), {}, {}};
    for (size_t i = 0; i < x.size(); ++i)
      shot.inputs.push_back({inc.program.program.inputs[i].standard_name,
                             inc.program.program.inputs[i].daveml_units, x[i]});
    for (int i = 0; i < 6; ++i)
      shot.outputs.push_back({inc.program.program.output_standard_names[i], "nd", c[i]});
    shots.push_back(std::move(shot));
  }
  const std::string title = "aeroid increment " + version.id.substr(0, 12) + " (" +
                            version.aircraft + ", " + version.structure_name + ")";
  if (options.format == "c") {
    std::string symbol = Stem(options.output);
    for (char& c : symbol)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) c = '_';
    if (!IsProgramIdentifier(symbol)) symbol = "aeroid_" + symbol;
    const CExport c = IncrementC(inc.program.program, VersionHeader(version, title), symbol, shots);
    for (const auto& [name, text] :
         {std::pair{c.header_name, c.header}, std::pair{c.source_name, c.source},
          std::pair{c.test_name, c.test}}) {
      WriteTextAtomically(Beside(options.output, name), text);
      s.files.push_back(Beside(options.output, name));
    }
    return s;
  }
  const std::string increment_path =
      Beside(options.output, Stem(options.output) + "_increment.dml");
  WriteTextAtomically(increment_path,
                      IncrementDaveMl(inc.program.program, VersionHeader(version, title), shots));
  // The total model needs the aircraft's DAVE-ML baseline, as estimated with.
  const ModelArtifact a = ReadModelArtifact(artifact);
  const std::string aircraft = options.aircraft.empty() ? a.aircraft_source : options.aircraft;
  std::string recorded;
  for (const VersionInput& in : version.inputs)
    if (in.role == "aircraft") recorded = in.sha256;
  if (aircraft.empty() || !fs::exists(aircraft)) {
    s.termination = "increment_only";
    s.message = "aircraft config '" + aircraft + "' not found: give --aircraft for the total model";
  } else if (!recorded.empty() && Sha256OfFile(aircraft) != recorded) {
    throw InputError(aircraft,
                     "is not the aircraft config the model was estimated with "
                     "(its SHA-256 differs from the recorded one)",
                     "Give that config with --aircraft (aeroid models show lists its hash)");
  } else {
    const Aircraft ac = LoadAircraftConfig(aircraft);
    TotalDaveMlResult total =
        TotalDaveMl(ac, inc, version, VersionHeader(version, ""), options.check_points);
    if (total.xml.empty()) {
      s.termination = "increment_only";
      s.message = total.why_not;
    } else {
      WriteTextAtomically(options.output, total.xml);
      s.files.push_back(options.output);
    }
  }
  s.files.push_back(increment_path);
  return s;
}

}  // namespace aeroid
