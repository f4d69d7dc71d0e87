// Maneuver artifacts read with the calibration applied (see
// calibrated_maneuvers.h).
#include "stages/calibrated_maneuvers.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/sha256.h"
#include "io/maneuver_artifact.h"

namespace aeroid {

CalibratedManeuvers LoadCalibratedManeuvers(const std::vector<std::string>& maneuver_paths,
                                            const std::string& calibration_path,
                                            const CalibrationUse& use) {
  CalibratedManeuvers out;
  if (!calibration_path.empty()) {
    out.calibration = ReadCalibrationArtifact(calibration_path);
    out.inputs.push_back({calibration_path, Sha256OfFile(calibration_path), "calibration"});
  }
  for (const std::string& path : maneuver_paths) {
    ++out.read.items;
    try {
      Maneuver m = ReadManeuverArtifact(path);
      if (out.calibration) ApplyCalibration(*out.calibration, &m, use);
      out.inputs.push_back({path, Sha256OfFile(path), "maneuver"});
      out.maneuvers.push_back(std::move(m));
      ++out.read.succeeded;
    } catch (const InputError& e) {
      out.read.failures.push_back({path, e.what()});
    }
  }
  return out;
}

double VelocityTauForManeuvers(const Calibration* calibration,
                               const std::vector<Maneuver>& maneuvers) {
  const double inf = std::numeric_limits<double>::infinity();
  if (!calibration) return inf;
  std::vector<double> speeds, steps;
  for (const Maneuver& m : maneuvers) {
    const int n = m.num_samples();
    if (n < 2 || !m.has("airspeed")) continue;
    double sum = 0.0;
    int count = 0;
    for (int i = 0; i < n; ++i)
      if (std::isfinite(m.at("airspeed")[i])) sum += m.at("airspeed")[i], ++count;
    if (count == 0) continue;
    speeds.push_back(sum / count);
    steps.push_back((m.time[n - 1] - m.time[0]) / (n - 1));
  }
  if (speeds.empty()) return inf;
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  return VelocityTauFromGusts(*calibration, median(speeds), median(steps));
}

}  // namespace aeroid
