// The validation stage (aeroid-validate, METHOD.md "Validation"): simulates
// every maneuver in output error (tau = infinity) with the estimation's simple
// filter and prediction, for the a priori model (increment zero, K_e of the
// aircraft), the identified model (a model artifact) and any other model
// artifact given, and compares each with the measurements: rms, Theil's
// inequality coefficient, R^2, the improvement over the a priori model, the
// residuals' whiteness (estimation/validation_metrics.h), totals per maneuver
// type and per flight condition. Maneuvers the identified model was not
// estimated from (its provenance lists its maneuver inputs) are held-out
// validation; the others are training, and the two are reported apart.
// Writes the validation artifact (schemas/validation.md) and, optionally, a
// static HTML report (validate_report.h).
//
//   ValidateOptions options;
//   options.model = "out/model.h5";
//   options.maneuvers = {"out/maneuvers/m0001.h5", ...};
//   options.output = "out/validation.h5";
//   options.report = "out/report";            // folder; "" = none
//   ValidateSummary s = RunValidate(options, aircraft);
//   std::cout << s.BriefReport();
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/maneuver.h"
#include "estimation/calibration.h"
#include "estimation/validation_metrics.h"
#include "io/provenance.h"
#include "model/aircraft.h"
#include "stages/batch.h"

namespace aeroid {

struct ValidateOptions {
  std::vector<std::string> maneuvers;       // maneuver artifacts (.h5)
  std::string calibration;                  // calibration artifact, "" = none
  std::string model;                        // the identified model artifact (.h5)
  std::vector<std::string> compare_models;  // further model artifacts, for comparison
  std::string structure;                    // structure artifact for the report, "" = none
  std::string output;                       // validation artifact to write, "" = none
  std::string report;                       // report folder to write, "" = none
  // plotly.js copied into the report; "" = tools/report/node_modules/
  // plotly.js-dist-min/plotly.min.js of the source tree (tools/setup-debian.sh).
  std::string plotly_js;
  // Fitted channels; [] = those the identified model was estimated on.
  std::vector<std::string> outputs;
  // Filter prediction, "" = the identified model's (euler, heun or rk4).
  std::string prediction;
  int whiteness_lags = 20;  // autocorrelation lags of the whiteness test, >= 1
  std::vector<double> mach_bins = {0.0, 0.3, 0.5, 0.7, 0.9, 1.2};  // bin edges, increasing
  std::vector<double> altitude_bins_m = {-500.0, 3000.0, 6000.0, 9000.0, 12000.0, 20000.0};
  int report_max_points = 600;  // time-history points per trace in the report, >= 50
  int num_threads = 0;          // worker threads, 0 = all cores

  template <typename V>
  void VisitFields(V& v) {
    v("maneuvers", maneuvers, "maneuver artifacts", "");
    v("calibration", calibration, "calibration artifact, \"\" = none", "");
    v("model", model, "identified model artifact (aeroid-estimate)", "");
    v("compare_models", compare_models, "further model artifacts to compare", "");
    v("structure", structure, "structure artifact (aeroid-structure) for the report, \"\" = none",
      "");
    v("output", output, "validation artifact to write, \"\" = none", "");
    v("report", report, "HTML report folder to write, \"\" = none", "");
    v("plotly_js", plotly_js, "plotly.min.js for the report, \"\" = the one setup installs", "");
    v("outputs", outputs, "fitted channels, [] = the identified model's", "");
    v("prediction", prediction, "filter prediction, \"\" = the identified model's", "");
    v("whiteness_lags", whiteness_lags, "lags of the Ljung-Box whiteness test, >= 1", "");
    v("mach_bins", mach_bins, "Mach bin edges of the flight-condition totals", "1");
    v("altitude_bins_m", altitude_bins_m, "altitude bin edges of the totals", "m");
    v("report_max_points", report_max_points, "time-history points per trace in the report", "");
    v("num_threads", num_threads, "worker threads, 0 = all cores", "");
  }
  bool IsValid(std::string* error) const;
};

// One model's simulation of one maneuver.
struct ModelRun {
  bool diverged = false;
  std::vector<ChannelMetrics> channels;  // per ValidateSummary::channels; samples 0 if absent
  double cost = 0.0;                     // 1/2 sum ((yhat - y) / W)^2, NaN if diverged
  Eigen::MatrixXd simulated;             // channels x samples, SI (empty if diverged)
};

struct ManeuverValidation {
  std::string id, type;
  bool held_out = false;  // not used by the identified model's estimation
  double mach = 0.0;      // nominal (artifact), else mean of the measured Mach, NaN if unknown
  double altitude = 0.0;  // m, likewise
  std::string mach_bin, altitude_bin;       // "0.3-0.5", "3000-6000 m"
  double alpha_min = 0.0, alpha_max = 0.0;  // flown range, rad
  Eigen::VectorXd time;                     // s, from 0
  Eigen::MatrixXd measured;                 // channels x samples, SI, NaN where absent
  std::vector<ModelRun> runs;               // per model: a priori, identified, compared ones
};

// Pooled metrics of a group of maneuvers (a type, a flight-condition bin).
struct GroupTotals {
  std::string kind;  // "type", "mach", "altitude", "all"
  std::string name;
  bool held_out = false;
  int maneuvers = 0;
  std::vector<std::vector<ChannelMetrics>> models;  // [model][channel], diverged ones left out
  std::vector<int> diverged;                        // per model: maneuvers left out
  // [model][channel]: 1 - rms / rms(a priori), both pooled over the
  // maneuvers where neither that model nor the a priori one diverged (NaN
  // for the a priori model itself, or when there is none); `common` counts them.
  std::vector<std::vector<double>> improvement;
  std::vector<int> common;
};

// A held-out maneuver and channel where the identified model is not better
// than the a priori one, and what is known about why.
struct WorseChannel {
  std::string maneuver, channel;
  double rms_identified = 0.0, rms_apriori = 0.0;
  std::string why;
};

// A maneuver on which the identified model's simulation left the flown
// trajectory: a flow angle off by more than 5 deg or the airspeed by more than
// 10 %, at some sample. Its rms, Theil and R^2 are in the totals all the same
// (it did not diverge), where they dominate; this says where and, as far as
// is known, why.
struct Departure {
  std::string maneuver;
  bool held_out = false;
  std::string channel;         // the first channel to leave: alpha, beta or airspeed
  double time_s = 0.0;         // when it first left, from the maneuver's start
  double largest_error = 0.0;  // its largest |simulated - measured| over the maneuver, SI
  std::string why;
};

enum class ValidateTermination {
  kCompleted,   // every maneuver simulated with every model
  kSomeFailed,  // some maneuvers could not be used (see outcome)
};

struct ValidateSummary {
  ValidateTermination termination = ValidateTermination::kCompleted;
  std::vector<std::string> models;         // "a priori", "identified", then file stems
  std::vector<std::string> model_sources;  // "" for the a priori model, else the artifact
  std::vector<std::string> channels;       // fitted channels, SI
  std::vector<std::string> units;
  std::vector<double> weights;                // W_j per channel, SI
  std::vector<ManeuverValidation> maneuvers;  // in the order given
  std::vector<GroupTotals> groups;
  int held_out = 0, training = 0;
  // Held-out channels (pooled) where the identified model is not better, and
  // per held-out maneuver and channel the same.
  std::vector<std::string> channels_not_better;
  std::vector<WorseChannel> worse;
  // Maneuvers (held-out and training) whose identified simulation left the
  // flown trajectory.
  std::vector<Departure> departures;
  BatchOutcome outcome;
  double seconds = 0.0;
  std::string artifact, report;
  // Maneuvers, held-out and training totals per channel and model, the
  // verdict on the held-out maneuvers, failures, files written. Without the
  // time when `with_time` is false (the artifact's copy: same inputs, same bytes).
  std::string BriefReport(bool with_time = true) const;
};

// The inputs RunValidateOnManeuvers needs besides the maneuvers: the model
// artifacts' paths (the first is the identified model) and the calibration.
// InputError for bad options, unreadable model artifacts, or when no
// maneuver is usable; a maneuver that cannot be read or simulated fails alone.
// It is RunValidatePart on each maneuver (in memory) and RunValidateFromParts.
ValidateSummary RunValidate(const ValidateOptions& options, const Aircraft& aircraft);

// One maneuver's share of a validation: its simulation with every model (the
// costly part), what the totals need of it, and nothing that depends on the
// other maneuvers. `aeroid run` writes one part per maneuver (schema
// aeroid.validation_part, schemas/validation.md), so that a changed maneuver
// is simulated again alone; the combined validation is assembled from them.
struct ValidationPart {
  std::string path;              // the maneuver artifact
  std::optional<ItemFailure> failure;  // why it cannot be used, if it cannot
  bool read = false;             // it could be read (has, noise, input are valid)
  InputRecord input;             // its provenance record (role "maneuver")
  std::vector<std::string> channels;  // the estimation's fitted channels, as the model has them
  std::vector<int> has;               // per channel: the maneuver records it
  std::vector<double> noise;          // per channel: EstimateNoiseRms of its samples, NaN if absent
  // Without failure: the maneuver and each model's simulation, rows per
  // `channels`; the metrics and costs are left for the assembly.
  ManeuverValidation validation;
};

// The options a part depends on: `options` with those that only the
// assembly uses (structure, report, plotly_js, whiteness_lags, the bins,
// report_max_points) at their defaults, and `maneuver` as the one maneuver.
ValidateOptions ValidatePartOptions(const ValidateOptions& options, const std::string& maneuver);

// The part of the one maneuver in options.maneuvers, written to
// options.output when it is not "" (atomically). A maneuver that cannot be
// read or simulated gives a part with its failure; InputError for bad
// options or an unreadable model or calibration.
ValidationPart RunValidatePart(const ValidateOptions& options, const Aircraft& aircraft);

// The combined validation from part artifacts (RunValidatePart's), one per
// entry of options.maneuvers in that order: the same artifact and report,
// byte for byte, as RunValidate with the same options. InputError when a
// part is unreadable, is of another maneuver, or was made with another
// model, calibration or fitted channels (it must be made again).
ValidateSummary RunValidateFromParts(const ValidateOptions& options, const Aircraft& aircraft,
                                     const std::vector<std::string>& parts);

// The same on maneuvers in memory (`inputs`: their provenance records, role
// "maneuver" with the files' SHA-256, as LoadCalibratedManeuvers gives).
ValidateSummary RunValidateOnManeuvers(const ValidateOptions& options, const Aircraft& aircraft,
                                       std::vector<Maneuver> maneuvers,
                                       std::vector<InputRecord> inputs,
                                       const std::optional<Calibration>& calibration);

}  // namespace aeroid
