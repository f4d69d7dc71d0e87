// The structure artifact (schema "aeroid.structure" version 1, layout in
// schemas/structure.md and schemas/structure.schema.toml): what the structure
// stage (aeroid-structure) finds and the estimate stage takes as its
// free-parameter set. It holds the candidates (every knot of every term, with
// its coefficient equation), per equation the best subsets of every size with
// their residuals and whether each size is proven optimal or only the best
// found within the time budget, the PSE / BIC / cross-validation / knee
// figures per size, the chosen size and why, and the selected parameters.
//
//   WriteStructureArtifact("out/structure.h5", artifact, provenance);   // atomic
//   StructureArtifact a = ReadStructureArtifact("out/structure.h5");
//   options.free_parameters = a.selected;                               // estimate
#pragma once

#include <string>
#include <vector>

#include "estimation/subset_selection.h"
#include "io/provenance.h"

namespace aeroid {

inline constexpr const char* kStructureSchema = "aeroid.structure";
inline constexpr int kStructureSchemaVersion = 1;

struct StructureArtifact {
  std::string path;  // set by the reader
  std::string aircraft_name, aircraft_source;
  std::string structure_toml;  // canonical model structure at the linearisation point
  // The linearisation point: "start values" or the model artifact's path;
  // the filter's tau (s) and the cost 1/2 sum r^2 there.
  std::string linearisation_point;
  double tau_s = 0.0;
  double cost = 0.0;
  int maneuvers = 0;  // maneuvers linearised (one accumulator each)
  // Every column of the linearised problem (increment parameters in model
  // order, then K_e when estimated) and its equation ("CL", ..., or "forced").
  std::vector<std::string> column_names, column_equations;
  // Per searched equation (and "all" for the whole-problem search): the
  // search and the size choice. Wall times are not stored (same inputs give
  // the same bytes); `column_names` of each is the list above.
  std::vector<EquationSelection> equations;
  std::vector<std::string> selected;  // the free-parameter set, model order
  // The flown envelope of the spline inputs and the knots beyond it that
  // `selected` holds with their terms (StructureOptions::keep_knots_beyond_envelope);
  // empty in artifacts written before them.
  std::string envelope;
  std::vector<std::string> kept_beyond_envelope;
  std::string report;                 // every equation's table
};

void WriteStructureArtifact(const std::string& path, const StructureArtifact& artifact,
                            const Provenance& provenance);
// Checks schema and version; InputError names the file and object.
StructureArtifact ReadStructureArtifact(const std::string& path);

}  // namespace aeroid
