// Writing and reading the model artifact with the generic HDF5 artifact API.
#include "estimation/model_artifact.h"

#include <limits>

#include "core/error.h"
#include "io/artifact.h"

namespace aeroid {
namespace {

std::string CaseGroup(size_t i) { return "/schedule/case_" + std::to_string(i); }

Eigen::VectorXd ToVector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

void WriteModelArtifact(const std::string& path, const ModelArtifact& a,
                        const Provenance& provenance) {
  // In 64 KB steps: a model artifact is tens of KB, and the 1 MB first step
  // was 256 pages the process touched for nothing (a sixth of the HFB-320
  // run's page faults). The image written is the same either way.
  ArtifactWriter w(path, kModelSchema, kModelSchemaVersion, provenance, ArtifactStorage::kInMemory);
  w.CreateGroup("/aircraft");
  w.SetAttribute("/aircraft", "name", a.aircraft_name);
  w.SetAttribute("/aircraft", "source", a.aircraft_source);
  w.WriteString("/structure", a.structure_toml);
  w.WriteStrings("/parameters/names", a.parameter_names);
  w.WriteVector("/parameters/values", a.parameter_values, "1");
  w.WriteIntVector("/parameters/free", a.parameter_free, "1");
  w.CreateGroup("/engine");
  w.SetAttribute("/engine", "scale", a.engine_scale);
  w.SetAttribute("/engine", "scale_estimated", a.engine_scale_estimated ? 1 : 0);
  w.WriteStrings("/estimates/names", a.estimate_names);
  w.WriteVector("/estimates/values", a.estimate_values, "1");
  w.WriteVector("/estimates/crlb_white", a.crlb_white, "1");
  w.WriteVector("/estimates/crlb_colored", a.crlb_colored, "1");
  w.WriteMatrix("/estimates/covariance_white", a.covariance_white, "1");
  w.WriteMatrix("/estimates/covariance_colored", a.covariance_colored, "1");
  w.WriteMatrix("/estimates/correlation", a.correlation, "1");
  w.WriteIntVector("/estimates/flagged", a.flagged, "1");
  w.WriteIntVector("/estimates/tau_sensitive", a.tau_sensitive, "1");
  w.WriteVector("/estimates/noise_bias", a.noise_bias, "1");
  w.SetAttribute("/estimates", "noise_bias_pairs", a.noise_bias_pairs);
  w.WriteIntVector("/estimates/unidentifiable", a.unidentifiable, "1");
  w.WriteIntVector("/estimates/not_excited", a.not_excited, "1");
  w.WriteIntVector("/estimates/beyond_envelope", a.beyond_envelope, "1");
  w.WriteString("/estimates/envelope", a.envelope);
  w.WriteIntVector("/estimates/exciting_samples", a.exciting_samples, "1");
  w.SetAttribute("/estimates", "rank", a.rank);
  w.SetAttribute("/estimates", "residual_variance", a.residual_variance);
  w.SetAttribute("/estimates", "num_residuals", a.num_residuals);
  w.CreateGroup("/schedule");
  w.SetAttribute("/schedule", "cases", static_cast<int>(a.schedule.size()));
  for (size_t i = 0; i < a.schedule.size(); ++i) {
    const ModelScheduleCase& c = a.schedule[i];
    const std::string g = CaseGroup(i);
    w.CreateGroup(g);
    w.SetAttribute(g, "tau_s", c.tau_s);
    w.SetAttribute(g, "iterations", c.iterations);
    w.SetAttribute(g, "initial_cost", c.initial_cost);
    w.SetAttribute(g, "final_cost", c.final_cost);
    w.SetAttribute(g, "termination", c.termination);
    w.WriteVector(g + "/values", c.values, "1");
    w.WriteStrings(g + "/fit_channels", c.channels);
    w.WriteVector(g + "/fit_rms", ToVector(c.rms), "1");
  }
  w.WriteStrings("/locals/maneuvers", a.maneuvers);
  w.WriteStrings("/locals/names", a.local_names);
  w.WriteMatrix("/locals/values", a.local_values, "1");
  w.WriteString("/summary", a.summary);
  w.Commit();
}

ModelArtifact ReadModelArtifact(const std::string& path) {
  return ReadModelArtifact(ArtifactReader(path, kModelSchema, kModelSchemaVersion, 1));
}

ModelArtifact ReadModelArtifact(const ArtifactReader& r) {
  ModelArtifact a;
  a.path = r.path();
  a.aircraft_name = r.ReadStringAttribute("/aircraft", "name");
  a.aircraft_source = r.ReadStringAttribute("/aircraft", "source");
  a.structure_toml = r.ReadString("/structure");
  a.parameter_names = r.ReadStrings("/parameters/names");
  a.parameter_values = r.ReadVector("/parameters/values", "1");
  a.parameter_free = r.ReadIntVector("/parameters/free", "1");
  a.engine_scale = r.ReadDoubleAttribute("/engine", "scale");
  a.engine_scale_estimated = r.ReadIntAttribute("/engine", "scale_estimated") != 0;
  a.estimate_names = r.ReadStrings("/estimates/names");
  a.estimate_values = r.ReadVector("/estimates/values", "1");
  a.residual_variance = r.ReadDoubleAttribute("/estimates", "residual_variance");
  if (r.schema_version() >= 2) {
    a.crlb_white = r.ReadVector("/estimates/crlb_white", "1");
    a.crlb_colored = r.ReadVector("/estimates/crlb_colored", "1");
    a.covariance_white = r.ReadMatrix("/estimates/covariance_white", "1");
    a.covariance_colored = r.ReadMatrix("/estimates/covariance_colored", "1");
    a.num_residuals = r.ReadIntAttribute("/estimates", "num_residuals");
  } else {
    // Version 1: std_error_scaled was the white bound times sqrt(2L/(N-p)),
    // covariance the unscaled inverse information; no coloured bound.
    a.crlb_white = r.ReadVector("/estimates/std_error_scaled", "1");
    a.covariance_white = a.residual_variance * r.ReadMatrix("/estimates/covariance", "1");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    a.crlb_colored = Eigen::VectorXd::Constant(a.crlb_white.size(), nan);
    a.covariance_colored =
        Eigen::MatrixXd::Constant(a.covariance_white.rows(), a.covariance_white.cols(), nan);
  }
  a.correlation = r.ReadMatrix("/estimates/correlation", "1");
  a.flagged = r.ReadIntVector("/estimates/flagged", "1");
  if (r.Has("/estimates/tau_sensitive"))  // absent in artifacts written before
    a.tau_sensitive = r.ReadIntVector("/estimates/tau_sensitive", "1");
  if (r.Has("/estimates/noise_bias")) {  // absent in artifacts written before
    a.noise_bias = r.ReadVector("/estimates/noise_bias", "1");
    a.noise_bias_pairs = r.ReadIntAttribute("/estimates", "noise_bias_pairs");
  } else {
    a.noise_bias = Eigen::VectorXd::Zero(a.estimate_values.size());
  }
  a.unidentifiable = r.ReadIntVector("/estimates/unidentifiable", "1");
  if (r.Has("/estimates/not_excited")) {  // absent in artifacts written before
    a.not_excited = r.ReadIntVector("/estimates/not_excited", "1");
    a.exciting_samples = r.ReadIntVector("/estimates/exciting_samples", "1");
  }
  if (r.Has("/estimates/beyond_envelope")) {  // absent in artifacts written before
    a.beyond_envelope = r.ReadIntVector("/estimates/beyond_envelope", "1");
    a.envelope = r.ReadString("/estimates/envelope");
  }
  a.rank = r.ReadIntAttribute("/estimates", "rank");
  const int cases = r.ReadIntAttribute("/schedule", "cases");
  for (int i = 0; i < cases; ++i) {
    const std::string g = CaseGroup(i);
    ModelScheduleCase c;
    c.tau_s = r.ReadDoubleAttribute(g, "tau_s");
    c.iterations = r.ReadIntAttribute(g, "iterations");
    c.initial_cost = r.ReadDoubleAttribute(g, "initial_cost");
    c.final_cost = r.ReadDoubleAttribute(g, "final_cost");
    c.termination = r.ReadStringAttribute(g, "termination");
    c.values = r.ReadVector(g + "/values", "1");
    c.channels = r.ReadStrings(g + "/fit_channels");
    const Eigen::VectorXd rms = r.ReadVector(g + "/fit_rms", "1");
    c.rms.assign(rms.data(), rms.data() + rms.size());
    if (c.rms.size() != c.channels.size())
      throw InputError(ArtifactWhere(r.path(), g), "fit_rms and fit_channels differ in length",
                       "The file is damaged; run the estimate stage again");
    a.schedule.push_back(std::move(c));
  }
  a.maneuvers = r.ReadStrings("/locals/maneuvers");
  a.local_names = r.ReadStrings("/locals/names");
  a.local_values = r.ReadMatrix("/locals/values", "1");
  a.summary = r.ReadString("/summary");
  const size_t np = a.parameter_names.size();
  if (static_cast<size_t>(a.parameter_values.size()) != np || a.parameter_free.size() != np ||
      static_cast<size_t>(a.estimate_values.size()) != a.estimate_names.size() ||
      a.crlb_white.size() != a.estimate_values.size() ||
      a.crlb_colored.size() != a.estimate_values.size()) {
    throw InputError(ArtifactWhere(r.path(), "/parameters"), "sizes of names and values differ",
                     "The file is damaged; run the estimate stage again");
  }
  return a;
}

}  // namespace aeroid
