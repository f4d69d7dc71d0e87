// From a mapped raw series to canonical maneuvers on uniform time grids: runs
// the quality checks (io/quality_checks.h), splits at gaps when the policy
// says so, resamples a non-uniform piece by linear interpolation (and says so
// in the quality report), flags implausible values and fills in the metadata.
//   ManeuverInfo base;  base.id = "hfb320_1_10";  base.source_file = path; ...
//   std::vector<Maneuver> ms = BuildManeuvers(std::move(series), map, policy, base);
// One piece keeps base.id; several are named <id>_part1, <id>_part2, ...
// Maneuver time starts at 0; info.start_time keeps the source time of the first sample.
#pragma once

#include <vector>

#include "core/maneuver.h"
#include "io/channel_map.h"
#include "io/map_channels.h"
#include "io/quality_checks.h"

namespace aeroid {

std::vector<Maneuver> BuildManeuvers(RawSeries series, const ChannelMap& map,
                                     const QualityPolicy& policy, const ManeuverInfo& base);

}  // namespace aeroid
