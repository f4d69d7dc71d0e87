// Test models for the archive tests: a structure exercising every feature the
// exporters must carry (2-D tensor and 1-D splines, clamp and linear
// extrapolation, the low/high-Mach regimes, multipliers with powers and
// constants, the derived and stability-axis rates, body-axis coefficients),
// with pseudo-random knot values, written as a model artifact.
#pragma once

#include <string>
#include <vector>

#include "estimation/model_artifact.h"
#include "io/provenance.h"
#include "model/increment_model.h"

namespace aeroid::testing {

// The structure's TOML text (values all zero).
std::string RichStructureToml();

// The structure with knot values drawn from `seed` (order 0.01-0.1).
IncrementModel RichModel(unsigned seed);

// Writes a model artifact of `model` (every parameter estimated, bounds
// `bound_scale` * |value| + 1e-4) with `inputs` as its provenance and returns
// its path. `aircraft_source` is recorded as the artifact's aircraft config.
std::string WriteTestArtifact(const std::string& path, const IncrementModel& model,
                              const std::vector<InputRecord>& inputs,
                              const std::string& aircraft_source = "", double bound_scale = 0.1);

}  // namespace aeroid::testing
