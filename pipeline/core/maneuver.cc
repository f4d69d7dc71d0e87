// Accessors of the canonical maneuver (see maneuver.h).
#include "core/maneuver.h"

#include "core/error.h"

namespace aeroid {

const Eigen::VectorXd& Maneuver::at(const std::string& channel) const {
  auto it = channels.find(channel);
  AEROID_CHECK_MSG(it != channels.end(), "maneuver " + info.id + " has no channel " + channel);
  return it->second;
}

const Eigen::VectorXd& Maneuver::Require(const std::string& channel,
                                         const std::string& needed_by) const {
  auto it = channels.find(channel);
  if (it == channels.end()) {
    throw InputError(info.source_file.empty() ? info.id : info.source_file,
                     "channel '" + channel + "' is missing but " + needed_by + " needs it",
                     "Map a source column to '" + channel +
                         "' in the channel map, or leave this "
                         "maneuver out");
  }
  return it->second;
}

}  // namespace aeroid
