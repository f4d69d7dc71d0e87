// Levenberg-Marquardt over many maneuvers at once, with global parameters
// shared by all maneuvers (instrument or aerodynamic parameters) and local
// parameters per maneuver (initial states, biases, wind). The cost is the
// paper's Eq. 5, L = 1/2 sum_k sum_i r_ki^2, with residuals already weighted
// (innovation / W_j) by the problem.
//
// Each iteration evaluates every maneuver's residuals and Jacobians in
// parallel (TBB, ParallelFor), reduces each maneuver to its normal-equation
// block at once (the Jacobian of the whole archive is never held), eliminates
// the local parameters per maneuver by a Schur complement, solves the reduced
// global system, and back-substitutes each maneuver's local step. Every sum
// runs in maneuver order, so the result is bitwise the same for any thread
// count. A trial step whose simulation diverges (Evaluate returns false: NaN,
// departure) is rejected like a step that raises the cost.
//
//   MyProblem problem(maneuvers);                      // implements MultiManeuverProblem
//   LmOptions options;  options.num_threads = 2;
//   MultiManeuverEstimate estimate = InitialEstimate(problem);   // or your own start
//   LmSummary summary = SolveMultiManeuver(problem, options, &estimate);
//   std::cout << summary.BriefReport();
//   ParameterStatistics stats = ComputeParameterStatistics(problem, estimate, options);
#pragma once

#include <algorithm>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace aeroid {

// One maneuver's weighted residuals and their Jacobians.
struct ManeuverResiduals {
  Eigen::VectorXd residuals;   // m_k weighted residuals
  Eigen::MatrixXd jac_global;  // m_k x num_global
  Eigen::MatrixXd jac_local;   // m_k x num_local(k)
  // Layout, for the residual statistics: the rows are sample-major with this
  // many output channels per sample (row i * channels_per_sample + c), so that
  // each channel's residuals form a time series. 1 = one series.
  int channels_per_sample = 1;
  // Per row, false where the sample has no measurement (the problem gives a
  // zero residual and Jacobian row there); such rows are not counted in N.
  // Empty = every row is a real measurement.
  std::vector<bool> measured;
  // Rows that are real measurements.
  int num_measured() const {
    return measured.empty() ? static_cast<int>(residuals.size())
                            : static_cast<int>(std::count(measured.begin(), measured.end(), true));
  }
};

class MultiManeuverProblem {
 public:
  virtual ~MultiManeuverProblem() = default;
  virtual int num_global() const = 0;
  virtual int num_maneuvers() const = 0;
  virtual int num_local(int k) const = 0;
  // Residuals of maneuver k at (global, local); Jacobians too if want_jacobians.
  // Returns false if the simulation diverged (the caller rejects the step).
  // Must be thread-safe for different k (called concurrently).
  virtual bool Evaluate(int k, const Eigen::VectorXd& global, const Eigen::VectorXd& local,
                        bool want_jacobians, ManeuverResiduals* out) const = 0;
  // Measured inputs carry noise too; a problem that knows its level gives
  // draws of the residuals with fresh input noise added (residuals only, the
  // same draw for the same k and `draw` every time), and the bounds then
  // count the estimates' scatter from input noise (ComputeParameterStatistics).
  virtual int num_input_noise_draws() const { return 0; }
  virtual bool EvaluateWithInputNoise(int /*k*/, int /*draw*/, const Eigen::VectorXd& /*global*/,
                                      const Eigen::VectorXd& /*local*/,
                                      ManeuverResiduals* /*out*/) const {
    return false;
  }
  // The data were corrected with estimated quantities (the kinematic
  // stage's calibration) whose own uncertainty the estimates inherit. A
  // problem that knows it gives directions j: the residuals with the data
  // changed by `sign` (+1 or -1) times the j-th column of a square root of
  // that covariance (residuals only), and the bounds then count the scatter
  // (ComputeParameterStatistics, covariance_calibration).
  virtual int num_data_perturbations() const { return 0; }
  virtual bool EvaluateWithDataPerturbation(int /*k*/, int /*j*/, double /*sign*/,
                                            const Eigen::VectorXd& /*global*/,
                                            const Eigen::VectorXd& /*local*/,
                                            ManeuverResiduals* /*out*/) const {
    return false;
  }
  // Noise of the data's own level added once more, to the measured inputs
  // and outputs: draw `draw` times `sign` (+1 or -1, an antithetic pair),
  // with Jacobians if asked. A problem that can gives true from
  // has_added_noise(); the estimates' noise bias (noise_bias.h) needs it.
  virtual bool has_added_noise() const { return false; }
  virtual bool EvaluateWithAddedNoise(int /*k*/, int /*draw*/, double /*sign*/,
                                      bool /*want_jacobians*/, const Eigen::VectorXd& /*global*/,
                                      const Eigen::VectorXd& /*local*/,
                                      ManeuverResiduals* /*out*/) const {
    return false;
  }
};

struct MultiManeuverEstimate {
  Eigen::VectorXd global;
  std::vector<Eigen::VectorXd> local;  // one per maneuver
  // Parameters held fixed at their current value (size num_global / num_local(k),
  // or empty = all free).
  std::vector<bool> global_fixed;
  std::vector<std::vector<bool>> local_fixed;
  // Box bounds on global parameters (empty = unbounded; +-inf entries allowed).
  Eigen::VectorXd global_lower, global_upper;
};

struct LmIteration;

struct LmOptions {
  int max_iterations = 50;             // LM iterations, >= 0
  double function_tolerance = 1e-8;    // stop when the relative cost decrease is below, (0, 1)
  double parameter_tolerance = 1e-10;  // stop when |step| <= tol * (|x| + tol), > 0
  double gradient_tolerance = 1e-12;   // stop when max |gradient| is below, >= 0
  double initial_lambda = 1e-3;        // initial damping relative to diag(H), > 0
  double max_lambda = 1e12;            // give up beyond this damping, > initial_lambda
  int num_threads = 0;                 // worker threads, 0 = all cores
  // Called after each accepted iteration, e.g. to show progress; empty = none.
  // Not an option of the solution (not visited, never in provenance).
  std::function<void(const LmIteration&)> on_iteration;
  template <typename V>
  void VisitFields(V& v) {
    v("max_iterations", max_iterations, "Levenberg-Marquardt iterations at most, >= 0", "");
    v("function_tolerance", function_tolerance,
      "relative cost decrease that ends the search, in (0, 1)", "");
    v("parameter_tolerance", parameter_tolerance, "relative step size that ends the search, > 0",
      "");
    v("gradient_tolerance", gradient_tolerance, "max |gradient| that ends the search, >= 0", "");
    v("initial_lambda", initial_lambda, "initial damping, relative to the Hessian diagonal, > 0",
      "");
    v("max_lambda", max_lambda, "damping beyond which the search gives up, > initial_lambda", "");
    v("num_threads", num_threads, "worker threads, 0 = all cores", "");
  }
  bool IsValid(std::string* error) const;
};

enum class LmTermination { kConverged, kMaxIterations, kNoProgress, kFailed };

struct LmIteration {
  int iteration = 0;
  double cost = 0.0;       // after the iteration
  double lambda = 0.0;     // damping used by the accepted step
  double step_norm = 0.0;  // of the accepted step (globals and locals)
  int rejected_steps = 0;  // trial steps rejected in this iteration
};

struct LmSummary {
  LmTermination termination = LmTermination::kFailed;
  std::string message;
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  int num_residuals = 0;         // real measurements (ManeuverResiduals::measured) in the cost
  int diverged_evaluations = 0;  // trial evaluations that returned false
  std::vector<LmIteration> history;
  std::vector<int> failed_maneuvers;  // maneuvers that diverged at the start point
  std::string BriefReport() const;
};

// Sets global to zeros and every local to zeros of the right size.
MultiManeuverEstimate ZeroEstimate(const MultiManeuverProblem& problem);

LmSummary SolveMultiManeuver(const MultiManeuverProblem& problem, const LmOptions& options,
                             MultiManeuverEstimate* estimate);

// Cramer-Rao bounds of the global parameters at the estimate, with the locals
// eliminated (the undamped Schur complement S of the information matrix,
// residuals weighted as the problem weights them), under two assumptions:
//
//   white:   the residuals are white. covariance_white = s^2 S^-1 with
//            s^2 = residual_variance = 2L / (N - p): the weights are taken as
//            right up to one common factor, which the fit estimates.
//   colored: the residuals are coloured (correlated in time), as model error
//            and turbulence make them. Morelli & Klein (NASA CR-4637, 1994):
//            covariance_colored = S^-1 [sum_k Jt_k' R_k Jt_k] S^-1 * N / (N - p),
//            Jt_k the global Jacobian of maneuver k projected off its free
//            local columns, R_k block-diagonal over output channels, each
//            block the Toeplitz matrix of that channel's residual
//            autocorrelation estimated from the residuals (colored_residuals.h).
//            With white residuals of equal variance on every channel it
//            equals covariance_white. When the problem gives input-noise
//            draws (MultiManeuverProblem::num_input_noise_draws), the
//            scatter they cause is added: covariance_input = mean over draws
//            of d d', d = S^-1 sum_k Jt_k' (r_k(draw) - r_k), the
//            Gauss-Newton step that draw's input noise moves the estimate by
//            (the bounds otherwise take the inputs as exact, and at 0.02 deg
//            of elevator noise the F-16 demo's Cm_q moved by 26 of them).
//            Likewise the data perturbations (num_data_perturbations: the
//            calibration's covariance): covariance_calibration = sum over
//            directions j of d_j d_j', d_j = S^-1 sum_k Jt_k' (r_k(+j) -
//            r_k(-j)) / 2, the estimate's first-order change when the
//            calibration moves by one column of its covariance's square root.
//
// crlb_* = sqrt(diag(covariance_*)): 0 for fixed globals, +inf for
// unidentifiable ones. The coloured bound is the one to compare errors with
// (and the one that flags estimates); the white one is shown beside it.
// N counts only real measurements, p the free globals and free locals.
struct ParameterStatistics {
  Eigen::VectorXd crlb_white;          // per global, white residuals, scaled by s^2
  Eigen::VectorXd crlb_colored;        // per global, Morelli-Klein coloured residuals
  Eigen::MatrixXd covariance_white;    // num_global x num_global (zero rows/cols for fixed)
  Eigen::MatrixXd covariance_colored;  // the same, coloured (input and calibration shares included)
  Eigen::VectorXd crlb_input;          // per global, the input-noise share alone (0 = none)
  Eigen::MatrixXd covariance_input;    // num_global x num_global, zero without draws
  Eigen::VectorXd crlb_calibration;    // per global, the calibration's share alone (0 = none)
  Eigen::MatrixXd covariance_calibration;  // num_global x num_global, zero without perturbations
  Eigen::MatrixXd correlation;         // of covariance_white (of S^-1: the information alone)
  int rank = 0;                        // numerical rank of the reduced information matrix
  int num_free = 0;
  // Free globals that the data cannot identify: involved in a near-null
  // direction of the information matrix (rank deficiency or condition > 1e12).
  std::vector<int> unidentifiable;
  double residual_variance = 0.0;  // s^2 = 2L / (N - p)
  int num_residuals = 0;           // N: real measurements
  int num_parameters = 0;          // p: free globals + free locals of the maneuvers used
};
ParameterStatistics ComputeParameterStatistics(const MultiManeuverProblem& problem,
                                               const MultiManeuverEstimate& estimate,
                                               const LmOptions& options);

}  // namespace aeroid
