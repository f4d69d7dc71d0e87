// Writing the validation artifact (schema "aeroid.validation" v1, layout in
// schemas/validation.md and schemas/validation.schema.toml).
#include <fmt/format.h>

#include <cmath>

#include "io/artifact.h"
#include "stages/validate_internal.h"

namespace aeroid {
namespace {

std::string ModelKey(size_t j) { return fmt::format("model_{}", j); }

Eigen::VectorXd Column(size_t n, const auto& value_of) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(n));
  for (size_t i = 0; i < n; ++i) v[static_cast<Eigen::Index>(i)] = value_of(i);
  return v;
}

// rms, theil, r_squared, samples of one model and channel over `n` items.
void WriteMetrics(ArtifactWriter* w, const std::string& group, const std::string& unit, size_t n,
                  const auto& metrics_of) {
  w->WriteVector(group + "/rms", Column(n, [&](size_t i) { return metrics_of(i).rms; }), unit);
  w->WriteVector(group + "/theil", Column(n, [&](size_t i) { return metrics_of(i).theil; }), "1");
  w->WriteVector(group + "/r_squared", Column(n, [&](size_t i) { return metrics_of(i).r_squared; }),
                 "1");
  std::vector<int> samples;
  for (size_t i = 0; i < n; ++i) samples.push_back(metrics_of(i).samples);
  w->WriteIntVector(group + "/samples", samples, "1");
}

}  // namespace

void WriteValidationArtifact(const std::string& path, const ValidateSummary& s,
                             const Provenance& provenance) {
  ArtifactWriter w(path, "aeroid.validation", 1, provenance);
  const size_t nm = s.models.size(), nc = s.channels.size(), nk = s.maneuvers.size();
  w.WriteStrings("/models/names", s.models);
  w.WriteStrings("/models/sources", s.model_sources);
  w.WriteStrings("/channels/names", s.channels);
  w.WriteStrings("/channels/units", s.units);
  w.CreateGroup("/channels/weights");  // one attribute per channel, its own unit
  for (size_t c = 0; c < nc; ++c) w.SetAttribute("/channels/weights", s.channels[c], s.weights[c]);

  std::vector<std::string> ids, types, mach_bins, altitude_bins;
  std::vector<int> held_out;
  for (const ManeuverValidation& m : s.maneuvers) {
    ids.push_back(m.id);
    types.push_back(m.type);
    mach_bins.push_back(m.mach_bin);
    altitude_bins.push_back(m.altitude_bin);
    held_out.push_back(m.held_out ? 1 : 0);
  }
  w.WriteStrings("/maneuvers/ids", ids);
  w.WriteStrings("/maneuvers/types", types);
  w.WriteIntVector("/maneuvers/held_out", held_out, "1");
  w.WriteVector("/maneuvers/mach", Column(nk, [&](size_t k) { return s.maneuvers[k].mach; }), "1");
  w.WriteVector("/maneuvers/altitude",
                Column(nk, [&](size_t k) { return s.maneuvers[k].altitude; }), "m");
  w.WriteStrings("/maneuvers/mach_bin", mach_bins);
  w.WriteStrings("/maneuvers/altitude_bin", altitude_bins);
  w.WriteVector("/maneuvers/alpha_min",
                Column(nk, [&](size_t k) { return s.maneuvers[k].alpha_min; }), "rad");
  w.WriteVector("/maneuvers/alpha_max",
                Column(nk, [&](size_t k) { return s.maneuvers[k].alpha_max; }), "rad");

  for (size_t j = 0; j < nm; ++j) {
    const std::string g = "/metrics/" + ModelKey(j);
    w.CreateGroup(g);
    w.SetAttribute(g, "name", s.models[j]);
    std::vector<int> diverged;
    for (const ManeuverValidation& m : s.maneuvers) diverged.push_back(m.runs[j].diverged ? 1 : 0);
    w.WriteIntVector(g + "/diverged", diverged, "1");
    w.WriteVector(g + "/cost", Column(nk, [&](size_t k) { return s.maneuvers[k].runs[j].cost; }),
                  "1");
    for (size_t c = 0; c < nc; ++c) {
      const std::string gc = g + "/" + s.channels[c];
      auto at = [&](size_t k) -> const ChannelMetrics& {
        return s.maneuvers[k].runs[j].channels[c];
      };
      WriteMetrics(&w, gc, s.units[c], nk, at);
      w.WriteVector(gc + "/whiteness_q", Column(nk, [&](size_t k) { return at(k).whiteness_q; }),
                    "1");
      w.WriteVector(gc + "/whiteness_p", Column(nk, [&](size_t k) { return at(k).whiteness_p; }),
                    "1");
      if (j > 0)
        w.WriteVector(gc + "/improvement",
                      Column(nk,
                             [&](size_t k) {
                               return RmsImprovement(at(k).rms,
                                                     s.maneuvers[k].runs[0].channels[c].rms);
                             }),
                      "1");
      size_t lags = 0;
      for (size_t k = 0; k < nk; ++k) lags = std::max(lags, at(k).autocorrelation.size());
      Eigen::MatrixXd r = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(nk),
                                                    static_cast<Eigen::Index>(lags), NAN);
      for (size_t k = 0; k < nk; ++k)
        for (size_t l = 0; l < at(k).autocorrelation.size(); ++l)
          r(k, l) = at(k).autocorrelation[l];
      w.WriteMatrix(gc + "/autocorrelation", r, "1");
    }
  }

  // Group totals.
  std::vector<std::string> kinds, names;
  std::vector<int> group_held_out, group_maneuvers;
  for (const GroupTotals& g : s.groups) {
    kinds.push_back(g.kind);
    names.push_back(g.name);
    group_held_out.push_back(g.held_out ? 1 : 0);
    group_maneuvers.push_back(g.maneuvers);
  }
  const size_t ng = s.groups.size();
  w.WriteStrings("/groups/kind", kinds);
  w.WriteStrings("/groups/name", names);
  w.WriteIntVector("/groups/held_out", group_held_out, "1");
  w.WriteIntVector("/groups/maneuvers", group_maneuvers, "1");
  for (size_t j = 0; j < nm; ++j) {
    const std::string g = "/groups/" + ModelKey(j);
    std::vector<int> diverged;
    for (const GroupTotals& t : s.groups) diverged.push_back(t.diverged[j]);
    w.WriteIntVector(g + "/diverged", diverged, "1");
    for (size_t c = 0; c < nc; ++c) {
      WriteMetrics(&w, g + "/" + s.channels[c], s.units[c], ng,
                   [&](size_t i) -> const ChannelMetrics& { return s.groups[i].models[j][c]; });
      if (j > 0)
        w.WriteVector(g + "/" + s.channels[c] + "/improvement",
                      Column(ng, [&](size_t i) { return s.groups[i].improvement[j][c]; }), "1");
    }
    std::vector<int> common;
    for (const GroupTotals& t : s.groups) common.push_back(t.common[j]);
    if (j > 0) w.WriteIntVector(g + "/common", common, "1");
  }

  // Time histories.
  for (size_t k = 0; k < nk; ++k) {
    const ManeuverValidation& m = s.maneuvers[k];
    const std::string g = fmt::format("/histories/{:04d}", k);
    w.CreateGroup(g);
    w.SetAttribute(g, "id", m.id);
    w.WriteVector(g + "/time", m.time, "s");
    for (size_t c = 0; c < nc; ++c)
      w.WriteVector(g + "/measured/" + s.channels[c], m.measured.row(c).transpose(), s.units[c]);
    for (size_t j = 0; j < nm; ++j) {
      if (m.runs[j].diverged) continue;
      for (size_t c = 0; c < nc; ++c)
        w.WriteVector(g + "/" + ModelKey(j) + "/" + s.channels[c],
                      m.runs[j].simulated.row(c).transpose(), s.units[c]);
    }
  }

  // The held-out verdict.
  w.CreateGroup("/verdict");
  w.SetAttribute("/verdict", "held_out", s.held_out);
  w.SetAttribute("/verdict", "training", s.training);
  w.SetAttribute("/verdict", "termination",
                 s.termination == ValidateTermination::kCompleted ? "completed" : "some_failed");
  w.WriteStrings("/verdict/channels_not_better", s.channels_not_better);
  std::vector<std::string> wm, wc, why;
  for (const WorseChannel& x : s.worse) {
    wm.push_back(x.maneuver);
    wc.push_back(x.channel);
    why.push_back(x.why);
  }
  w.WriteStrings("/verdict/worse_maneuver", wm);
  w.WriteStrings("/verdict/worse_channel", wc);
  w.WriteStrings("/verdict/worse_why", why);
  std::vector<std::string> dm, dc, dwhy;
  std::vector<int> dheld;
  const size_t nd = s.departures.size();
  Eigen::VectorXd dt(nd), de_rad(nd), de_mps(nd);
  for (size_t k = 0; k < nd; ++k) {
    const Departure& x = s.departures[k];
    dm.push_back(x.maneuver);
    dc.push_back(x.channel);
    dwhy.push_back(x.why);
    dheld.push_back(x.held_out ? 1 : 0);
    dt[k] = x.time_s;
    const bool speed = x.channel == "airspeed";
    de_rad[k] = speed ? NAN : x.largest_error;
    de_mps[k] = speed ? x.largest_error : NAN;
  }
  w.WriteStrings("/verdict/departed_maneuver", dm);
  w.WriteIntVector("/verdict/departed_held_out", dheld, "1");
  w.WriteStrings("/verdict/departed_channel", dc);
  w.WriteVector("/verdict/departed_time", dt, "s");
  w.WriteVector("/verdict/departed_largest_error_angle", de_rad, "rad");
  w.WriteVector("/verdict/departed_largest_error_airspeed", de_mps, "m/s");
  w.WriteStrings("/verdict/departed_why", dwhy);
  w.WriteString("/summary", s.BriefReport(false));
  w.Commit();
}

}  // namespace aeroid
