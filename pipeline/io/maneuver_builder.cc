// Building uniform canonical maneuvers from a mapped series (see maneuver_builder.h).
#include "io/maneuver_builder.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "io/resample.h"

namespace aeroid {
namespace {

std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

std::vector<Maneuver> BuildManeuvers(RawSeries series, const ChannelMap& map,
                                     const QualityPolicy& policy, const ManeuverInfo& base) {
  CheckTimeIncreasing(series);
  RepairMissingValues(map, policy, &series);
  CheckRequiredChannels(map, series);
  std::vector<QualityIssue> notes = series.issues;
  const std::vector<TimeSegment> pieces = SegmentsAtGaps(series, policy, &notes);
  const double median = MedianInterval(series.time);

  std::vector<Maneuver> out;
  for (size_t k = 0; k < pieces.size(); ++k) {
    const TimeSegment& seg = pieces[k];
    const std::vector<double>& t = series.time;
    // Nominal interval: the mean of the intervals that are not gaps.
    double sum = 0.0, lo = INFINITY, hi = 0.0;
    int count = 0;
    for (int i = seg.begin + 1; i < seg.end; ++i) {
      const double dt = t[i] - t[i - 1];
      if (dt > policy.gap_factor * median) continue;
      sum += dt;
      ++count;
      lo = std::min(lo, dt);
      hi = std::max(hi, dt);
    }
    AEROID_CHECK(count > 0);
    const double mean = sum / count;
    // The file's own rate, snapped to a whole number of Hz when it is one to
    // within 1e-4 (times printed with few digits: 60.00002 s after 600 samples).
    double rate = 1.0 / mean;
    if (std::round(rate) > 0 && std::abs(rate - std::round(rate)) <= 1e-4 * rate)
      rate = std::round(rate);
    const double dt = policy.sample_rate > 0 ? 1.0 / policy.sample_rate : 1.0 / rate;
    const bool has_gap = count < seg.end - seg.begin - 1;
    const bool uniform = !has_gap && (hi - lo) <= policy.uniform_tolerance * mean &&
                         std::abs(dt - mean) <= policy.uniform_tolerance * mean;

    Maneuver m;
    m.info = base;
    if (pieces.size() > 1) m.info.id = base.id + "_part" + std::to_string(k + 1);
    m.info.sample_rate = 1.0 / dt;
    m.info.start_time = t[seg.begin];
    m.sensors = map.sensors;
    m.quality = notes;
    const int n_in = seg.end - seg.begin;
    const std::span<const double> t_in(t.data() + seg.begin, n_in);
    if (uniform) {
      m.time = UniformGrid(0.0, dt, n_in);
      for (const auto& [name, x] : series.channels)
        m.channels[name] = Eigen::Map<const Eigen::VectorXd>(x.data() + seg.begin, n_in);
    } else {
      const int n = UniformGridSize(t[seg.begin], t[seg.end - 1], dt);
      const Eigen::VectorXd grid = UniformGrid(t[seg.begin], dt, n);
      for (const auto& [name, x] : series.channels)
        m.channels[name] =
            InterpolateLinear(t_in, std::span<const double>(x.data() + seg.begin, n_in), grid);
      m.time = UniformGrid(0.0, dt, n);
      m.quality.push_back({Severity::kWarning, "resampled", "",
                           "sample intervals from " + Fmt(lo) + " to " + Fmt(hi) + " s" +
                               (has_gap ? " with gaps" : "") + " (mean " + Fmt(mean) +
                               " s): resampled onto a uniform " + Fmt(1.0 / dt) +
                               " Hz grid by linear interpolation (" + std::to_string(n_in) +
                               " -> " + std::to_string(n) + " samples)",
                           n});
    }
    if (!m.info.mach && m.has("mach")) m.info.mach = m.at("mach").mean();
    if (!m.info.altitude && m.has("altitude")) m.info.altitude = m.at("altitude").mean();
    FlagImplausibleValues(&m);
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace aeroid
