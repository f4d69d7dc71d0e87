// Grading identified values against the truth of a synthetic archive
// (`aeroid simulate` writes it to <archive>/truth/): what the demo prints at
// its end and the coverage benchmark (tools/bench_coverage.cc) pools over
// seeds. Each estimate gets its error in units of its bounds.
//   std::vector<GradedEstimate> g = GradeModelAgainstTruth("out/model.h5", "out/archive/truth");
//   std::cout << GradingReport("estimate", g);
#pragma once

#include <string>
#include <vector>

namespace aeroid {

struct GradedEstimate {
  std::string name;
  double truth = 0.0, value = 0.0;
  double bound_white = 0.0;    // the white-residual Cramer-Rao bound the artifact reports
  double bound_colored = 0.0;  // the coloured-residual one, 0 where the artifact has none
  bool flagged = false;        // the stage flagged it as biased: its bound does not hold
  // The estimate stage found it tau-sensitive (moved by more than its bound
  // between the schedule's last two cases): its bound may be too small.
  bool tau_sensitive = false;
  // A knot beyond the flown envelope (the stage's /estimates/beyond_envelope):
  // the spline's extrapolation, its bound not the data's.
  bool beyond_envelope = false;
  // Its truth is the truth increment's value at its knot (truth_at_knot.h): a
  // parameter of another basis than the truth's.
  bool at_knot = false;
  // The bound a user compares with: the coloured one when there is one.
  double bound() const { return bound_colored > 0.0 ? bound_colored : bound_white; }
  double off_by() const;  // |value - truth| / bound
};

// The model artifact's estimated globals (increment knots by name, K_e,
// instrument biases) against truth/increment.toml and truth/truth.toml;
// knots held as not excited are left out. An instrument bias bias.<channel>
// is what the calibration the estimate ran on left of the true bias:
// (b_true - b_cal) / (1 + k_cal), so `calibration_artifact` should be that
// calibration (empty = none was applied: the true bias). InputError for
// unreadable files.
// An increment parameter's truth is the truth increment's parameter of its
// name, or 0 when the truth has no term of its coefficient, or else the truth
// increment's value at its knot (truth_at_knot.h: CL.alpha_mach[2,3] against
// the truth's CL.alpha spline at that knot's alpha). One that has none of
// these (truth_at_knot.h says when) is left out, its name going to
// `no_truth`, if given.
std::vector<GradedEstimate> GradeModelAgainstTruth(const std::string& model_artifact,
                                                   const std::string& truth_dir,
                                                   const std::string& calibration_artifact = "",
                                                   std::vector<std::string>* no_truth = nullptr);
// The calibration's free instrument parameters (biases, scale factors, delays).
std::vector<GradedEstimate> GradeCalibrationAgainstTruth(const std::string& calibration_artifact,
                                                         const std::string& truth_dir);

// A table: estimate, truth, value +- bound, off by; then how many lie within
// 2 and 3 bounds, and the names of those without a truth (`no_truth`).
std::string GradingReport(const std::string& title, const std::vector<GradedEstimate>& graded,
                          const std::vector<std::string>& no_truth = {});

}  // namespace aeroid
