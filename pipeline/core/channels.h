// The canonical flight-data channels of aeroid: name, SI unit, meaning, and a
// physically plausible range. Every maneuver inside the pipeline uses these
// names and units; raw column names and units are mapped onto them at ingest
// (see schemas/channel_map.md). schemas/channels.md documents the same table
// and a test keeps the two in step.
//
// Axes: body axes (x forward, y right, z down) at the centre of gravity unless
// the channel says otherwise; accelerometer channels are specific force
// (about -9.81 m/s^2 on az in level flight) at the sensor position given in
// the channel map.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace aeroid {

enum class ChannelGroup {
  kTime,
  kControl,
  kEngine,
  kAirData,
  kInertial,
  kAttitude,
  kPosition,
  kMass
};

struct ChannelInfo {
  std::string_view name;  // canonical name, e.g. "alpha"
  std::string_view unit;  // SI unit string, e.g. "rad"
  ChannelGroup group;
  std::string_view description;  // one line, with axis/frame where it matters
  double plausible_min;          // SI; outside -> flagged at ingest
  double plausible_max;
};

// All canonical channels, in documentation order.
std::span<const ChannelInfo> CanonicalChannels();

// The channel of that name, or nullopt.
std::optional<ChannelInfo> FindChannel(std::string_view name);

std::string_view ChannelGroupName(ChannelGroup g);

}  // namespace aeroid
