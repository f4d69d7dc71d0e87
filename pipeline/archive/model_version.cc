// Model versions from artifacts, their diff, and validation metrics (see
// model_version.h).
#include "archive/model_version.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <utility>

#include "archive/increment_program.h"
#include "core/channels.h"
#include "core/error.h"
#include "core/sha256.h"
#include "core/version.h"
#include "estimation/model_artifact.h"
#include "io/artifact.h"
#include "io/maneuver_artifact.h"
#include "model/model_structure.h"

namespace aeroid {
namespace {

std::string NowUtc() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::ostringstream o;
  o << std::put_time(&tm, "%Y-%m-%dT%H:%M:%SZ");
  return o.str();
}

// The recorded range of each of `names` over the maneuver artifacts among
// `inputs` (+inf, -inf where no maneuver records it). Only those channels are
// read: a maneuver moved, deleted or damaged since the run is skipped, and
// the envelope uses the others.
std::vector<std::pair<double, double>> RecordedRanges(const std::vector<std::string>& names,
                                                      const std::vector<VersionInput>& inputs) {
  std::vector<std::pair<double, double>> range(
      names.size(),
      {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()});
  for (const VersionInput& in : inputs) {
    if (in.role != "maneuver") continue;
    std::vector<std::pair<double, double>> here = range;
    try {
      const ArtifactReader r(in.path, kManeuverSchema, kManeuverSchemaVersion);
      for (size_t k = 0; k < names.size(); ++k) {
        const std::string object = "/channels/" + names[k];
        if (!r.Has(object)) continue;
        const std::optional<ChannelInfo> channel = FindChannel(names[k]);
        if (!channel) continue;
        for (double x : r.ReadVector(object, std::string(channel->unit)))
          if (std::isfinite(x)) {
            here[k].first = std::min(here[k].first, x);
            here[k].second = std::max(here[k].second, x);
          }
      }
    } catch (const InputError&) {
      continue;
    }
    range = here;
  }
  return range;
}

std::vector<EnvelopeRange> Envelope(const IncrementModel& model,
                                    const std::vector<VersionInput>& inputs) {
  std::vector<EnvelopeRange> out;
  const std::vector<IncrementVariable> variables = IncrementInputVariables(model);
  std::vector<std::string> names;
  for (IncrementVariable v : variables) names.emplace_back(VariableInfo(v).name);
  const std::vector<std::pair<double, double>> recorded = RecordedRanges(names, inputs);
  for (size_t index = 0; index < variables.size(); ++index) {
    const IncrementVariable v = variables[index];
    const std::string& name = names[index];
    EnvelopeRange r{name, recorded[index].first, recorded[index].second, "maneuvers"};
    if (!(r.min <= r.max)) {
      r.source = "knots";
      for (int t = 0; t < model.term_count(); ++t)
        for (const SplineInput& in : model.term(t).inputs)
          if (in.variable == v) {
            r.min = std::min(r.min, in.knots.front());
            r.max = std::max(r.max, in.knots.back());
          }
    }
    if (!(r.min <= r.max)) {
      // Neither recorded nor splined: a plausible range so that checks
      // exercise the term (schemas/model_archive.md).
      r.source = "default";
      const std::string_view unit = VariableInfo(v).unit;
      if (v == IncrementVariable::kAirspeed) {
        r.min = 50.0;
        r.max = 300.0;
      } else if (v == IncrementVariable::kMach) {
        r.min = 0.2;
        r.max = 0.9;
      } else if (v == IncrementVariable::kQbar) {
        r.min = 2e3;
        r.max = 4e4;
      } else if (v == IncrementVariable::kGear) {
        r.min = 0.0;
        r.max = 1.0;
      } else if (unit == "rad/s") {
        r.min = -0.5;
        r.max = 0.5;
      } else {
        r.min = -0.1;
        r.max = 0.1;
      }
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace

std::string OptionsSha256(const Provenance& provenance) {
  std::string text;
  for (const OptionField& f : provenance.options) text += f.name + "=" + f.value + "\n";
  return Sha256Hex(text);
}

std::string OptionsSha256(const std::string& artifact_path) {
  return OptionsSha256(
      ArtifactReader(artifact_path, kModelSchema, kModelSchemaVersion, 1).ReadProvenance());
}

std::string FindParent(const ModelVersion& version, const ModelArchive& archive) {
  for (const VersionInput& in : version.inputs)
    if (in.role == "structure")
      if (auto parent = archive.FindByStructure(in.sha256)) return *parent;
  return "";
}

namespace {

ModelVersion VersionOf(const std::string& artifact_path, const ModelArtifact& a,
                       const Provenance& p, const std::string& sha256,
                       const std::string& tool_version, const ModelArchive* archive) {
  const IncrementModel model = LoadModelStructureString(a.structure_toml, artifact_path);
  ModelVersion v;
  v.id = sha256;
  v.aircraft = a.aircraft_name;
  v.structure_name = model.spec().name;
  v.created_utc = NowUtc();
  v.source_path = artifact_path;
  v.tool_version = tool_version;
  v.stage = p.stage;
  v.options_sha256 = OptionsSha256(p);
  v.structure_sha256 = Sha256Hex(a.structure_toml);
  v.parameters = static_cast<int>(a.parameter_names.size());
  v.estimates = static_cast<int>(a.estimate_names.size());
  v.summary = a.summary;
  for (const InputRecord& in : p.inputs) v.inputs.push_back({in.role, in.path, in.sha256});
  if (archive) v.parent = FindParent(v, *archive);
  v.envelope = Envelope(model, v.inputs);
  return v;
}

}  // namespace

ModelVersion MakeModelVersion(const std::string& artifact_path, const ModelArchive* archive) {
  // One open of the artifact for the model and its provenance.
  const ArtifactReader reader(artifact_path, kModelSchema, kModelSchemaVersion, 1);
  return VersionOf(artifact_path, ReadModelArtifact(reader), reader.ReadProvenance(),
                   Sha256OfFile(artifact_path), reader.aeroid_version(), archive);
}

ModelVersion MakeModelVersion(const std::string& artifact_path, const ModelArtifact& artifact,
                              const Provenance& provenance, const std::string& sha256,
                              const ModelArchive* archive) {
  return VersionOf(artifact_path, artifact, provenance, sha256, std::string(kAeroidVersion),
                   archive);
}

VersionDiff DiffVersions(const ModelVersion& va, const std::string& a_artifact,
                         const ModelVersion& vb, const std::string& b_artifact) {
  const ModelArtifact a = ReadModelArtifact(a_artifact), b = ReadModelArtifact(b_artifact);
  VersionDiff d;
  std::map<std::string, size_t> index;
  auto add = [&](const ModelArtifact& m, bool first) {
    for (size_t i = 0; i < m.estimate_names.size(); ++i) {
      const std::string& name = m.estimate_names[i];
      auto [it, fresh] = index.try_emplace(name, d.parameters.size());
      if (fresh) d.parameters.push_back(ParameterChange{name});
      ParameterChange& c = d.parameters[it->second];
      (first ? c.in_a : c.in_b) = true;
      (first ? c.value_a : c.value_b) = m.estimate_values[i];
      (first ? c.bound_a : c.bound_b) = m.crlb_colored[i];
    }
  };
  add(a, true);
  add(b, false);
  // A parameter estimated in one version only is compared with the other's
  // fixed value (its knot value in that version's structure).
  auto fixed = [](const ModelArtifact& m, const std::string& name, double* value) {
    for (size_t j = 0; j < m.parameter_names.size(); ++j)
      if (m.parameter_names[j] == name) *value = m.parameter_values[j];
  };
  for (ParameterChange& c : d.parameters) {
    if (!c.in_a) fixed(a, c.name, &c.value_a);
    if (!c.in_b) fixed(b, c.name, &c.value_b);
    c.change = c.value_b - c.value_a;
    c.combined_bound = std::hypot(std::isfinite(c.bound_a) ? c.bound_a : 0.0,
                                  std::isfinite(c.bound_b) ? c.bound_b : 0.0);
    c.ratio = c.combined_bound > 0
                  ? std::abs(c.change) / c.combined_bound
                  : (c.change == 0 ? 0.0 : std::numeric_limits<double>::infinity());
    if (c.in_a && c.in_b) {
      ++d.compared;
      d.within_one += c.ratio <= 1.0;
      d.within_two += c.ratio <= 2.0;
      d.within_three += c.ratio <= 3.0;
    }
  }
  std::map<std::string, MetricChange> metrics;
  for (const VersionMetric& m : va.metrics) {
    metrics[m.name].name = m.name;
    metrics[m.name].in_a = true;
    metrics[m.name].value_a = m.value;
  }
  for (const VersionMetric& m : vb.metrics) {
    metrics[m.name].name = m.name;
    metrics[m.name].in_b = true;
    metrics[m.name].value_b = m.value;
  }
  for (auto& [name, m] : metrics) d.metrics.push_back(m);
  return d;
}

namespace {
std::string Fmt(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}
}  // namespace

std::string VersionDiff::Report() const {
  std::ostringstream o;
  o << std::left << std::setw(30) << "parameter" << std::setw(16) << "a" << std::setw(16) << "b"
    << std::setw(14) << "change" << std::setw(14) << "bound"
    << "change/bound\n";
  const ParameterChange* worst = nullptr;
  for (const ParameterChange& c : parameters) {
    o << std::setw(30) << c.name << std::setw(16)
      << (c.in_a ? Fmt(c.value_a) : "(fixed " + Fmt(c.value_a) + ")") << std::setw(16)
      << (c.in_b ? Fmt(c.value_b) : "(fixed " + Fmt(c.value_b) + ")") << std::setw(14)
      << Fmt(c.change) << std::setw(14) << Fmt(c.combined_bound) << Fmt(c.ratio)
      << (c.in_a && c.in_b && c.ratio > 3.0 ? "  > 3 bounds" : "") << "\n";
    if (c.in_a && c.in_b && (!worst || c.ratio > worst->ratio)) worst = &c;
  }
  o << "estimated in both: " << compared << "; change within 1 combined bound: " << within_one
    << ", within 2: " << within_two << ", within 3: " << within_three;
  if (worst) o << "; largest " << worst->name << " at " << Fmt(worst->ratio) << " bounds";
  o << "\n";
  if (metrics.empty()) {
    o << "metrics: neither version is validated (aeroid models metrics VALIDATION.h5)\n";
  } else {
    o << std::setw(40) << "metric" << std::setw(16) << "a" << std::setw(16) << "b"
      << "change\n";
    for (const MetricChange& m : metrics)
      o << std::setw(40) << m.name << std::setw(16) << (m.in_a ? Fmt(m.value_a) : "-")
        << std::setw(16) << (m.in_b ? Fmt(m.value_b) : "-")
        << (m.in_a && m.in_b ? Fmt(m.value_b - m.value_a) : "-") << "\n";
  }
  return o.str();
}

ValidationMetrics ReadValidationMetrics(const std::string& path) {
  ValidationMetrics out;
  out.validation_sha256 = Sha256OfFile(path);
  ArtifactReader r(path, "aeroid.validation", 1);
  for (const InputRecord& in : r.ReadProvenance().inputs)
    if (in.role == "model") out.model_sha256 = in.sha256;
  if (out.model_sha256.empty())
    throw InputError(path, "its provenance names no identified model (role 'model')",
                     "Give a validation artifact of aeroid-validate --model");
  const std::vector<std::string> kind = r.ReadStrings("/groups/kind");
  const std::vector<int> held_out = r.ReadIntVector("/groups/held_out", "1");
  const std::vector<std::string> channels = r.ReadStrings("/channels/names");
  const std::vector<std::string> units = r.ReadStrings("/channels/units");
  for (size_t c = 0; c < channels.size(); ++c) {
    const std::string g = "/groups/model_1/" + channels[c];
    if (!r.Has(g)) continue;
    const std::vector<std::pair<std::string, std::string>> stats = {
        {"rms", units[c]}, {"theil", "1"}, {"r_squared", "1"}, {"improvement", "1"}};
    for (const auto& [stat, unit] : stats) {
      if (!r.Has(g + "/" + stat)) continue;
      const Eigen::VectorXd v = r.ReadVector(g + "/" + stat, unit);
      for (size_t k = 0; k < kind.size() && k < static_cast<size_t>(v.size()); ++k)
        if (kind[k] == "all" && std::isfinite(v[k]))
          out.metrics.push_back(
              {std::string(held_out[k] ? "held_out." : "training.") + channels[c] + "." + stat,
               v[k]});
    }
  }
  return out;
}

}  // namespace aeroid
