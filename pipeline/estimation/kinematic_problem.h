// The kinematic data-compatibility problem as a MultiManeuverProblem: the
// residuals of maneuver k are its EKF innovations divided by the channel
// weights W_j (paper Eq. 5), sample-major over the channels the maneuver has;
// the parameters are the free instrument parameters (global) and the free
// initial states / wind of each maneuver (local). Fixed parameters keep the
// values held here.
//
// Exact Jacobians: the filter runs on ceres::Jet<double, kKinJetWidth>, with
// the free parameters seeded kKinJetWidth columns at a time (one filter pass
// per chunk of columns; e.g. 14 free globals + 7 locals = 3 passes). Width 8
// keeps the Jet small enough for registers while wasting at most 7 columns.
//
//   KinematicProblem problem(&data, layout, noise, weights);
//   MultiManeuverEstimate est = problem.InitialEstimate();
//   SolveMultiManeuver(problem, lm_options, &est);
#pragma once

#include <limits>

#include <array>
#include <vector>

#include "estimation/extended_kalman_filter.h"
#include "estimation/kinematic_model.h"
#include "estimation/multi_maneuver_lm.h"

namespace aeroid {

inline constexpr int kKinJetWidth = 8;

// Which parameters are free, and the values of all (free ones: the start).
struct KinematicLayout {
  std::vector<int> free_global;        // indices into the kin::kNumGlobal globals, ascending
  std::vector<int> free_local;         // indices into the kin::kNumLocal locals, ascending
  Eigen::VectorXd global;              // kin::kNumGlobal values
  std::vector<Eigen::VectorXd> local;  // per maneuver, kin::kNumLocal values
  // Bound on the free output delays, |tau| <= max_delay_s (the comparison
  // window's margin; the aerodynamic mode reads at most 16 samples back).
  double max_delay_s = std::numeric_limits<double>::infinity();
};

class KinematicProblem : public MultiManeuverProblem {
 public:
  // `data` must outlive the problem. layout.local.size() == data->size().
  KinematicProblem(const std::vector<KinematicData>* data, KinematicLayout layout,
                   KinematicNoise noise, std::array<double, kKinOutputs> weights);

  int num_global() const override { return static_cast<int>(layout_.free_global.size()); }
  int num_maneuvers() const override { return static_cast<int>(data_->size()); }
  int num_local(int k) const override { return static_cast<int>(layout_.free_local.size()); }
  bool Evaluate(int k, const Eigen::VectorXd& global, const Eigen::VectorXd& local,
                bool want_jacobians, ManeuverResiduals* out) const override;

  // The free values held in the layout, as a start for the solver.
  MultiManeuverEstimate InitialEstimate() const;
  // All kin::kNumGlobal / kNumLocal values with the free ones taken from `est`.
  Eigen::VectorXd FullGlobal(const Eigen::VectorXd& free_global) const;
  Eigen::VectorXd FullLocal(const Eigen::VectorXd& free_local, int k) const;
  // Stores the estimate's free values into the layout (the held values).
  void Adopt(const MultiManeuverEstimate& est);

  // The double-precision filter of maneuver k at the held parameter values.
  bool RunFilter(int k, bool want_states, KinematicFilterOutput<double>* out) const;

  // Channels maneuver k contributes residuals for: the outputs in model
  // order (0..6), then the force pseudo-measurements it has (kForceZ,
  // kForceY) when the noise uses them.
  static constexpr int kForceZ = kKinOutputs, kForceY = kKinOutputs + 1;
  const std::vector<int>& channels(int k) const { return channels_[k]; }
  const KinematicData& data(int k) const { return (*data_)[k]; }
  const KinematicLayout& layout() const { return layout_; }
  const KinematicNoise& noise() const { return noise_; }
  const std::array<double, kKinOutputs>& weights() const { return weights_; }
  void set_noise(const KinematicNoise& noise) { noise_ = noise; }
  void set_weights(const std::array<double, kKinOutputs>& w) { weights_ = w; }
  // Weights of the force pseudo-measurements (z, y) [m/s^2], 1 until set.
  const std::array<double, 2>& force_weights() const { return force_weights_; }
  void set_force_weights(const std::array<double, 2>& w) { force_weights_ = w; }

 private:
  double Weight(int ch) const {
    return ch < kKinOutputs ? weights_[ch] : force_weights_[ch - kKinOutputs];
  }
  template <typename T>
  void FillResiduals(int k, const KinematicFilterOutput<T>& f, ManeuverResiduals* out) const;

  const std::vector<KinematicData>* data_;
  KinematicLayout layout_;
  KinematicNoise noise_;
  std::array<double, kKinOutputs> weights_;
  std::array<double, 2> force_weights_ = {1.0, 1.0};
  std::vector<std::vector<int>> channels_;
};

}  // namespace aeroid
