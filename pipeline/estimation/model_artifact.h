// The model artifact (schema "aeroid.model" version 2, layout in
// schemas/model.md and schemas/model.schema.toml): what the estimate stage
// identifies and the validation stage and the model archive read. It holds
// the increment's structure (canonical TOML with the final knot values), the
// parameter values and free set, K_e, the estimates' Cramer-Rao bounds and
// covariances (white and coloured residuals, see ParameterStatistics in
// multi_maneuver_lm.h), correlation, the tau schedule's history and the
// per-maneuver nuisance parameters. Version 1 files (one unnamed bound) are
// read too: their scaled bound is the white one, the coloured one is NaN.
//
//   WriteModelArtifact("out/model.h5", artifact, provenance);   // atomic
//   ModelArtifact a = ReadModelArtifact("out/model.h5");
//   IncrementModel m = LoadModelStructureString(a.structure_toml, a.path);
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "io/provenance.h"

namespace aeroid {

class ArtifactReader;  // io/artifact.h

inline constexpr const char* kModelSchema = "aeroid.model";
inline constexpr int kModelSchemaVersion = 2;

struct ModelScheduleCase {
  double tau_s = 0.0;
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  std::string termination;            // "converged", "max_iterations", ...
  Eigen::VectorXd values;             // estimates after the case
  std::vector<std::string> channels;  // fitted channels
  std::vector<double> rms;            // yhat - y per channel, channel's SI unit
};

struct ModelArtifact {
  std::string path;  // set by the reader
  std::string aircraft_name, aircraft_source;
  std::string structure_toml;                // canonical structure with the final values
  std::vector<std::string> parameter_names;  // every increment parameter
  Eigen::VectorXd parameter_values;
  std::vector<int> parameter_free;  // 1 = estimated
  double engine_scale = 1.0;
  bool engine_scale_estimated = false;
  // Estimated globals (free parameters, then K_e if estimated).
  std::vector<std::string> estimate_names;
  Eigen::VectorXd estimate_values;
  // Cramer-Rao bounds and covariances: white residuals (scaled by the fit's
  // residual variance) and Morelli-Klein coloured residuals (the one flags use).
  Eigen::VectorXd crlb_white, crlb_colored;
  Eigen::MatrixXd covariance_white, covariance_colored;
  Eigen::MatrixXd correlation;      // of covariance_white
  std::vector<int> flagged;         // estimates whose coloured bound exceeds the value
  // Estimates that moved by more than their coloured bound between the
  // schedule's last two cases (TauScheduleResult::tau_sensitive; empty in
  // artifacts written before it). The moves themselves follow from the
  // cases' values (schedule) and crlb_colored.
  std::vector<int> tau_sensitive;
  // The noise bias removed from each estimate (TauScheduleResult::noise_bias,
  // estimation/noise_bias.h; zeros when none was), and the antithetic pairs
  // of added noise it came from (0 = none).
  Eigen::VectorXd noise_bias;
  int noise_bias_pairs = 0;
  std::vector<int> unidentifiable;  // in a near-null direction of the information
  // Estimates the data do not excite (estimation/aero_problem.h,
  // CountExcitingSamples): held at their start value, not estimated.
  std::vector<int> not_excited;
  std::vector<int> exciting_samples;  // per estimate
  // Knots beyond the flown envelope (estimation/exciting_samples.h,
  // KnotsBeyondEnvelope), indices of estimates: their values are the
  // spline's extrapolation of the data, their bounds assume its shape; and
  // the envelope ("" without any). Empty in artifacts written before them.
  std::vector<int> beyond_envelope;
  std::string envelope;
  int rank = 0;
  double residual_variance = 0.0;  // 2L / (N - p)
  int num_residuals = 0;           // N: real measurements (0 in a version 1 file)
  std::vector<ModelScheduleCase> schedule;
  // Nuisance parameters per maneuver (SI; unit by name: initial.<state>, bias.<channel>).
  std::vector<std::string> maneuvers, local_names;
  Eigen::MatrixXd local_values;  // maneuvers x locals
  std::string summary;           // the stage's BriefReport
};

void WriteModelArtifact(const std::string& path, const ModelArtifact& artifact,
                        const Provenance& provenance);
// Checks schema and version; InputError names the file and object.
ModelArtifact ReadModelArtifact(const std::string& path);
// The same from a reader already open on a model artifact (one open for a
// caller that also reads the provenance).
ModelArtifact ReadModelArtifact(const ArtifactReader& reader);

}  // namespace aeroid
