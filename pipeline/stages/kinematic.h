// The kinematic (data-compatibility) stage: estimates the instrument errors
// that make the inertial and air-data channels of many maneuvers agree (EKF
// innovations, Levenberg-Marquardt over all maneuvers at once, noise levels by
// the innovations likelihood), reports what the data cannot identify, flags
// inconsistent maneuvers, and writes the calibration artifact.
//   KinematicOptions o;  o.inputs = {"m/elv1.h5", "m/ail1.h5"};  o.output = "cal.h5";
//   KinematicSummary s = RunKinematic(o);  std::cout << s.BriefReport();
#pragma once

#include <string>
#include <vector>

#include "core/maneuver.h"
#include "core/renamed_key.h"
#include "estimation/calibration.h"
#include "estimation/multi_maneuver_lm.h"
#include "stages/batch.h"

namespace aeroid {

enum class KinematicPrediction;  // estimation/extended_kalman_filter.h

struct KinematicOptions {
  // Maneuver artifacts (schema aeroid.maneuver) to process together.
  std::vector<std::string> inputs;
  // Calibration artifact to write; "" = write nothing.
  std::string output;
  // Output channels fitted (subset of airspeed alpha beta phi theta psi altitude).
  std::vector<std::string> outputs = {"airspeed", "alpha", "beta",    "phi",
                                      "theta",    "psi",   "altitude"};
  // Free instrument parameters by name (b_<ch> bias, k_<ch> scale factor,
  // tau_<out> delay, d{x,y,z}_air / d{x,y,z}_acc sensor offsets).
  std::vector<std::string> free = {"b_ax", "b_ay", "b_az",    "b_p",     "b_q",
                                   "b_r",  "b_V",  "b_alpha", "k_alpha", "b_beta"};
  // Free per-maneuver parameters (u0 v0 w0 phi0 theta0 psi0 h0 wind_n wind_e wind_d).
  std::vector<std::string> free_local = {"u0", "v0", "w0", "phi0", "theta0", "psi0", "h0"};
  // Start (free) or held (fixed) values other than 0: "name=value" in SI, e.g. "tau_alpha=0.05".
  std::vector<std::string> values;
  // A model artifact of the estimate stage whose air-data delays this
  // calibration holds (tau_V, tau_alpha, tau_beta; over `free` and
  // `values`): in turbulence the kinematic mode takes the air data for late
  // (BENCHMARKS.md "Why the kinematic stage takes the air data for late"),
  // the aerodynamic mode, which models the aircraft's response to the gust,
  // does not. The second calibration of a turbulent archive (kinematic,
  // estimate with instrument_delays, kinematic again with this, estimate
  // again): on the demo's seed 1 the 13 other instrument parameters then lie
  // within 2 bounds of the truth (k_alpha 0.7 bounds, was 1.5; b_alpha 0.5).
  // "" = none (the default).
  std::string delays_from_model;
  // A calibration artifact of this stage to start from ("" = none, the
  // default): the fits start at its instrument parameters (those free here;
  // held ones keep `values` and delays_from_model), its noise levels
  // (outputs, inputs, gust rms) and the initial states of the maneuvers it
  // fitted (by id; the others from their measurements) instead of zeros and
  // the data's own noise estimates; noise_cycles then counts the noise
  // updates after those levels. The "before" statistics stay at the a priori
  // values, and unidentifiable parameters are held there. The workflow's
  // second calibration (recalibrate) starts from the first with no noise
  // cycles: only the held air-data delays differ, so its one fit starts
  // near its optimum (demo: 2 LM iterations and 11 CPU-s against 10 and 75
  // cold; BENCHMARKS.md "The second calibration warm-started").
  std::string start_calibration;
  bool use_angular_accelerations = true;  // use pdot qdot rdot when recorded, else differentiate
  // Largest output delay |tau| [s] the fit may need, > 0: channels with a free
  // or non-zero delay are compared on the samples this far from both ends.
  double max_delay = 0.5;
  int noise_cycles = 2;                 // noise-likelihood updates between LM fits, >= 0
  int noise_sweeps = 1;                 // sweeps of the noise search per update, >= 1
  // Maneuvers the noise cycles use (every fit before the last and every
  // noise-likelihood update) when there are more: a fixed pseudo-random
  // subset (the ids that hash lowest); the last fit uses every maneuver,
  // starting from the subset's instrument parameters and noise levels, the
  // others' initial states fitted alone first. 0 = all (the default). On
  // large archives the noise cycles are most of the stage's cost; on the
  // 100-maneuver bench_pipeline archive, 50 halved the stage's CPU time and
  // graded as well against the truth on that one seed (mean |error| / bound
  // 0.85 against 0.90 for all, but k_alpha 2.1 bounds off against 0.4): not
  // yet enough to make it the default (BENCHMARKS.md "End-to-end pipeline").
  // >= 0.
  int noise_cycle_maneuvers = 0;
  double initial_velocity_sigma = 1.0;  // m/s, initial-state std of u v w, > 0
  double initial_angle_sigma = 0.01;    // rad, of phi theta psi, > 0
  double initial_altitude_sigma = 5.0;  // m, of h, > 0
  // Turbulence: three gust states (body-axis u, v, w, first-order
  // Gauss-Markov with time constants from the scale length and the
  // maneuver's airspeed, see extended_kalman_filter.h) whose rms the noise
  // cycles estimate with the other noise levels, starting from gust_rms.
  // On by default: in light turbulence the filter without them left the
  // vanes' bias and scale factor several bounds off and the identified
  // increment with them (twin-jet archive, 8 maneuvers: 7 of 11 estimates
  // within 3 coloured bounds, 11 of 11 within 2 with them). The textbook
  // posings (SIDPAC's HARV, FVSysID's ATTAS) have none and say so.
  bool gust_states = true;
  // The filter's step from sample to sample: "rk4" or "heun"
  // (estimation/extended_kalman_filter.h, KinematicPrediction). RK4 by
  // default: Heun's second-order error in the attitude does not average out
  // over an archive (1,000 demo maneuvers: b_q 3.6 bounds off with Heun in
  // both calibrations, 0.2 with RK4), for 3 % more instructions per Jacobian.
  std::string prediction = "rk4";
  double gust_scale_length = 533.4;  // m, Dryden L (1750 ft, MIL-F-8785C above 2000 ft), > 0
  double gust_rms = 0.5;             // m/s, start of the gust rms of each axis, > 0
  // With gust states: the accelerometers' normal and side force as
  // pseudo-measurements of the flow at the same instant, through a local
  // linear force model whose coefficients are filter states per maneuver
  // (estimation/kinematic_force_model.h), so that the gust is seen at its own
  // time and not only through the delayed vanes.
  // Experimental, off by default: on the demo's light turbulence (seed 1)
  // it took the vanes' delays from 6.1 / 4.2 bounds late to 2.1 / 2.5, but
  // left k_alpha and b_alpha 3.4-3.6 bounds off (1.3-1.5 without it), and
  // on seed 2 b_beta 8.1 bounds off; README "Force pseudo-measurements".
  bool force_states = false;
  // Start of the constant force terms' random walk, > 0 (estimated with the
  // other noise levels).
  double force_walk = 0.1;  // m/s^2 per sqrt(s)
  double flag_ratio = 3.0;           // flag a maneuver whose rms exceeds this x median, > 1
  int max_iterations = 30;           // LM iterations per fit, >= 1
  // Relative cost decrease that ends each fit before the last, in (0, 1):
  // they only start the noise update and the next fit (a continuation, as
  // the tau schedule's cases before its last); the last fit, whose
  // estimates and bounds are reported, runs to the solver's 1e-8.
  double continuation_tolerance = 1e-4;
  bool keep_states = true;           // store the reconstructed states
  int num_threads = 0;               // 0 = all cores

  static constexpr RenamedKey kRenamedKeys[] = {{"inputs", "maneuvers"}};
  template <typename V>
  void VisitFields(V& v) {
    v("maneuvers", inputs, "maneuver artifacts to process together", "");
    v("output", output, "calibration artifact to write (\"\" = none)", "");
    v("outputs", outputs, "output channels fitted", "");
    v("free", free, "free instrument parameters by name", "");
    v("free_local", free_local, "free per-maneuver parameters", "");
    v("values", values, "start or held values \"name=value\" (SI)", "");
    v("delays_from_model", delays_from_model,
      "model artifact whose air-data delays (estimated in the aerodynamic mode) are held here "
      "(\"\" = none)",
      "");
    v("start_calibration", start_calibration,
      "calibration artifact whose instrument parameters, noise levels and initial states the "
      "fits start from (\"\" = none)",
      "");
    v("use_angular_accelerations", use_angular_accelerations,
      "use recorded pdot qdot rdot (else differentiate the rates)", "");
    v("max_delay", max_delay,
      "largest output delay, > 0: free delays stay within +-max_delay, and delayed channels skip "
      "this much at the ends",
      "s");
    v("noise_cycles", noise_cycles, "noise-likelihood updates between fits, >= 0", "");
    v("noise_sweeps", noise_sweeps, "sweeps of the noise search per update, >= 1", "");
    v("noise_cycle_maneuvers", noise_cycle_maneuvers,
      "maneuvers (a fixed pseudo-random subset) the noise cycles use when there are more, the "
      "last fit all; 0 = all, >= 0",
      "");
    v("initial_velocity_sigma", initial_velocity_sigma, "initial std of u v w, > 0", "m/s");
    v("initial_angle_sigma", initial_angle_sigma, "initial std of phi theta psi, > 0", "rad");
    v("initial_altitude_sigma", initial_altitude_sigma, "initial std of h, > 0", "m");
    v("gust_states", gust_states, "turbulence (gust) states in the filter, rms estimated", "");
    v("prediction", prediction,
      "the filter's step between samples: rk4 (the inputs' cubic at the half step) or heun", "");
    v("gust_scale_length", gust_scale_length, "gust scale length L, > 0", "m");
    v("gust_rms", gust_rms, "start value of the gust rms per body axis, > 0", "m/s");
    v("force_states", force_states,
      "with gust states: normal and side force as pseudo-measurements of the flow "
      "(experimental)",
      "");
    v("force_walk", force_walk, "start of the force constant terms' random walk, > 0",
      "m/s^2/sqrt(s)");
    v("flag_ratio", flag_ratio, "flag a maneuver whose rms exceeds this times the median, > 1", "");
    v("max_iterations", max_iterations, "Levenberg-Marquardt iterations per fit, >= 1", "");
    v("continuation_tolerance", continuation_tolerance,
      "relative cost decrease ending each fit before the last (they only start the next), "
      "(0, 1)",
      "");
    v("keep_states", keep_states, "store the reconstructed states in the artifact", "");
    v("num_threads", num_threads, "worker threads, 0 = all cores", "");
  }
  bool IsValid(std::string* error) const;
  // `prediction` as the filter takes it (valid options only).
  KinematicPrediction Prediction() const;
};

// An air-data delay held at a model artifact's value (delays_from_model).
struct KinematicHeldDelay {
  std::string name;  // tau_V, tau_alpha, tau_beta
  double value = 0.0;
  bool estimated = false;  // by the model (else the model held it too)
  double crlb_white = 0.0, crlb_colored = 0.0;
  bool tau_sensitive = false;  // ModelAirDataDelay::tau_sensitive
};

struct KinematicEstimateLine {
  std::string name, unit;
  double value = 0.0;  // SI
  // Cramer-Rao bounds, SI (ParameterStatistics): white residuals scaled by the
  // fit, and coloured residuals (Morelli-Klein, the one to compare with).
  double crlb_white = 0.0, crlb_colored = 0.0;
  bool identifiable = true;
  bool biased = false;  // known biased on these data (MarkKnownBiases): the bound does not hold
};

struct KinematicSummary {
  BatchOutcome outcome;  // maneuvers loaded / failed (with reasons)
  int maneuvers_used = 0, num_free_global = 0, num_free_local = 0, rank = 0;
  // Maneuvers the noise cycles used (KinematicOptions::noise_cycle_maneuvers); 0 = all.
  int noise_cycle_maneuvers = 0;
  std::vector<KinematicEstimateLine> estimates;  // the free instrument parameters
  std::vector<std::string> unidentifiable;       // free parameters the data could not tell
  std::string delays_model;                      // delays_from_model, "" = none
  std::string start_calibration;                 // the warm start, "" = none
  std::vector<KinematicHeldDelay> held_delays;   // what it gave
  // Innovation rms per output channel over all maneuvers, before / after.
  std::array<double, kKinOutputs> rms_before{}, rms_after{};
  // Estimated gust rms per body axis u, v, w [m/s]; NaN without gust states.
  std::array<double, 3> gust_rms{};
  // Force pseudo-measurement rms (normal, side) [m/s^2]; NaN = not used.
  std::array<double, 2> force_rms{};
  std::vector<ItemFailure> flagged;  // inconsistent maneuvers and why
  LmSummary lm;                      // the last fit
  std::vector<int> fit_iterations;   // LM iterations of every fit, in order (refits included)
  // Filter runs of the (noise-cycle) archive of every noise-likelihood update, in order.
  std::vector<int> noise_evaluations;
  double initial_cost = 0.0, final_cost = 0.0, seconds = 0.0;
  Calibration calibration;
  // For the console: with the run time, failures counted (FailureLines on stderr).
  std::string BriefReport() const { return Report(true); }
  // What the artifact stores: no run time (same inputs, same bytes), failures listed.
  std::string ResultReport() const { return Report(false); }
  std::string Report(bool console) const;
};

// The options of the second calibration (a workflow's recalibrate = true):
// the first calibration's `first` options writing `output`, with the first
// model's air-data delays held (delays_from_model = first_model), started
// from the first calibration (start_calibration = first_calibration) and
// keeping its noise levels (noise_cycles = 0: the sensors and the air are
// those of the first; BENCHMARKS.md "The second calibration warm-started").
// The workflow, bench_coverage and bench_pipeline all calibrate again so.
KinematicOptions SecondCalibrationOptions(KinematicOptions first,
                                          const std::string& first_calibration,
                                          const std::string& first_model,
                                          const std::string& output);

// Reads options.inputs, runs, writes options.output (if set).
KinematicSummary RunKinematic(const KinematicOptions& options);
// The same on maneuvers already in memory (no artifact read; the output is
// still written if options.output is set). `failures`: maneuvers that failed to load.
KinematicSummary RunKinematicOnManeuvers(const KinematicOptions& options,
                                         const std::vector<Maneuver>& maneuvers,
                                         std::vector<ItemFailure> failures = {});

}  // namespace aeroid
