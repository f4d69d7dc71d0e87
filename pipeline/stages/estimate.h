// The estimate stage (aeroid-estimate): identifies the increment's knot
// values and K_e from an archive of maneuver artifacts with the paper's
// simple filter and tau schedule, and writes the model artifact
// (estimation/model_artifact.h, schemas/model.md).
//
//   EstimateOptions options;
//   options.structure = "workflows/structures/hfb320_linear.toml";
//   options.maneuvers = {"out/hfb320_1_10.h5"};
//   options.output = "out/model.h5";
//   EstimateSummary summary = RunEstimate(options, aircraft);
//   std::cout << summary.BriefReport();
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/maneuver.h"
#include "core/renamed_key.h"
#include "estimation/calibration.h"
#include "estimation/maneuver_fit.h"
#include "estimation/model_artifact.h"
#include "estimation/tau_schedule.h"
#include "estimation/unmodelled_controls.h"
#include "io/provenance.h"
#include "model/aircraft.h"
#include "stages/aero_stage_options.h"
#include "stages/batch.h"

namespace aeroid {

struct EstimateOptions : AeroStageOptions {
  std::string structure;               // model structure TOML (workflows/structures/)
  std::vector<std::string> maneuvers;  // maneuver artifacts (.h5)
  std::string calibration;             // calibration artifact of the kinematic stage, "" = none
  std::string output;                  // model artifact to write (.h5)
  std::vector<double> taus_s = {0.05, 0.5, 1.0, 3.0};  // schedule, s, each > 0
  // The fitted channels, noise levels, corrections, instrument biases, K_e,
  // prediction, sensor model and delays: AeroStageOptions
  // (stages/aero_stage_options.h), shared with the structure stage.
  // "fixed": the weights W_j above (given, calibration, data, default) are
  // held; "ml": they only start the maximum-likelihood estimation of the
  // noise covariance with the parameters (estimation/ml_noise.h) in every case.
  std::string weights = "fixed";
  // With weights = "ml": the relative change of det R between relaxations
  // that ends them, in (0, 1). FVSysID's ml_oem2 stops at 1e-4.
  double ml_tolerance = 1e-7;
  // Channels whose value replaces the first sample's when every maneuver
  // starts (the textbook cases' fixed x0), and the values (SI); held, not
  // estimated. State outputs only (airspeed, alpha, beta, p, q, r, phi, theta, psi, altitude).
  std::vector<std::string> initial_channels;
  std::vector<double> initial_values;
  std::vector<std::string> instrument_delays;  // archive-wide air-data delays, estimated
  int input_noise_draws = 16;  // draws of the inputs' noise counted in the bounds, 0 = exact inputs
  // Antithetic pairs of added noise that estimate the bias the data's noise
  // causes through the filter's updates, removed from the estimates
  // (estimation/noise_bias.h); 0 = none. Each pair costs two Jacobian
  // evaluations of the archive. Not after an output-error last case.
  int noise_bias_pairs = 4;
  std::vector<std::string> free_parameters;  // increment parameters to estimate, [] = structure's
  std::string structure_selection;           // structure artifact: its selection is the free set
  double engine_scale_start = 1.0;           // K_e start, (0, 1]
  int max_iterations = 30;                   // LM iterations per case, >= 1
  double function_tolerance = 1e-6;          // relative cost decrease that ends a case, (0, 1)
  // ... that ends each case before the last (steps of the continuation that
  // only start the next; the last gives the estimates), (0, 1); the larger
  // of this and function_tolerance is used.
  double continuation_tolerance = 1e-4;
  // Estimates excited by fewer samples (estimation/aero_problem.h,
  // CountExcitingSamples) are held at their start value and reported as not
  // excited, not as estimated; >= 0 (0 = estimate everything). Not applied to
  // the parameters of a structure_selection, which the structure stage chose
  // on their information.
  int min_exciting_samples = 20;
  int num_threads = 0;  // worker threads, 0 = all cores

  static constexpr RenamedKey kRenamedKeys[] = {{"free_parameters", "free"}};
  template <typename V>
  void VisitFields(V& v) {
    v("structure", structure, "model structure TOML file", "");
    v("maneuvers", maneuvers, "maneuver artifacts", "");
    v("calibration", calibration, "calibration artifact, \"\" = none", "");
    v("output", output, "model artifact to write", "");
    v("taus_s", taus_s, "tau schedule, each > 0 (inf = output error)", "s");
    VisitShared(v);  // stages/aero_stage_options.h
    v("weights", weights, "fixed (the noise levels above) or ml (noise covariance estimated)", "");
    v("ml_tolerance", ml_tolerance,
      "with weights = ml: relative change of det R ending the relaxation, (0, 1)", "");
    v("initial_channels", initial_channels, "channels whose start value is given (held)", "");
    v("initial_values", initial_values, "start values of initial_channels", "SI");
    v("input_noise_draws", input_noise_draws,
      "draws of the measured inputs' noise (level estimated from the data) whose scatter of "
      "the estimates the coloured bounds count; 0 = inputs taken as exact",
      "");
    v("noise_bias_pairs", noise_bias_pairs,
      "antithetic pairs of added input and output noise (levels from the data) that estimate "
      "the estimates' bias from the noise the filter feeds back, removed from them (SIMEX); "
      "0 = none, in [0, 100]",
      "");
    v("instrument_delays", instrument_delays,
      "air-data delays (airspeed, alpha, beta) estimated beside the aerodynamic parameters, "
      "from the calibration's values, or air_data alone: one delay of all three (one air-data "
      "system's latency); the kinematic mode takes them late in turbulence",
      "");
    v("free", free_parameters, "increment parameters to estimate, [] = structure's", "");
    v("structure_selection", structure_selection,
      "structure artifact (aeroid-structure) whose selection is the free set, \"\" = none", "");
    v("engine_scale_start", engine_scale_start, "start value of K_e, (0, 1]", "");
    v("max_iterations", max_iterations, "LM iterations per case, >= 1", "");
    v("function_tolerance", function_tolerance, "relative cost decrease ending a case", "");
    v("continuation_tolerance", continuation_tolerance,
      "relative cost decrease ending each case before the last (they only start the next), "
      "(0, 1); at least function_tolerance",
      "");
    v("min_exciting_samples", min_exciting_samples,
      "estimates excited by fewer samples are held, not estimated, >= 0", "");
    v("num_threads", num_threads, "worker threads, 0 = all cores", "");
  }
  bool IsValid(std::string* error) const;
};

struct EstimateParameter {
  std::string name;
  double value = 0.0;
  // Cramer-Rao bounds (ParameterStatistics): white residuals scaled by the
  // fit, and coloured residuals (Morelli-Klein, the one to compare with).
  double crlb_white = 0.0, crlb_colored = 0.0;
  bool flagged = false;       // coloured bound larger than the value
  bool not_excited = false;   // held at its start value: no data in its support
  long exciting_samples = 0;  // samples in its knot support
  // Its move between the schedule's last two cases in coloured bounds (NaN:
  // held, or one case), and whether that exceeds the limit (TauScheduleResult).
  double tau_shift = std::numeric_limits<double>::quiet_NaN();
  bool tau_sensitive = false;
  double noise_bias = 0.0;  // removed from the value (SI; 0 when none was)
  // A knot beyond the flown envelope (KnotsBeyondEnvelope): its value is the
  // spline's extrapolation of the data, its bound assumes the spline's shape.
  bool beyond_envelope = false;
};

// The weight W_j of one fitted channel and where it came from: "given"
// (noise_rms), "calibration" (the kinematic stage's noise levels), "data"
// (estimated from the maneuvers), "default" (a typical sensor) or "ml" (the
// maximum-likelihood noise rms at the final estimate, weights = "ml").
struct EstimateWeight {
  std::string channel;
  double rms = 0.0;  // SI
  std::string source;
};

struct EstimateCase {
  double tau_s = 0.0;
  int iterations = 0;
  double cost = 0.0;
  std::vector<ChannelFit> fit;
  std::string outcome;  // converged, iteration limit, no progress, diverged
  std::string message;  // how it ended, and a cost jump if there was one
};

struct EstimateSummary {
  int maneuvers = 0;  // used
  long samples = 0;
  std::vector<EstimateCase> cases;
  std::vector<EstimateParameter> parameters;  // final estimates, K_e last if estimated
  std::string envelope;  // the flown envelope, "" when no estimate lies beyond it
  // The taus tau_shift compares (previous 0: a single case).
  double tau_previous_s = 0.0, tau_final_s = 0.0;
  std::vector<EstimateWeight> weights;  // W_j of the fitted channels
  // Noise rms of each measured input (SI, from the data) and the number of
  // draws of it the coloured bounds count (0 = inputs taken as exact).
  std::vector<std::pair<std::string, double>> input_noise;
  int input_noise_draws = 0;
  // The noise bias removed (estimation/noise_bias.h): antithetic pairs used
  // (0 = none), why none was when some were asked for, and the measured
  // channels' noise rms the added noise had (SI, from the data).
  int noise_bias_pairs = 0;
  std::string noise_bias_message;
  std::vector<std::pair<std::string, double>> output_noise;
  // Directions of the calibration's covariance the coloured bounds count
  // (0 = the calibration taken as exact, or none given).
  int calibration_directions = 0;
  double velocity_tau_s = 0.0;  // the velocity states' time constant used (s, inf = the case's)
  // Where the air-data delays came from when the calibration's were not
  // used as they are ("" = the calibration's or air_data_delays_s, none estimated).
  std::string delay_start;
  // Output-error (tau = inf) cost over the maneuvers whose simulation did not
  // diverge, and how many did diverge (an a priori model that departs in
  // every maneuver has no cost to show, not a cost of 0).
  double output_error_cost_apriori = 0.0;     // tau = inf, start values
  double output_error_cost_identified = 0.0;  // tau = inf, final values
  int output_error_diverged_apriori = 0;      // maneuvers
  int output_error_diverged_identified = 0;   // maneuvers
  // Output-error fit of each maneuver at the final values, worst first
  // (estimation/maneuver_fit.h); its ten worst rows are in the report.
  std::vector<ManeuverOutputFit> maneuver_fits;
  bool converged = false;        // every case converged, no cost jump
  std::string schedule_message;  // the cases that did not, and why
  BatchOutcome outcome;          // per maneuver
  // Controls that move in the maneuvers but that no term of the structure uses.
  std::vector<UnmodelledControl> unmodelled_controls;
  double seconds = 0.0;
  std::string artifact;
  // What was written to `artifact` (when it was), for registering it
  // without reading it back (archive/registration.h).
  std::optional<ModelArtifact> written;
  Provenance written_provenance;
  // Per case: tau, iterations, cost, per-channel rms; then the estimates with
  // bounds (flagged ones marked) and the output-error fits.
  // For the console: with the run time, failures counted (FailureLines on stderr).
  std::string BriefReport() const { return Report(true); }
  // What the artifact stores: no run time (same inputs, same bytes), failures listed.
  std::string ResultReport() const { return Report(false); }
  std::string Report(bool console) const;
};

// The aerodynamic problem the options pose (outputs, initial values, clamped
// states, prediction, sensor model, delays, biases ...): the estimate stage's
// and, from a model artifact's recorded options, the validation's, so that a
// validation simulates what the estimation fitted.
AeroProblemConfig EstimateProblemConfig(const EstimateOptions& options);

// Reads the maneuvers (a bad one fails alone), applies the calibration and
// takes its noise levels as the weights W_j of the channels noise_rms does
// not give, runs the schedule, writes the artifact. InputError for bad options, a bad
// structure or calibration, or when no maneuver is usable.
EstimateSummary RunEstimate(const EstimateOptions& options, const Aircraft& aircraft);

// The same on maneuvers already in memory (ids must be unique).
// `calibration`, when given, is the one already applied to the maneuvers:
// its covariance counts in the bounds (options.calibration_uncertainty).
EstimateSummary RunEstimateOnManeuvers(const EstimateOptions& options, const Aircraft& aircraft,
                                       std::vector<Maneuver> maneuvers,
                                       std::vector<InputRecord> inputs = {},
                                       const Calibration* calibration = nullptr);

}  // namespace aeroid
