// Reading and writing the calibration artifact (schema "aeroid.calibration"
// v2; layout in schemas/calibration.md). Version 1 files are read too: their
// scaled bound is the white one, the coloured one is NaN.
#include <cmath>
#include <limits>

#include "core/error.h"
#include "estimation/calibration.h"
#include "io/artifact.h"

namespace aeroid {
namespace {
template <size_t N>
Eigen::VectorXd ToVector(const std::array<double, N>& a) {
  return Eigen::Map<const Eigen::VectorXd>(a.data(), N);
}
template <size_t N>
std::array<double, N> ToArray(const Eigen::VectorXd& v, const std::string& where) {
  if (v.size() != static_cast<Eigen::Index>(N))
    throw InputError(where,
                     "has " + std::to_string(v.size()) + " entries, expected " + std::to_string(N),
                     "Rewrite the calibration with this version of aeroid_kinematic");
  std::array<double, N> a;
  for (size_t i = 0; i < N; ++i) a[i] = v[i];
  return a;
}
std::vector<std::string> Units(int n, std::string (*unit)(int)) {
  std::vector<std::string> u;
  for (int i = 0; i < n; ++i) u.push_back(unit(i));
  return u;
}
std::string InputUnit(int a) { return KinematicGlobalUnit(kin::kBiasIn + a); }
std::string OutputUnit(int j) { return KinematicGlobalUnit(kin::kBiasOut + j); }
std::string ManeuverGroup(int k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "/maneuvers/%05d", k);
  return buf;
}
const std::array<const char*, kKinStates> kStateNames = {"u", "v", "w", "phi", "theta", "psi", "h"};
const std::array<const char*, kKinStates> kStateUnits = {"m/s", "m/s", "m/s", "rad",
                                                         "rad", "rad", "m"};
}  // namespace

void WriteCalibrationArtifact(const std::string& path, const Calibration& cal,
                              const Provenance& provenance) {
  ArtifactWriter w(path, kCalibrationSchema, kCalibrationSchemaVersion, provenance);
  // Mixed-unit vectors carry unit "1"; the `units` dataset beside them gives
  // each entry's SI unit.
  w.WriteStrings("/parameters/names", KinematicGlobalNames());
  w.WriteStrings("/parameters/units", Units(kin::kNumGlobal, KinematicGlobalUnit));
  w.WriteVector("/parameters/value", cal.value, "1");
  w.WriteVector("/parameters/crlb_white", cal.crlb_white, "1");
  w.WriteVector("/parameters/crlb_colored", cal.crlb_colored, "1");
  w.WriteIntVector("/parameters/free", cal.free, "1");
  w.WriteIntVector("/parameters/identifiable", cal.identifiable, "1");
  w.WriteIntVector("/parameters/biased", cal.biased, "1");
  w.WriteIntVector("/parameters/from_model", cal.from_model, "1");
  w.SetAttribute("/parameters", "delays_model", cal.delays_model);
  w.WriteMatrix("/parameters/correlation", cal.correlation, "1");
  w.SetAttribute("/parameters", "rank", cal.rank);
  std::vector<std::string> outs(kKinOutputChannels.begin(), kKinOutputChannels.end());
  std::vector<std::string> ins(kKinInputChannels.begin(), kKinInputChannels.end());
  w.WriteStrings("/noise/output_channels", outs);
  w.WriteStrings("/noise/output_units", Units(kKinOutputs, OutputUnit));
  w.WriteVector("/noise/output_rms", ToVector(cal.output_noise), "1");
  w.WriteVector("/noise/weights", ToVector(cal.weights), "1");
  w.WriteStrings("/noise/input_channels", ins);
  w.WriteStrings("/noise/input_units", Units(kKinInputs, InputUnit));
  w.WriteVector("/noise/input_rms", ToVector(cal.input_noise), "1");
  if (std::isfinite(cal.gust_scale_length)) {  // the filter had gust states
    w.WriteVector("/noise/gust_rms", ToVector(cal.gust_rms), "m/s");
    w.WriteVector("/noise/gust_scale_length", Eigen::VectorXd::Constant(1, cal.gust_scale_length),
                  "m");
  }
  w.CreateGroup("/maneuvers");
  w.WriteStrings("/parameters/local_names", KinematicLocalNames());
  for (size_t k = 0; k < cal.maneuvers.size(); ++k) {
    const ManeuverFit& f = cal.maneuvers[k];
    const std::string g = ManeuverGroup(static_cast<int>(k));
    w.CreateGroup(g);
    w.SetAttribute(g, "id", f.id);
    w.SetAttribute(g, "flagged", f.flagged ? 1 : 0);
    w.SetAttribute(g, "flag_reason", f.flag_reason);
    w.SetAttribute(g, "cost", f.cost);
    w.SetAttribute(g, "num_residuals", f.num_residuals);
    w.WriteVector(g + "/local", f.local, "1");
    w.WriteVector(g + "/rms_before", ToVector(f.rms_before), "1");
    w.WriteVector(g + "/rms_after", ToVector(f.rms_after), "1");
    if (f.time.size() > 0) {
      w.WriteVector(g + "/states/time", f.time, "s");
      for (int s = 0; s < kKinStates; ++s)
        w.WriteVector(g + "/states/" + kStateNames[s], f.states.col(s), kStateUnits[s]);
    }
  }
  w.CreateGroup("/failed");
  w.WriteStrings("/failed/ids", cal.failed_ids);
  w.WriteStrings("/failed/reasons", cal.failed_reasons);
  w.WriteString("/summary", cal.summary);
  w.Commit();
}

Calibration ReadCalibrationArtifact(const std::string& path) {
  ArtifactReader r(path, kCalibrationSchema, kCalibrationSchemaVersion, 1);
  Calibration cal;
  const std::vector<std::string> names = r.ReadStrings("/parameters/names");
  if (names != KinematicGlobalNames())
    throw InputError(ArtifactWhere(path, "/parameters/names"),
                     "the parameter list differs from this aeroid's kinematic model",
                     "Rewrite the calibration with this version of aeroid_kinematic");
  auto vec = [&](const std::string& d, Eigen::Index n) {
    Eigen::VectorXd v = r.ReadVector(d, "1");
    if (v.size() != n)
      throw InputError(ArtifactWhere(path, d), "has the wrong length",
                       "Rewrite the calibration with this version of aeroid_kinematic");
    return v;
  };
  cal.value = vec("/parameters/value", kin::kNumGlobal);
  if (r.schema_version() >= 2) {
    cal.crlb_white = vec("/parameters/crlb_white", kin::kNumGlobal);
    cal.crlb_colored = vec("/parameters/crlb_colored", kin::kNumGlobal);
  } else {  // v1: std_error_scaled = the white bound times sqrt(2L/(N-p))
    cal.crlb_white = vec("/parameters/std_error_scaled", kin::kNumGlobal);
    cal.crlb_colored.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  cal.free = r.ReadIntVector("/parameters/free", "1");
  cal.identifiable = r.ReadIntVector("/parameters/identifiable", "1");
  if (r.Has("/parameters/biased")) {  // files before 2026-12-17 have none
    cal.biased = r.ReadIntVector("/parameters/biased", "1");
    if (static_cast<int>(cal.biased.size()) != kin::kNumGlobal)
      throw InputError(ArtifactWhere(path, "/parameters/biased"), "has the wrong length",
                       "Rewrite the calibration with this version of aeroid_kinematic");
  }
  if (r.Has("/parameters/from_model")) {  // files before 2026-12-17 (session 10) have none
    cal.from_model = r.ReadIntVector("/parameters/from_model", "1");
    if (static_cast<int>(cal.from_model.size()) != kin::kNumGlobal)
      throw InputError(ArtifactWhere(path, "/parameters/from_model"), "has the wrong length",
                       "Rewrite the calibration with this version of aeroid_kinematic");
    cal.delays_model = r.ReadStringAttribute("/parameters", "delays_model");
  }
  cal.correlation = r.ReadMatrix("/parameters/correlation", "1");
  cal.rank = r.ReadIntAttribute("/parameters", "rank");
  cal.output_noise = ToArray<kKinOutputs>(r.ReadVector("/noise/output_rms", "1"),
                                          ArtifactWhere(path, "/noise/output_rms"));
  cal.weights = ToArray<kKinOutputs>(r.ReadVector("/noise/weights", "1"),
                                     ArtifactWhere(path, "/noise/weights"));
  cal.input_noise = ToArray<kKinInputs>(r.ReadVector("/noise/input_rms", "1"),
                                        ArtifactWhere(path, "/noise/input_rms"));
  if (r.Has("/noise/gust_rms") && r.Has("/noise/gust_scale_length")) {
    cal.gust_rms = ToArray<3>(r.ReadVector("/noise/gust_rms", "m/s"),
                              ArtifactWhere(path, "/noise/gust_rms"));
    const Eigen::VectorXd l = r.ReadVector("/noise/gust_scale_length", "m");
    if (l.size() != 1 || !(l[0] > 0.0))
      throw InputError(ArtifactWhere(path, "/noise/gust_scale_length"), "is not one length > 0",
                       "Re-run the kinematic stage");
    cal.gust_scale_length = l[0];
  }
  for (const std::string& child : r.ListChildren("/maneuvers")) {
    if (!r.IsGroup("/maneuvers/" + child)) continue;
    const std::string g = "/maneuvers/" + child;
    ManeuverFit f;
    f.id = r.ReadStringAttribute(g, "id");
    f.flagged = r.ReadIntAttribute(g, "flagged") != 0;
    f.flag_reason = r.ReadStringAttribute(g, "flag_reason");
    f.cost = r.ReadDoubleAttribute(g, "cost");
    f.num_residuals = r.ReadIntAttribute(g, "num_residuals");
    f.local = vec(g + "/local", kin::kNumLocal);
    f.rms_before = ToArray<kKinOutputs>(r.ReadVector(g + "/rms_before", "1"), g);
    f.rms_after = ToArray<kKinOutputs>(r.ReadVector(g + "/rms_after", "1"), g);
    if (r.Has(g + "/states")) {
      f.time = r.ReadVector(g + "/states/time", "s");
      f.states.resize(f.time.size(), kKinStates);
      for (int s = 0; s < kKinStates; ++s)
        f.states.col(s) = r.ReadVector(g + "/states/" + kStateNames[s], kStateUnits[s]);
    }
    cal.maneuvers.push_back(std::move(f));
  }
  cal.failed_ids = r.ReadStrings("/failed/ids");
  cal.failed_reasons = r.ReadStrings("/failed/reasons");
  cal.summary = r.ReadString("/summary");
  return cal;
}

}  // namespace aeroid
