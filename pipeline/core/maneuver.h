// One flight-test maneuver in canonical form: a uniform time grid and a set of
// canonical channels (core/channels.h), all SI, plus what is known about where
// it came from and how good it is. This is the in-memory form of the maneuver
// artifact (schemas/maneuver.md) that ingest writes and every later stage reads.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace aeroid {

// Position of a sensor relative to the centre of gravity, body axes, m.
struct SensorPosition {
  Eigen::Vector3d position_body = Eigen::Vector3d::Zero();
};

enum class Severity { kInfo, kWarning, kError };

// One finding of the ingest checks: what, on which channel, how many samples.
struct QualityIssue {
  Severity severity = Severity::kWarning;
  std::string check;    // short id: "nan", "sentinel", "range", "gap", "resampled", ...
  std::string channel;  // canonical channel, or "" for the whole maneuver
  std::string message;  // one line a user can read
  int samples = 0;      // samples affected (0 if not applicable)
};

struct ManeuverInfo {
  std::string id;                  // unique within an archive, e.g. file stem
  std::string source_file;         // path as given to ingest
  std::string source_sha256;       // hash of the raw file
  std::string aircraft;            // from the channel map
  std::string maneuver_type;       // "doublet", "3211", "bank_to_bank", ... or "" if unknown
  std::optional<double> mach;      // nominal flight condition, where known
  std::optional<double> altitude;  // m
  std::map<std::string, std::string> configuration;  // e.g. {"flaps": "up", "stores": "clean"}
  double sample_rate = 0.0;                          // Hz, of the uniform grid
  double start_time = 0.0;                           // s, time of the first sample in the source
};

struct Maneuver {
  ManeuverInfo info;
  Eigen::VectorXd time;                             // s, uniform, strictly increasing
  std::map<std::string, Eigen::VectorXd> channels;  // canonical name -> SI samples
  std::map<std::string, SensorPosition> sensors;    // e.g. "alpha_vane", "accelerometer"
  std::vector<QualityIssue> quality;

  int num_samples() const { return static_cast<int>(time.size()); }
  bool has(const std::string& channel) const { return channels.count(channel) > 0; }
  // Samples of a channel; aborts if absent (check has() first, or use Require).
  const Eigen::VectorXd& at(const std::string& channel) const;
  // Samples of a channel; throws InputError naming the maneuver and channel if absent.
  const Eigen::VectorXd& Require(const std::string& channel, const std::string& needed_by) const;
};

}  // namespace aeroid
