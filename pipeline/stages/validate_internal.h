// Pieces of the validation stage shared by its files (not a public API):
// flight-condition bins, group totals, the held-out verdict, the artifact
// and the HTML report.
#pragma once

#include <map>
#include <set>
#include <optional>
#include <string>
#include <vector>

#include "estimation/calibration.h"
#include "estimation/aero_problem.h"
#include "estimation/model_artifact.h"
#include "model/increment_model.h"
#include "stages/validate.h"

namespace aeroid {

// What the estimate stage ran with, from the identified model's provenance.
struct EstimationSetup {
  AeroProblemConfig config;
  std::set<std::string> maneuver_sha256;  // its maneuver inputs
};

// One model to simulate: its increment values, K_e and per-maneuver locals.
struct ModelSetup {
  std::string name, source;
  IncrementModel model;
  double engine_scale = 1.0;
  std::map<std::string, Eigen::VectorXd> locals;  // maneuver id -> locals (config layout)
  // The instrument parameters its estimation gave (estimate names "delay.*"
  // and "bias.*", SI): every model of a validation simulates the same
  // instruments, the identified model's unless a compared artifact has its own.
  std::map<std::string, double> instruments;
};

// Everything a validation needs before the maneuvers: the identified model,
// what its estimation ran with, the models to simulate.
struct ValidationContext {
  ModelArtifact identified;
  EstimationSetup setup;
  AeroProblemConfig config;
  std::vector<ModelSetup> models;        // a priori, identified, compared
  std::vector<InputRecord> model_inputs;  // identified model first, then the compared ones
  std::map<std::string, double> given_weights;  // from the calibration
};

// The context of the options (InputError for bad options or an unreadable
// model artifact); `calibration` gives the weights it holds.
ValidationContext PrepareValidation(const ValidateOptions& options, const Aircraft& apriori,
                                    const std::optional<Calibration>& calibration);

// Simulates one maneuver (calibrated) with every model in output error.
ValidationPart SimulateManeuver(const ValidationContext& c, const Aircraft& apriori,
                                const Maneuver& m, const InputRecord& input,
                                const ValidateOptions& options);

// The calibration artifact of `path` ("" = none), its record appended to `inputs`.
std::optional<Calibration> ReadCalibrationIfAny(const std::string& path,
                                                std::vector<InputRecord>* inputs);

// The combined validation from the parts, in the order given (validate_assemble.cc):
// metrics, costs with the pooled weights, totals, verdict; the artifact and
// report written as the options say. `inputs`: the calibration's record, if
// any (the maneuvers' are the parts').
ValidateSummary AssembleValidation(const ValidationContext& c, const ValidateOptions& options,
                                   const Aircraft& apriori, std::vector<ValidationPart> parts,
                                   std::vector<InputRecord> inputs,
                                   const std::optional<Calibration>& calibration);

// "0.3-0.5" (with `unit` appended) for the bin [edges[i], edges[i+1]) holding
// `value`; "below 0.3" / "above 1.2"; "unknown" for NaN.
std::string BinName(const std::vector<double>& edges, double value, const std::string& unit);

// Fills summary->groups: all maneuvers, per type, per Mach bin and per
// altitude bin, each for the held-out and the training maneuvers apart.
void ComputeGroupTotals(const ValidateOptions& options, ValidateSummary* summary);

// Fills channels_not_better and worse: where, on the held-out maneuvers, the
// identified model (model 1) is not better than the a priori one (model 0),
// with what is known about why.
void FindWorseChannels(ValidateSummary* summary);
// Fills summary->departures from the maneuvers' measured and simulated
// histories (after FindWorseChannels).
void FindDepartures(ValidateSummary* summary);

// Schema aeroid.validation v1 (schemas/validation.md), atomic.
void WriteValidationArtifact(const std::string& path, const ValidateSummary& summary,
                             const Provenance& provenance);

// Schema aeroid.validation_part v1 (validate_part.cc, schemas/validation.md):
// one maneuver's part, atomic. `models` names the models simulated, in order.
void WriteValidationPart(const std::string& path, const ValidationPart& part,
                         const std::vector<std::string>& models, const Provenance& provenance);
// Reads a part back (bit for bit what was written); InputError if it is not
// a part, or its models are not `models`. `made_from` gets its provenance's
// inputs other than the maneuver (model, calibration, compared models).
ValidationPart ReadValidationPart(const std::string& path, const std::vector<std::string>& models,
                                  std::vector<InputRecord>* made_from);

// The report folder (validate_report.cc): index.html with its data embedded
// as JSON, and plotly.min.js. InputError if plotly.js cannot be found or the
// folder cannot be written.
void WriteValidationReport(const ValidateOptions& options, const ValidateSummary& summary,
                           const Aircraft& apriori, const ModelArtifact& identified,
                           const std::optional<Calibration>& calibration);

}  // namespace aeroid
