// Applying a channel map to a raw file: picks the source columns, converts
// them to SI canonical channels on the file's own time base, and marks
// missing values (NaN in the file, or a sentinel such as -3.402823e+38) as NaN
// with a quality issue saying how many. Nothing is filled or resampled here
// (io/quality_checks.h does that).
//   RawFile raw = ReadRawFile(map, "hfb320_1_10.asc");
//   RawSeries s = ApplyChannelMap(map, raw, nullptr);
//   s.channels.at("airspeed")[0];   // 106.03 m/s
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/maneuver.h"
#include "io/channel_map.h"
#include "io/raw_table.h"

namespace aeroid {

struct RawSeries {
  std::string source;           // data file path
  std::vector<double> time;     // s, as recorded (possibly non-uniform)
  std::string time_source;      // file the time came from (data or separate time file)
  std::vector<int> time_lines;  // 1-based source line of each sample (text files only)
  std::map<std::string, std::vector<double>> channels;  // canonical -> SI; NaN = missing
  std::vector<QualityIssue> issues;

  int size() const { return static_cast<int>(time.size()); }
  // "file:line" (or "file row N") of sample i, for messages.
  std::string RowWhere(int i) const;
};

// Reads the data file (and nothing else) the way the map says: delimited text
// with the map's header settings, or the .mat variables the map uses.
RawFile ReadRawFile(const ChannelMap& map, const std::string& data_path);

// Maps `data` (and the separate time file, when the map has one). A missing
// column of a required channel, a row-count mismatch or a missing time value
// is an InputError naming the file and channel; a missing optional column is a
// warning and the channel is left out.
RawSeries ApplyChannelMap(const ChannelMap& map, const RawFile& data, const RawFile* time_file);

}  // namespace aeroid
