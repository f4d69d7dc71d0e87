// The conformance check of a DAVE-ML model: evaluates every checkData
// staticShot of the file and compares each checkOutputs signal with its
// tolerance (in the signal's own units). internalValues, which carry no
// tolerance, are compared too and reported, but do not fail a case.
//   StaticShotReport report = CheckStaticShots(LoadDaveMl("F16_aero.dml"));
//   std::cout << report.BriefReport();      // one line per case + the worst error
//   return report.ok() ? 0 : 1;
#pragma once

#include <string>
#include <vector>

#include "model/daveml_model.h"

namespace aeroid {

struct StaticShotSignalResult {
  std::string signal;  // name or varID as the file gives it
  std::string units;
  double expected = 0.0, computed = 0.0, error = 0.0, tol = 0.0;
  bool passed = false;
};

struct StaticShotCase {
  std::string name;
  int line = 0;
  std::vector<StaticShotSignalResult> outputs;
  int outputs_failed = 0;
  double worst_error = 0.0;  // max |computed - expected| over the outputs
  double worst_ratio = 0.0;  // max error / tol
  std::string worst_signal;
  // internalValues: max |computed - expected| / max(1, |expected|) and where.
  double worst_internal_error = 0.0;
  std::string worst_internal_var;
  bool passed() const { return outputs_failed == 0; }
};

struct StaticShotReport {
  std::string source;
  std::vector<StaticShotCase> cases;
  int cases_passed = 0, cases_failed = 0;
  double worst_ratio = 0.0;  // max error / tol over every case
  bool ok() const { return cases_failed == 0 && !cases.empty(); }
  // One line per case (name, worst error against its tolerance) and a summary.
  std::string BriefReport() const;
  // Also every output signal: expected, computed, error, tol.
  std::string FullReport() const;
};

// Absolute tolerance for a checkOutputs signal without <tol>.
inline constexpr double kDefaultStaticShotTolerance = 1e-6;

// Throws InputError if a signal names no input/output of the model or gives a
// unit of the wrong kind.
StaticShotReport CheckStaticShots(const DaveMlModel& model);

}  // namespace aeroid
