// The validation part artifact (schema "aeroid.validation_part" v1, layout in
// schemas/validation.md): one maneuver's simulation with every model, as
// `aeroid run` keeps it per maneuver, written and read back bit for bit so
// that the combined validation assembled from parts is the one-shot's.
#include <fmt/format.h>

#include "core/channels.h"
#include "core/error.h"
#include "io/artifact.h"
#include "stages/validate_internal.h"

namespace aeroid {
namespace {

constexpr const char* kPartSchema = "aeroid.validation_part";
constexpr int kPartSchemaVersion = 1;

std::string UnitOf(const std::string& channel) {
  const auto info = FindChannel(channel);
  return info ? std::string(info->unit) : "1";
}

std::string ModelGroup(size_t j) { return fmt::format("/maneuver/model_{}", j); }

}  // namespace

void WriteValidationPart(const std::string& path, const ValidationPart& part,
                         const std::vector<std::string>& models, const Provenance& provenance) {
  ArtifactWriter w(path, kPartSchema, kPartSchemaVersion, provenance);
  w.CreateGroup("/part");
  w.SetAttribute("/part", "maneuver", part.path);
  w.SetAttribute("/part", "read", part.read ? 1 : 0);
  w.SetAttribute("/part", "failure_item", part.failure ? part.failure->item : "");
  w.SetAttribute("/part", "failure_reason", part.failure ? part.failure->reason : "");
  w.WriteStrings("/models/names", models);
  w.WriteStrings("/channels/names", part.channels);
  w.WriteIntVector("/channels/has", part.has, "1");
  w.CreateGroup("/channels/noise");  // one attribute per channel, its own unit (NaN: absent)
  for (size_t c = 0; c < part.channels.size(); ++c)
    w.SetAttribute("/channels/noise", part.channels[c], part.noise[c]);
  if (part.read && !part.failure) {
    const ManeuverValidation& v = part.validation;
    w.CreateGroup("/maneuver");
    w.SetAttribute("/maneuver", "id", v.id);
    w.SetAttribute("/maneuver", "type", v.type);
    w.SetAttribute("/maneuver", "held_out", v.held_out ? 1 : 0);
    w.SetAttribute("/maneuver", "mach", v.mach);
    w.SetAttribute("/maneuver", "altitude_m", v.altitude);
    w.SetAttribute("/maneuver", "alpha_min_rad", v.alpha_min);
    w.SetAttribute("/maneuver", "alpha_max_rad", v.alpha_max);
    w.WriteVector("/maneuver/time", v.time, "s");
    for (size_t c = 0; c < part.channels.size(); ++c)
      w.WriteVector("/maneuver/measured/" + part.channels[c], v.measured.row(c).transpose(),
                    UnitOf(part.channels[c]));
    for (size_t j = 0; j < v.runs.size(); ++j) {
      const std::string g = ModelGroup(j);
      w.CreateGroup(g);
      w.SetAttribute(g, "diverged", v.runs[j].diverged ? 1 : 0);
      if (v.runs[j].diverged) continue;
      for (size_t c = 0; c < part.channels.size(); ++c)
        w.WriteVector(g + "/" + part.channels[c], v.runs[j].simulated.row(c).transpose(),
                      UnitOf(part.channels[c]));
    }
  }
  w.Commit();
}

ValidationPart ReadValidationPart(const std::string& path, const std::vector<std::string>& models,
                                  std::vector<InputRecord>* made_from) {
  ArtifactReader r(path, kPartSchema, kPartSchemaVersion);
  if (r.ReadStrings("/models/names") != models)
    throw InputError(ArtifactWhere(path, "/models/names"),
                     "the part simulated other models than this validation's",
                     "Make the part again with the same model and compared models");
  ValidationPart part;
  part.path = r.ReadStringAttribute("/part", "maneuver");
  part.read = r.ReadIntAttribute("/part", "read") != 0;
  const std::string item = r.ReadStringAttribute("/part", "failure_item");
  if (!item.empty()) part.failure = ItemFailure{item, r.ReadStringAttribute("/part", "failure_reason")};
  for (const InputRecord& in : r.ReadProvenance().inputs) {
    if (in.role == "maneuver")
      part.input = in;
    else
      made_from->push_back(in);
  }
  part.channels = r.ReadStrings("/channels/names");
  part.has = r.ReadIntVector("/channels/has", "1");
  if (part.has.size() != part.channels.size())
    throw InputError(ArtifactWhere(path, "/channels/has"), "not one entry per channel",
                     "Make the part again");
  for (const std::string& c : part.channels)
    part.noise.push_back(r.ReadDoubleAttribute("/channels/noise", c));
  if (!part.read || part.failure) return part;

  ManeuverValidation& v = part.validation;
  v.id = r.ReadStringAttribute("/maneuver", "id");
  v.type = r.ReadStringAttribute("/maneuver", "type");
  v.held_out = r.ReadIntAttribute("/maneuver", "held_out") != 0;
  v.mach = r.ReadDoubleAttribute("/maneuver", "mach");
  v.altitude = r.ReadDoubleAttribute("/maneuver", "altitude_m");
  v.alpha_min = r.ReadDoubleAttribute("/maneuver", "alpha_min_rad");
  v.alpha_max = r.ReadDoubleAttribute("/maneuver", "alpha_max_rad");
  v.time = r.ReadVector("/maneuver/time", "s");
  const Eigen::Index n = v.time.size(), nc = static_cast<Eigen::Index>(part.channels.size());
  auto row = [&](const std::string& dataset, const std::string& channel) {
    const Eigen::VectorXd x = r.ReadVector(dataset, UnitOf(channel));
    if (x.size() != n)
      throw InputError(ArtifactWhere(path, dataset), "not one sample per time",
                       "Make the part again");
    return x;
  };
  v.measured.resize(nc, n);
  for (Eigen::Index c = 0; c < nc; ++c)
    v.measured.row(c) = row("/maneuver/measured/" + part.channels[c], part.channels[c]).transpose();
  v.runs.resize(models.size());
  for (size_t j = 0; j < models.size(); ++j) {
    const std::string g = ModelGroup(j);
    v.runs[j].diverged = r.ReadIntAttribute(g, "diverged") != 0;
    if (v.runs[j].diverged) continue;
    v.runs[j].simulated.resize(nc, n);
    for (Eigen::Index c = 0; c < nc; ++c)
      v.runs[j].simulated.row(c) = row(g + "/" + part.channels[c], part.channels[c]).transpose();
  }
  return part;
}

}  // namespace aeroid
