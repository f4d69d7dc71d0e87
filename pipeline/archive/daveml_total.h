// The total model as one DAVE-ML file: the aircraft's baseline DAVE-ML (its
// variables, tables and functions as they are) with the identified
// increment's variables added, fed from the baseline's own inputs where the
// aircraft config binds both to the same flight variable or control (with the
// unit conversion and binding scale written out), and its outputs summed:
// each of the six baseline coefficient outputs keeps its name (and units) on
// a new variable baseline + increment, the baseline's own one is renamed
// "baseline_<name>" and no longer an output. A stability-axis baseline gets
// the increment rotated back into its axes. Increment inputs the baseline
// lacks (e.g. mach, qbar) become inputs of their own (SI). The checkData is
// replaced by staticShots of aeroid's evaluation of the total.
//
//   TotalDaveMlResult t = TotalDaveMl(aircraft, increment, version, header, 8);
//   if (t.xml.empty()) std::cerr << t.why_not;   // e.g. baseline not DAVE-ML
#pragma once

#include <array>
#include <random>
#include <string>
#include <vector>

#include "archive/daveml_export.h"
#include "archive/model_archive.h"
#include "archive/model_export.h"
#include "model/aircraft.h"
#include "model/daveml_model.h"

namespace aeroid {

// One input of the total file.
struct TotalInput {
  std::string var_id, name, units;    // as the file declares it
  UnitConversion to_si;               // file units -> SI
  double min_si = 0.0, max_si = 0.0;  // sampling range (SI)
  int baseline_input = -1;            // index into the baseline model's inputs, or -1
  int increment_input = -1;           // index into the increment program's inputs, or -1
};

struct TotalLayout {
  std::vector<TotalInput> inputs;
  // Per increment program input: the total input it comes from and the
  // aircraft binding (baseline_input = scale * variable + offset), or a
  // total input of its own (scale 1, offset 0).
  std::vector<int> increment_source;
  std::vector<double> increment_scale, increment_offset;
  // The baseline's axes (aircraft config): body CX CY CZ Cl Cm Cn, or
  // stability CD CY CL Cl_s Cm Cn_s, into which the increment is rotated back.
  bool stability_axes = false;
  std::array<int, 6> baseline_outputs{};    // baseline model output indices, in role order
  std::array<std::string, 6> output_names;  // standard names of the total's outputs
};

struct TotalDaveMlResult {
  std::string xml;      // empty when the total cannot be written ...
  std::string why_not;  // ... and why
  TotalLayout layout;
};

TotalDaveMlResult TotalDaveMl(const Aircraft& aircraft, const LoadedIncrement& increment,
                              const ModelVersion& version, const ExportHeader& header,
                              int check_points);

// The layout alone (empty inputs and why_not set when impossible).
TotalLayout TotalModelLayout(const Aircraft& aircraft, const LoadedIncrement& increment,
                             const ModelVersion& version, std::string* why_not);

// SI values of the total's inputs at a random point of its sampling ranges.
std::vector<double> TotalPoint(const TotalLayout& layout, std::mt19937_64* rng);

// aeroid's evaluation of the total at SI inputs: the baseline through
// DaveMlModel plus the increment through IncrementModel (CX..Cn, SI).
std::array<double, 6> TotalReference(const TotalLayout& layout, const DaveMlModel& baseline,
                                     const LoadedIncrement& increment,
                                     const std::vector<double>& inputs_si);

// Body-axis coefficients (CX CY CZ Cl Cm Cn) in stability axes (CD CY CL
// Cl_s Cm Cn_s): the inverse of increment_forces.h's rotation.
std::array<double, 6> StabilityFromBody(double alpha, const std::array<double, 6>& body);

// Body-axis coefficients (CX CY CZ Cl Cm Cn) in stability axes (CD CY CL
// Cl_s Cm Cn_s): the inverse of increment_forces.h's rotation.
std::array<double, 6> StabilityFromBody(double alpha, const std::array<double, 6>& body);

// The aircraft's baseline DAVE-ML model, or null if it is none.
const DaveMlModel* BaselineDaveMl(const Aircraft& aircraft);

}  // namespace aeroid
