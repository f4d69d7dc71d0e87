// The validation report's data as one JSON object (SI throughout; the page
// converts angles to degrees for display): metrics, time histories (at most
// report_max_points per trace), group totals, the verdict, coefficient
// curves, the structure search, the tau schedule, the estimates and the
// calibration.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/version.h"
#include "estimation/kinematic_model.h"
#include "estimation/structure_artifact.h"
#include "stages/validate_report_internal.h"

namespace aeroid {
namespace {

std::vector<double> Decimated(const Eigen::VectorXd& v, int stride) {
  std::vector<double> out;
  for (Eigen::Index i = 0; i < v.size(); i += stride) out.push_back(v[i]);
  return out;
}

std::vector<double> ToStd(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// Identified model's weighted cost per residual: worst maneuvers first,
// diverged ones before all others.
double Badness(const ManeuverValidation& m) {
  const ModelRun& run = m.runs.size() > 1 ? m.runs[1] : m.runs[0];
  if (run.diverged) return INFINITY;
  int n = 0;
  for (const ChannelMetrics& c : run.channels) n += c.samples;
  return n > 0 ? run.cost / n : 0.0;
}

std::string Metrics(const std::vector<ChannelMetrics>& channels) {
  std::vector<double> rms, theil, r2, p, r1;
  for (const ChannelMetrics& c : channels) {
    rms.push_back(c.samples > 0 ? c.rms : NAN);
    theil.push_back(c.samples > 0 ? c.theil : NAN);
    r2.push_back(c.samples > 0 ? c.r_squared : NAN);
    p.push_back(c.whiteness_p);
    r1.push_back(c.autocorrelation.empty() ? NAN : c.autocorrelation[0]);
  }
  return JsonObject()
      .Add("rms", JsonArray(rms))
      .Add("theil", JsonArray(theil))
      .Add("r2", JsonArray(r2))
      .Add("p", JsonArray(p))
      .Add("r1", JsonArray(r1))
      .str();
}

std::string ManeuverJson(const ManeuverValidation& m, int max_points) {
  const int n = static_cast<int>(m.time.size());
  const int stride = std::max(1, (n + max_points - 1) / max_points);
  std::vector<std::string> measured, runs;
  for (Eigen::Index c = 0; c < m.measured.rows(); ++c)
    measured.push_back(JsonArray(Decimated(m.measured.row(c).transpose(), stride)));
  for (const ModelRun& r : m.runs) {
    std::vector<std::string> sim;
    if (!r.diverged)
      for (Eigen::Index c = 0; c < r.simulated.rows(); ++c)
        sim.push_back(JsonArray(Decimated(r.simulated.row(c).transpose(), stride)));
    runs.push_back(JsonObject()
                       .Add("diverged", r.diverged ? "true" : "false")
                       .Add("cost", JsonNumber(r.cost))
                       .Add("metrics", Metrics(r.channels))
                       .Add("sim", r.diverged ? "null" : JsonList(sim))
                       .str());
  }
  return JsonObject()
      .Add("id", JsonString(m.id))
      .Add("type", JsonString(m.type))
      .Add("held_out", m.held_out ? "true" : "false")
      .Add("mach", JsonNumber(m.mach))
      .Add("altitude", JsonNumber(m.altitude))
      .Add("condition", JsonString("Mach " + m.mach_bin + ", " + m.altitude_bin))
      .Add("badness", JsonNumber(Badness(m)))
      .Add("t", JsonArray(Decimated(m.time, stride)))
      .Add("measured", JsonList(measured))
      .Add("runs", JsonList(runs))
      .str();
}

std::string Groups(const ValidateSummary& s) {
  std::vector<std::string> out;
  for (const GroupTotals& g : s.groups) {
    std::vector<std::string> models;
    for (const auto& m : g.models) models.push_back(Metrics(m));
    std::vector<double> diverged(g.diverged.begin(), g.diverged.end());
    out.push_back(
        JsonObject()
            .Add("kind", JsonString(g.kind))
            .Add("name", JsonString(g.name))
            .Add("held_out", g.held_out ? "true" : "false")
            .Add("maneuvers", JsonNumber(g.maneuvers))
            .Add("diverged", JsonArray(diverged))
            .Add("models", JsonList(models))
            .Add("improvement", JsonList([&] {
                   std::vector<std::string> v;
                   for (const auto& m : g.improvement) v.push_back(JsonArray(m));
                   return v;
                 }()))
            .Add("common", JsonArray(std::vector<double>(g.common.begin(), g.common.end())))
            .str());
  }
  return JsonList(out);
}

std::string Coefficients(const Aircraft& apriori, const ModelArtifact& a,
                         const ValidateSummary& s) {
  std::vector<std::string> out;
  for (const CoefficientCurves& c : ComputeCoefficientCurves(apriori, a, s)) {
    std::vector<std::string> lines;
    for (const CoefficientLine& l : c.lines)
      lines.push_back(JsonObject()
                          .Add("mach", JsonNumber(l.mach))
                          .Add("altitude", JsonNumber(l.altitude))
                          .Add("flown", JsonArray(std::vector<double>{l.flown_min, l.flown_max}))
                          .Add("apriori", JsonArray(l.apriori))
                          .Add("increment", JsonArray(l.increment))
                          .Add("total", JsonArray(l.total))
                          .Add("sigma", JsonArray(l.sigma))
                          .str());
    out.push_back(JsonObject()
                      .Add("coefficient", JsonString(c.coefficient))
                      .Add("alpha", JsonArray(c.alpha))
                      .Add("lines", JsonList(lines))
                      .str());
  }
  return JsonList(out);
}

std::string Structure(const std::string& path) {
  if (path.empty()) return "null";
  const StructureArtifact a = ReadStructureArtifact(path);
  std::vector<std::string> equations;
  for (const EquationSelection& e : a.equations) {
    std::vector<double> params, rss, proven;
    for (const SubsetSizeResult& z : e.search.sizes) {
      params.push_back(z.size + static_cast<double>(e.search.forced.size()));
      rss.push_back(z.best.empty() ? NAN : z.best.front().rss);
      proven.push_back(z.proven_optimal ? 1 : 0);
    }
    const int chosen = e.choice.recommended_size;
    equations.push_back(
        JsonObject()
            .Add("name", JsonString(e.name))
            .Add("num_parameters", JsonArray(params))
            .Add("rss", JsonArray(rss))
            .Add("proven", JsonArray(proven))
            .Add("chosen_parameters",
                 JsonNumber(chosen >= 0 ? chosen + static_cast<double>(e.search.forced.size())
                                        : NAN))
            .Add("criterion", JsonString(e.choice.criterion))
            .Add("reason", JsonString(e.choice.reason))
            .Add("terms", JsonArray(e.RecommendedTerms()))
            .str());
  }
  return JsonObject()
      .Add("source", JsonString(path))
      .Add("equations", JsonList(equations))
      .Add("selected", JsonArray(a.selected))
      .str();
}

std::string Estimates(const ModelArtifact& a) {
  std::vector<std::string> params, correlations, schedule;
  auto has = [](const std::vector<int>& v, int j) {
    return std::find(v.begin(), v.end(), j) != v.end();
  };
  const int ne = static_cast<int>(a.estimate_names.size());
  for (int j = 0; j < ne; ++j) {
    params.push_back(
        JsonObject()
            .Add("name", JsonString(a.estimate_names[j]))
            .Add("value", JsonNumber(a.estimate_values[j]))
            .Add("bound", JsonNumber(j < a.crlb_colored.size() ? a.crlb_colored[j] : NAN))
            .Add("bound_white", JsonNumber(j < a.crlb_white.size() ? a.crlb_white[j] : NAN))
            .Add("flagged", has(a.flagged, j) ? "true" : "false")
            .Add("tau_sensitive", has(a.tau_sensitive, j) ? "true" : "false")
            .Add("not_excited", has(a.not_excited, j) ? "true" : "false")
            .Add("unidentifiable", has(a.unidentifiable, j) ? "true" : "false")
            .str());
  }
  if (a.correlation.rows() == ne)
    for (int i = 0; i < ne; ++i)
      for (int j = i + 1; j < ne; ++j)
        if (std::abs(a.correlation(i, j)) > 0.9)
          correlations.push_back(JsonObject()
                                     .Add("a", JsonString(a.estimate_names[i]))
                                     .Add("b", JsonString(a.estimate_names[j]))
                                     .Add("r", JsonNumber(a.correlation(i, j)))
                                     .str());
  for (const ModelScheduleCase& c : a.schedule)
    schedule.push_back(JsonObject()
                           .Add("tau", JsonNumber(c.tau_s))
                           .Add("iterations", JsonNumber(c.iterations))
                           .Add("initial_cost", JsonNumber(c.initial_cost))
                           .Add("final_cost", JsonNumber(c.final_cost))
                           .Add("termination", JsonString(c.termination))
                           .Add("values", JsonArray(ToStd(c.values)))
                           .str());
  return JsonObject()
      .Add("names", JsonArray(a.estimate_names))
      .Add("parameters", JsonList(params))
      .Add("correlations", JsonList(correlations))
      .Add("schedule", JsonList(schedule))
      .Add("engine_scale", JsonNumber(a.engine_scale))
      .Add("engine_scale_estimated", a.engine_scale_estimated ? "true" : "false")
      .Add("residual_variance", JsonNumber(a.residual_variance))
      .str();
}

std::string CalibrationTable(const std::optional<Calibration>& c) {
  if (!c) return "null";
  const std::vector<std::string>& names = KinematicGlobalNames();
  std::vector<std::string> units;
  std::vector<double> free, identifiable;
  for (size_t j = 0; j < names.size(); ++j) {
    units.push_back(KinematicGlobalUnit(static_cast<int>(j)));
    free.push_back(c->free[j]);
    identifiable.push_back(c->identifiable[j]);
  }
  std::vector<double> noise(c->output_noise.begin(), c->output_noise.end());
  std::vector<std::string> noise_channels(kKinOutputChannels.begin(), kKinOutputChannels.end());
  return JsonObject()
      .Add("names", JsonArray(names))
      .Add("units", JsonArray(units))
      .Add("values", JsonArray(ToStd(c->value)))
      .Add("bounds", JsonArray(ToStd(c->crlb_colored)))
      .Add("free", JsonArray(free))
      .Add("identifiable", JsonArray(identifiable))
      .Add("noise_channels", JsonArray(noise_channels))
      .Add("noise", JsonArray(noise))
      .str();
}

}  // namespace

std::string ReportDataJson(const ValidateOptions& options, const ValidateSummary& s,
                           const Aircraft& apriori, const ModelArtifact& identified,
                           const std::optional<Calibration>& calibration) {
  std::vector<int> order(s.maneuvers.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return Badness(s.maneuvers[a]) > Badness(s.maneuvers[b]); });
  std::vector<std::string> maneuvers, worse;
  for (int k : order) maneuvers.push_back(ManeuverJson(s.maneuvers[k], options.report_max_points));
  for (const WorseChannel& w : s.worse)
    worse.push_back(JsonObject()
                        .Add("maneuver", JsonString(w.maneuver))
                        .Add("channel", JsonString(w.channel))
                        .Add("rms_identified", JsonNumber(w.rms_identified))
                        .Add("rms_apriori", JsonNumber(w.rms_apriori))
                        .Add("why", JsonString(w.why))
                        .str());
  std::vector<std::string> departures;
  for (const Departure& d : s.departures)
    departures.push_back(JsonObject()
                             .Add("maneuver", JsonString(d.maneuver))
                             .Add("held_out", d.held_out ? "true" : "false")
                             .Add("channel", JsonString(d.channel))
                             .Add("time", JsonNumber(d.time_s))
                             .Add("largest_error", JsonNumber(d.largest_error))
                             .Add("why", JsonString(d.why))
                             .str());
  std::vector<std::string> channels;
  for (size_t c = 0; c < s.channels.size(); ++c)
    channels.push_back(JsonObject()
                           .Add("name", JsonString(s.channels[c]))
                           .Add("unit", JsonString(s.units[c]))
                           .Add("weight", JsonNumber(s.weights[c]))
                           .str());
  return JsonObject()
      .Add("aircraft", JsonString(identified.aircraft_name))
      .Add("model", JsonString(options.model))
      .Add("aeroid_version", JsonString(kAeroidVersion))
      .Add("summary", JsonString(s.BriefReport(false)))
      .Add("held_out", JsonNumber(s.held_out))
      .Add("training", JsonNumber(s.training))
      .Add("models", JsonArray(s.models))
      .Add("channels", JsonList(channels))
      .Add("channels_not_better", JsonArray(s.channels_not_better))
      .Add("worse", JsonList(worse))
      .Add("departures", JsonList(departures))
      .Add("maneuvers", JsonList(maneuvers))
      .Add("groups", Groups(s))
      .Add("coefficients", Coefficients(apriori, identified, s))
      .Add("structure", Structure(options.structure))
      .Add("estimates", Estimates(identified))
      .Add("calibration", CalibrationTable(calibration))
      .str();
}

}  // namespace aeroid
