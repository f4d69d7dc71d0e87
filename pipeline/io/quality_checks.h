// The data-quality checks of ingest, on a mapped raw series (io/map_channels.h)
// before it becomes a uniform maneuver: time must increase; short runs of
// missing values are filled by interpolation and longer ones drop an optional
// channel (or fail a required one); gaps in the sample times split the record
// or are bridged or fail, as the policy says; values outside a channel's
// plausible range are flagged. Every finding lands in the quality report.
//   QualityPolicy policy;            // split at gaps longer than 1.5 sample intervals
//   CheckTimeIncreasing(series);     // InputError "m007.csv:412 (time): ..."
//   RepairMissingValues(map, policy, &series);
//   std::vector<TimeSegment> parts = SegmentsAtGaps(series, policy, &series.issues);
#pragma once

#include <string>
#include <vector>

#include "core/maneuver.h"
#include "io/channel_map.h"
#include "io/map_channels.h"

namespace aeroid {

enum class GapPolicy { kSplit, kInterpolate, kFail };
GapPolicy ParseGapPolicy(const std::string& name);  // "split", "interpolate", "fail"

struct QualityPolicy {
  GapPolicy gap_policy = GapPolicy::kSplit;
  double gap_factor = 1.5;            // an interval > gap_factor * median interval is a gap
  double uniform_tolerance = 1e-3;    // relative spread of intervals accepted as uniform
  int max_fill_samples = 5;           // longest run of missing samples filled by interpolation
  double min_segment_duration = 1.0;  // s; shorter pieces after a split are dropped
  double sample_rate = 0.0;           // Hz of the output grid; 0 = the file's own rate
};

// InputError naming the file and line of the first sample whose time is not
// greater than the one before.
void CheckTimeIncreasing(const RawSeries& series);

// Fills runs of at most policy.max_fill_samples missing samples by linear
// interpolation (the nearest value at the ends); a channel with a longer run
// is dropped if optional, an InputError if required. Reports what it did.
void RepairMissingValues(const ChannelMap& map, const QualityPolicy& policy, RawSeries* series);

// Throws InputError listing the required channels of the map absent from the series.
void CheckRequiredChannels(const ChannelMap& map, const RawSeries& series);

struct TimeSegment {
  int begin = 0;  // first sample
  int end = 0;    // one past the last sample
};

// Median sample interval of times t (strictly increasing, >= 2 samples).
double MedianInterval(const std::vector<double>& t);

// The pieces of the series between gaps, per the gap policy (kInterpolate and
// no gaps give one piece; kFail throws at the first gap). Dropped short pieces
// and each gap are reported in `issues`.
std::vector<TimeSegment> SegmentsAtGaps(const RawSeries& series, const QualityPolicy& policy,
                                        std::vector<QualityIssue>* issues);

// Adds a "range" warning for each channel with samples outside its plausible range.
void FlagImplausibleValues(Maneuver* maneuver);

}  // namespace aeroid
