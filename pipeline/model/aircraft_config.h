// Reads an Aircraft from its TOML config: reference geometry, mass
// properties (a DAVE-ML inertia file or constants), input channels with
// defaults and limits, the baseline aero model and the engine, each DAVE-ML
// model with a table binding its inputs to flight variables and channels.
// The layout is documented in schemas/aircraft.md; workflows/aircraft/f16.toml
// is the example. Relative paths are relative to the config file's folder.
//
//   Aircraft f16 = LoadAircraftConfig("workflows/aircraft/f16.toml");
#pragma once

#include <string>

#include <toml++/toml.h>

#include "model/aircraft.h"

namespace aeroid {

// Throws InputError naming the file, line and key of anything missing or wrong.
Aircraft LoadAircraftConfig(const std::string& path);
// The same from a parsed table; `path` names it in messages and anchors
// relative paths.
Aircraft AircraftFromToml(const toml::table& config, const std::string& path);

}  // namespace aeroid
