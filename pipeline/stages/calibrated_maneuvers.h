// Loading a stage's maneuver artifacts with the kinematic stage's calibration
// applied, as the structure and estimate stages both do: a file that cannot be
// read fails alone (recorded in `read`), a bad calibration stops the stage.
//   CalibratedManeuvers in = LoadCalibratedManeuvers(options.maneuvers, options.calibration);
//   // in.maneuvers, in.inputs (provenance: calibration first, then each maneuver), in.read
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/maneuver.h"
#include "estimation/calibration.h"
#include "io/provenance.h"
#include "stages/batch.h"

namespace aeroid {

struct CalibratedManeuvers {
  std::vector<Maneuver> maneuvers;         // the readable ones, in the order given
  std::vector<InputRecord> inputs;         // calibration (if any), then each maneuver read
  BatchOutcome read;                       // one item per path; failures name the file
  std::optional<Calibration> calibration;  // as read, when a path was given
};

// `calibration_path` "" = none. Throws InputError for an unreadable calibration.
// `use` says whether the data are moved to the CG and the delays undone
// (estimation/calibration.h, CalibrationUse).
CalibratedManeuvers LoadCalibratedManeuvers(const std::vector<std::string>& maneuver_paths,
                                            const std::string& calibration_path,
                                            const CalibrationUse& use = {});

// The velocity states' time constant (s) the calibration's turbulence calls
// for on these maneuvers (VelocityTauFromGusts at their median airspeed and
// sample interval); +inf without a calibration or a gust estimate.
double VelocityTauForManeuvers(const Calibration* calibration,
                               const std::vector<Maneuver>& maneuvers);

}  // namespace aeroid
