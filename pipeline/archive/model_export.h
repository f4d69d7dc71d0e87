// `aeroid models export`: one archived model version to the files a
// simulation loads. Formats:
//   daveml     OUTPUT (the total model: the aircraft's DAVE-ML baseline plus
//              the increment, daveml_total.h) and OUTPUT's stem +
//              "_increment.dml" (the increment alone), DAVE-ML 2.0
//   c          OUTPUT's stem + .h, .c and _test.c (c_export.h)
//   structure  the model structure TOML with the identified values as start
//              values: estimating from it makes this version the parent
// Check points (DAVE-ML staticShots, the C test vector) are drawn
// reproducibly from the version's envelope and computed by aeroid.
//
//   ExportOptions o; o.format = "daveml"; o.output = "f16_total.dml";
//   ExportSummary s = ExportModelVersion(archive, archive.Get("3fa9"), o);
#pragma once

#include <array>
#include <random>
#include <string>
#include <vector>

#include "archive/daveml_export.h"
#include "archive/increment_program.h"
#include "archive/model_archive.h"

namespace aeroid {

struct ExportOptions {
  std::string format = "daveml";  // daveml, c or structure
  std::string output;             // file to write (the others go beside it)
  // Aircraft config whose DAVE-ML baseline the total model adds the increment
  // to; "" = the one recorded in the model artifact. Its SHA-256 must be the
  // one the model was estimated with.
  std::string aircraft;
  int check_points = 8;  // staticShots / test vector points, 1..10000

  template <typename V>
  void VisitFields(V& v) {
    v("format", format, "daveml (total and increment), c, or structure", "");
    v("output", output, "file to write; the others go beside it", "");
    v("aircraft", aircraft, "aircraft config of the baseline, \"\" = the model's", "");
    v("check_points", check_points, "staticShots and test-vector points, 1..10000", "");
  }
  bool IsValid(std::string* error) const;
};

struct ExportSummary {
  std::vector<std::string> files;         // written
  std::string termination = "completed";  // or "increment_only": no DAVE-ML baseline to add to
  std::string message;
  std::string BriefReport() const;
};

ExportSummary ExportModelVersion(const ModelArchive& archive, const ModelVersion& version,
                                 const ExportOptions& options);

// The increment of an archived version (structure with its values).
struct LoadedIncrement {
  IncrementModel model;
  std::vector<double> values;
  IncrementProgram program;
};
LoadedIncrement LoadIncrement(const std::string& artifact_path);

// Uniform random point in the envelope, in program input order (SI).
std::vector<double> EnvelopePoint(const ModelVersion& version,
                                  const std::vector<IncrementVariable>& variables,
                                  std::mt19937_64* rng);
// The generator of a version's check points (seeded by its id).
std::mt19937_64 VersionRng(const ModelVersion& version);

// Provenance text for file headers.
ExportHeader VersionHeader(const ModelVersion& version, const std::string& title);

}  // namespace aeroid
