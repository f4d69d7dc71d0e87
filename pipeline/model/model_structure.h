// Reads and writes the model structure of the incremental model: a TOML file
// (documented, with a complete example, in schemas/model_structure.md) that
// lists the reference geometry, named knot sets and the terms of each
// coefficient. Presets are in workflows/structures/. Every mistake (unknown
// coefficient or variable, knots not increasing, wrong count of initial
// values, duplicate term, bad unit, unknown key) is an InputError naming the
// file and line.
//
//   IncrementModel model = LoadModelStructure("workflows/structures/f14_table5.toml");
//   std::string text = WriteModelStructureToml(model);   // canonical, SI, current values
//
// The model layer is below io/artifact.h, so the written text (plus
// parameter_names()/parameter_values()) is what a later stage stores in its
// artifact; loading that text again gives the same model.
#pragma once

#include <string>

#include <toml++/toml.h>

#include "model/increment_model.h"

namespace aeroid {

IncrementModel LoadModelStructure(const std::string& path);
// `where` names the source in messages (a file name or "<config>").
IncrementModel LoadModelStructureString(const std::string& text, const std::string& where);
// The spec of a parsed table, not yet built (Build validates the rest).
IncrementModelSpec ReadModelStructureSpec(const toml::table& table, const std::string& where);

// Canonical text of the model: reference values in SI, knots inline in SI,
// the current parameter values as `initial` and the current free mask as
// `free`. Deterministic; loading it reproduces names, values and free set.
std::string WriteModelStructureToml(const IncrementModel& model);

}  // namespace aeroid
