// The validation stage's totals: flight-condition bins, pooled metrics per
// group, the held-out verdict with what is known about each exception, and
// the brief report.
#include <fmt/format.h>

#include <cmath>
#include <map>
#include <set>

#include "core/units.h"
#include "stages/validate_internal.h"

namespace aeroid {
namespace {

constexpr int kApriori = 0, kIdentified = 1;

std::string Number(double v) { return fmt::format("{:g}", v); }

const GroupTotals* FindGroup(const ValidateSummary& s, const std::string& kind, bool held_out) {
  for (const GroupTotals& g : s.groups)
    if (g.kind == kind && g.held_out == held_out) return &g;
  return nullptr;
}

}  // namespace

std::string BinName(const std::vector<double>& edges, double value, const std::string& unit) {
  if (std::isnan(value)) return "unknown";
  if (value < edges.front()) return "below " + Number(edges.front()) + unit;
  for (size_t i = 0; i + 1 < edges.size(); ++i)
    if (value < edges[i + 1]) return Number(edges[i]) + "-" + Number(edges[i + 1]) + unit;
  return "above " + Number(edges.back()) + unit;
}

void ComputeGroupTotals(const ValidateOptions&, ValidateSummary* s) {
  // Keys in report order: all, then types, Mach bins, altitude bins.
  std::map<std::pair<int, std::string>, std::string> keys;  // (order, name) -> kind
  auto key_of = [](const ManeuverValidation& m) {
    return std::vector<std::pair<int, std::string>>{
        {0, "all"}, {1, m.type}, {2, m.mach_bin}, {3, m.altitude_bin}};
  };
  const char* kinds[] = {"all", "type", "mach", "altitude"};
  for (const ManeuverValidation& m : s->maneuvers)
    for (const auto& k : key_of(m)) keys[k] = kinds[k.first];
  const size_t nm = s->models.size(), nc = s->channels.size();
  for (const auto& [key, kind] : keys) {
    for (bool held_out : {true, false}) {
      GroupTotals g;
      g.kind = kind;
      g.name = key.second;
      g.held_out = held_out;
      std::vector<std::vector<std::vector<ChannelMetrics>>> parts(
          nm, std::vector<std::vector<ChannelMetrics>>(nc));
      g.diverged.assign(nm, 0);
      for (const ManeuverValidation& m : s->maneuvers) {
        if (m.held_out != held_out) continue;
        bool in = false;
        for (const auto& k : key_of(m)) in = in || k == key;
        if (!in) continue;
        ++g.maneuvers;
        for (size_t j = 0; j < nm; ++j) {
          if (m.runs[j].diverged) {
            ++g.diverged[j];
            continue;
          }
          for (size_t c = 0; c < nc; ++c) parts[j][c].push_back(m.runs[j].channels[c]);
        }
      }
      if (g.maneuvers == 0) continue;
      g.models.resize(nm);
      for (size_t j = 0; j < nm; ++j)
        for (size_t c = 0; c < nc; ++c) g.models[j].push_back(PoolChannelMetrics(parts[j][c]));
      // Improvement over the a priori model on the maneuvers both simulated.
      g.improvement.assign(nm, std::vector<double>(nc, NAN));
      g.common.assign(nm, 0);
      for (size_t j = 1; j < nm; ++j) {
        std::vector<std::vector<ChannelMetrics>> model(nc), apriori(nc);
        for (const ManeuverValidation& m : s->maneuvers) {
          if (m.held_out != held_out || m.runs[j].diverged || m.runs[kApriori].diverged) continue;
          bool in = false;
          for (const auto& k : key_of(m)) in = in || k == key;
          if (!in) continue;
          ++g.common[j];
          for (size_t c = 0; c < nc; ++c) {
            model[c].push_back(m.runs[j].channels[c]);
            apriori[c].push_back(m.runs[kApriori].channels[c]);
          }
        }
        for (size_t c = 0; c < nc; ++c)
          g.improvement[j][c] =
              RmsImprovement(PoolChannelMetrics(model[c]).rms, PoolChannelMetrics(apriori[c]).rms);
      }
      s->groups.push_back(std::move(g));
    }
  }
}

void FindWorseChannels(ValidateSummary* s) {
  // What the training maneuvers covered.
  std::set<std::string> trained_conditions, trained_types;
  for (const ManeuverValidation& m : s->maneuvers) {
    if (m.held_out) continue;
    trained_conditions.insert(m.mach_bin + ", " + m.altitude_bin);
    trained_types.insert(m.type);
  }
  std::map<std::string, int> worse_per_channel;
  for (const ManeuverValidation& m : s->maneuvers) {
    if (!m.held_out) continue;
    const ModelRun& ap = m.runs[kApriori];
    const ModelRun& id = m.runs[kIdentified];
    for (size_t c = 0; c < s->channels.size(); ++c) {
      if (id.channels[c].samples == 0 && !id.diverged) continue;  // channel absent
      WorseChannel w{m.id, s->channels[c], id.diverged ? NAN : id.channels[c].rms,
                     ap.diverged ? NAN : ap.channels[c].rms, ""};
      if (id.diverged) {
        if (c > 0) continue;  // once per maneuver
        w.channel = "all";
        w.why = "the identified model's simulation diverged";
      } else if (ap.diverged || w.rms_identified < w.rms_apriori) {
        continue;
      } else {
        std::vector<std::string> why;
        const std::string condition = m.mach_bin + ", " + m.altitude_bin;
        if (!trained_conditions.count(condition)) {
          // The nearest training condition, so a bin edge between two close
          // conditions reads as what it is.
          const ManeuverValidation* near = nullptr;
          double best = INFINITY;
          for (const ManeuverValidation& t : s->maneuvers) {
            if (t.held_out) continue;
            const double d =
                std::hypot((t.mach - m.mach) / 0.1, (t.altitude - m.altitude) / 1000.0);
            if (d < best) best = d, near = &t;
          }
          why.push_back(fmt::format(
              "flight condition (Mach {:.2f}, {:.0f} m) in no training maneuver's bin{}", m.mach,
              m.altitude,
              near ? fmt::format(" (nearest training: Mach {:.2f}, {:.0f} m)", near->mach,
                                 near->altitude)
                   : ""));
        }
        if (!trained_types.count(m.type))
          why.push_back("maneuver type '" + m.type + "' not among the training maneuvers");
        if (w.rms_apriori < 1.5 * s->weights[c])
          why.push_back(fmt::format(
              "a priori error already near the noise level (W = {:.3g}): nothing to gain",
              s->weights[c]));
        if (id.channels[c].theil > 0.5 && ap.channels[c].theil > 0.5)
          why.push_back(fmt::format(
              "both simulations depart from the flown trajectory (Theil {:.2f} identified, {:.2f} "
              "a priori): output error over this maneuver is not a fit of either model",
              id.channels[c].theil, ap.channels[c].theil));
        const double p = id.channels[c].whiteness_p;
        if (why.empty())
          why.push_back(fmt::format(
              "model error the identified increment does not remove here (residual "
              "autocorrelation r1 = {:.2f}, Ljung-Box p = {:.2g})",
              id.channels[c].autocorrelation.empty() ? NAN : id.channels[c].autocorrelation[0], p));
        for (size_t i = 0; i < why.size(); ++i) w.why += (i ? "; " : "") + why[i];
      }
      ++worse_per_channel[w.channel];
      s->worse.push_back(std::move(w));
    }
  }
  const GroupTotals* all = FindGroup(*s, "all", true);
  if (!all) return;
  // Pooled over the held-out maneuvers both models simulated (a divergence
  // is listed per maneuver above).
  for (size_t c = 0; c < s->channels.size(); ++c) {
    if (all->models[kIdentified][c].samples == 0 || all->common[kIdentified] == 0) continue;
    if (!(all->improvement[kIdentified][c] > 0.0)) s->channels_not_better.push_back(s->channels[c]);
  }
}

namespace {
// Where a run first leaves the flown trajectory (a flow angle more than 5 deg
// off, or the airspeed more than 10 %): the channel, the sample, and that
// channel's largest error over the run. channel -1: it never does.
struct Leave {
  int channel = -1;
  Eigen::Index sample = 0;
  double largest = 0.0;
};
constexpr double kLeaveAngle = 5.0 * kDegToRad, kLeaveSpeed = 0.10;

Leave FirstLeave(const ValidateSummary& s, const ManeuverValidation& m, const ModelRun& run) {
  Leave out;
  if (run.diverged || run.simulated.cols() != m.measured.cols()) return out;
  std::vector<int> watched;
  for (size_t c = 0; c < s.channels.size(); ++c)
    if (s.channels[c] == "alpha" || s.channels[c] == "beta" || s.channels[c] == "airspeed")
      watched.push_back(static_cast<int>(c));
  for (Eigen::Index i = 0; i < m.measured.cols() && out.channel < 0; ++i) {
    for (int c : watched) {
      const double y = m.measured(c, i), e = std::abs(run.simulated(c, i) - y);
      if (!std::isfinite(e)) continue;
      const double limit = s.channels[c] == "airspeed" ? kLeaveSpeed * std::abs(y) : kLeaveAngle;
      if (e > limit) {
        out.channel = c, out.sample = i;
        break;
      }
    }
  }
  if (out.channel >= 0) {
    const Eigen::RowVectorXd e = (run.simulated.row(out.channel) - m.measured.row(out.channel));
    for (Eigen::Index i = 0; i < e.size(); ++i)
      if (std::isfinite(e[i])) out.largest = std::max(out.largest, std::abs(e[i]));
  }
  return out;
}
}  // namespace

void FindDepartures(ValidateSummary* s) {
  std::set<std::string> trained_conditions;
  double trained_alpha_max = -INFINITY;
  for (const ManeuverValidation& m : s->maneuvers) {
    if (m.held_out) continue;
    trained_conditions.insert(m.mach_bin + ", " + m.altitude_bin);
    trained_alpha_max = std::max(trained_alpha_max, m.alpha_max);
  }
  for (const ManeuverValidation& m : s->maneuvers) {
    if (m.runs.size() <= kIdentified) continue;
    const Leave id = FirstLeave(*s, m, m.runs[kIdentified]);
    if (id.channel < 0) continue;
    Departure d{m.id, m.held_out, s->channels[id.channel],
                id.sample < m.time.size() ? m.time[id.sample] : NAN, id.largest, ""};
    std::vector<std::string> why;
    const ModelRun& ap = m.runs[kApriori];
    if (ap.diverged || FirstLeave(*s, m, ap).channel >= 0)
      why.push_back(std::string("the a priori model's simulation ") +
                    (ap.diverged ? "diverged" : "left the trajectory") + " here too");
    if (m.held_out && !trained_conditions.count(m.mach_bin + ", " + m.altitude_bin))
      why.push_back(fmt::format(
          "flight condition (Mach {:.2f}, {:.0f} m) in no training maneuver's bin: extrapolated",
          m.mach, m.altitude));
    if (std::isfinite(trained_alpha_max) && m.alpha_max > trained_alpha_max + kDegToRad)
      why.push_back(fmt::format("alpha flown to {:.1f} deg, beyond the training maneuvers' {:.1f}",
                                m.alpha_max / kDegToRad, trained_alpha_max / kDegToRad));
    if (why.empty())
      why.push_back(
          "the a priori model stayed on the trajectory: model error of the identified increment");
    for (size_t i = 0; i < why.size(); ++i) d.why += (i ? "; " : "") + why[i];
    s->departures.push_back(std::move(d));
  }
}

std::string ValidateSummary::BriefReport(bool with_time) const {
  std::string r = fmt::format(
      "validate: {} maneuvers ({} held out, {} training), {} models, {} channels{}: {}\n",
      maneuvers.size(), held_out, training, models.size(), channels.size(),
      with_time ? fmt::format(" in {:.1f} s", seconds) : "",
      termination == ValidateTermination::kCompleted ? "completed" : "some maneuvers failed");
  auto table = [&](bool held) {
    const GroupTotals* g = FindGroup(*this, "all", held);
    if (!g) return;
    r += fmt::format(
        "  {} maneuvers ({}), output error, rms (SI); improved: over the a priori model on the {} "
        "maneuvers both simulated:\n",
        held ? "held-out" : "training", g->maneuvers, g->common[kIdentified]);
    r += fmt::format("    {:<9} {:>10} {:>11} {:>11} {:>9} {:>8} {:>8}\n", "channel", "W_j",
                     "a priori", "identified", "improved", "Theil", "R^2");
    for (size_t c = 0; c < channels.size(); ++c) {
      const ChannelMetrics& id = g->models[kIdentified][c];
      const ChannelMetrics& ap = g->models[kApriori][c];
      if (id.samples == 0 && ap.samples == 0) continue;
      const double improved = g->improvement[kIdentified][c];
      r +=
          fmt::format("    {:<9} {:>10.3g} {:>11} {:>11.4g} {:>9} {:>8.3f} {:>8.3f}\n", channels[c],
                      weights[c], ap.samples > 0 ? fmt::format("{:.4g}", ap.rms) : "-", id.rms,
                      std::isfinite(improved) ? fmt::format("{:.0f}%", 100.0 * improved) : "-",
                      id.theil, id.r_squared);
    }
    for (size_t j = 0; j < models.size(); ++j)
      if (g->diverged[j] > 0)
        r += fmt::format("    {}: diverged in {} of {} maneuvers (left out of its totals)\n",
                         models[j], g->diverged[j], g->maneuvers);
  };
  table(true);
  table(false);
  if (held_out == 0) {
    r += "  no held-out maneuver: every maneuver was used by the estimation\n";
  } else if (channels_not_better.empty() && worse.empty()) {
    r += "  verdict: the identified model beats the a priori model on every channel of every "
         "held-out maneuver\n";
  } else {
    r += "  verdict: the identified model is NOT better everywhere on the held-out maneuvers\n";
    if (!channels_not_better.empty()) {
      r += "    in total on:";
      for (const std::string& c : channels_not_better) r += " " + c;
      r += "\n";
    }
    r += fmt::format("    {} maneuver-channels not better (rms identified vs a priori):\n",
                     worse.size());
    constexpr size_t kShown = 25;
    for (size_t i = 0; i < worse.size() && i < kShown; ++i)
      r += fmt::format("      {} {}: {:.4g} vs {:.4g}: {}\n", worse[i].maneuver, worse[i].channel,
                       worse[i].rms_identified, worse[i].rms_apriori, worse[i].why);
    if (worse.size() > kShown)
      r += fmt::format("      ... and {} more (all in the artifact's /verdict and the report)\n",
                       worse.size() - kShown);
  }
  if (!departures.empty()) {
    int held = 0;
    for (const Departure& d : departures) held += d.held_out ? 1 : 0;
    r += fmt::format(
        "  departures: the identified model's simulation left the flown trajectory (alpha or beta "
        "more than 5 deg off, or the airspeed 10 %) on {} of {} held-out and {} of {} training "
        "maneuvers; their errors are in the totals above, where they dominate rms and R^2:\n",
        held, held_out, static_cast<int>(departures.size()) - held, training);
    constexpr size_t kShown = 10;
    for (size_t i = 0; i < departures.size() && i < kShown; ++i) {
      const Departure& d = departures[i];
      const bool angle = d.channel != "airspeed";
      r += fmt::format("    {} ({}): {} from {:.1f} s, up to {:.3g} {}{}: {}\n", d.maneuver,
                       d.held_out ? "held out" : "training", d.channel, d.time_s, d.largest_error,
                       angle ? "rad" : "m/s",
                       angle ? fmt::format(" ({:.1f} deg)", d.largest_error / kDegToRad) : "",
                       d.why);
    }
    if (departures.size() > kShown)
      r += fmt::format("    ... and {} more (all in the artifact's /verdict and the report)\n",
                       departures.size() - kShown);
    r += "    where the a priori simulation leaves too, the airframe grows any model error: in "
         "output error nothing draws a simulation back to the measurements (the estimate stage's "
         "filter-error fit is the closer test)\n";
  }
  if (!outcome.ok()) r += "  " + outcome.Report() + "\n";
  if (with_time && !artifact.empty()) r += "  wrote " + artifact + "\n";
  if (with_time && !report.empty()) r += "  report " + report + "\n";
  return r;
}

}  // namespace aeroid
