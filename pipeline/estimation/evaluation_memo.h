// The last evaluation of one maneuver by the aerodynamic problem, kept
// unweighted (residuals and Jacobian rows in SI, before the division by W),
// so that a second request at the same point is answered without simulating
// it again, whatever the weights are by then. The ML relaxation asks for the
// normals at the point whose residuals gave the new R; the statistics, the
// case's fit and the stage's summary ask again at the final estimate
// (AeroProblem::Evaluate uses it; it is internal to the estimation layer).
//
// The key is everything the filter's result depends on that can change
// after the problem is built: the global and local values (compared bit for
// bit) and the filter settings (tau per state, clamped states, prediction).
// The weights are applied on the way out, by the same products the filter
// makes, so a kept result weighted gives the same bits as a fresh one. A
// residual request answered from an evaluation with Jacobians gets that
// evaluation's residuals: they can differ from a residual-only simulation's
// in the last bits (the dynamics round differently under autodiff), so the
// order of the requests decides those bits, never the thread count.
#pragma once

#include <mutex>

#include <Eigen/Core>

#include "estimation/multi_maneuver_lm.h"
#include "estimation/simple_filter.h"

namespace aeroid {

// Divides each row of `r` (residual, and Jacobian rows when present) by the
// weight W_j of its channel (rows sample-major, d.fitted order), as
// RunSimpleFilter does without FilterSettings::unit_weights: r * (1 / W).
void ApplyChannelWeights(const FilterData& d, ManeuverResiduals* r);

struct EvaluationMemo {
  std::mutex mutex;        // one maneuver is evaluated by one thread at a time
  bool valid = false;      // holds an evaluation
  bool ok = false;         // that evaluation did not diverge
  bool jacobians = false;  // `result` holds its Jacobians too
  Eigen::VectorXd global, local;
  FilterSettings settings;
  ManeuverResiduals result;  // unweighted

  // The maneuver's first evaluation, residuals only (unweighted), kept for
  // the problem's life: the stage's a priori fit asks for the start again
  // after the whole fit (an output-error case starts there, at the same tau),
  // and it is answered without a simulation. N x channels doubles per
  // maneuver.
  struct Start {
    bool valid = false, ok = false;
    Eigen::VectorXd global, local;
    FilterSettings settings;
    ManeuverResiduals result;  // residuals, channels_per_sample, measured
  } start;

  // Holds the evaluation at (global, local, settings), with Jacobians if asked.
  bool Matches(const Eigen::VectorXd& global_values, const Eigen::VectorXd& local_values,
               const FilterSettings& filter_settings, bool want_jacobians) const;
  // The start slot holds the residuals at (global, local, settings).
  bool StartMatches(const Eigen::VectorXd& global_values, const Eigen::VectorXd& local_values,
                    const FilterSettings& filter_settings) const;
};

}  // namespace aeroid
