// Non-template frame helpers (see frames.h).
#include "model/frames.h"

#include <algorithm>

namespace aeroid {

Eigen::Vector3d EulerFromBodyFromNed(const Eigen::Matrix3d& r) {
  const double theta = -std::asin(std::clamp(r(0, 2), -1.0, 1.0));
  return {std::atan2(r(1, 2), r(2, 2)), theta, std::atan2(r(0, 1), r(0, 0))};
}

}  // namespace aeroid
