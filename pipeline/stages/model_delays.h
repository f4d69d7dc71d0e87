// What a model artifact of the estimate stage says of the instruments it was
// fitted with: the estimate stage's options as it ran them, and the
// air-data delays it used (estimated, with their bounds, or held). The
// validation simulates with them, and the kinematic stage takes the delays
// from it (KinematicOptions::delays_from_model): in turbulence the
// kinematic mode gets them late, the aerodynamic mode does not.
//   const std::array<ModelAirDataDelay, 3> d = ModelAirDataDelays("out/model.h5");
//   if (d[1].estimated) use(d[1].value, d[1].crlb_colored);  // alpha
#pragma once

#include <array>
#include <string>

#include "io/provenance.h"
#include "stages/estimate.h"

namespace aeroid {

// The estimate stage's options stored in the model artifact's provenance,
// read field by field by EstimateOptions' own visitor (a key it no longer
// has is ignored: older artifacts). InputError names the file and object.
EstimateOptions EstimateOptionsOfModel(const std::string& model_artifact);
// The same from its provenance, already read.
EstimateOptions EstimateOptionsOfModel(const Provenance& provenance,
                                       const std::string& model_artifact);

struct ModelAirDataDelay {
  std::string channel;  // "airspeed", "alpha", "beta"
  double value = 0.0;   // s, as the model's estimation used it
  bool estimated = false;  // "delay.<channel>" among the model's estimates
  double crlb_white = 0.0, crlb_colored = 0.0;  // s; 0 where held
  // The estimate stage found it tau-sensitive (ModelArtifact::tau_sensitive):
  // its bound does not cover the filter's time constant.
  bool tau_sensitive = false;
};

// The airspeed, alpha and beta delays the model was fitted with: each
// estimated one at its estimate, the others at the options' air_data_delays_s
// as the estimate ran (0 where none). InputError names the file; a model
// fitted with sensor_model = "cg" (no delay modelled) is refused.
std::array<ModelAirDataDelay, 3> ModelAirDataDelays(const std::string& model_artifact);

}  // namespace aeroid
