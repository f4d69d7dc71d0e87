// Grading against a synthetic archive's truth (see truth_grading.h).
#include "stages/truth_grading.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include <fmt/format.h>

#include "estimation/calibration.h"
#include "estimation/kinematic_model.h"
#include "estimation/model_artifact.h"
#include "io/options_toml.h"
#include "model/model_structure.h"
#include "stages/truth_at_knot.h"

namespace aeroid {
namespace {

// The calibration's short names of channels (b_V, k_h), and back.
const std::map<std::string, std::string> kShortToChannel = {{"V", "airspeed"}, {"h", "altitude"}};

std::string ChannelOfShortName(const std::string& s) {
  auto it = kShortToChannel.find(s);
  return it == kShortToChannel.end() ? s : it->second;
}

std::string ShortNameOfChannel(const std::string& channel) {
  for (const auto& [short_name, c] : kShortToChannel)
    if (c == channel) return short_name;
  return channel;
}

// The truth of a calibration parameter from truth.toml ([bias],
// [scale_factor], [sensors] air_data_delay_s).
std::optional<double> CalibrationTruth(const toml::table& truth, const std::string& name) {
  auto channel = ChannelOfShortName;
  if (name.rfind("b_", 0) == 0)
    return truth["bias"][channel(name.substr(2))].value<double>().value_or(0.0);
  if (name.rfind("k_", 0) == 0)
    return truth["scale_factor"][channel(name.substr(2))].value<double>().value_or(0.0);
  if (name.rfind("tau_", 0) == 0) {
    const std::string c = channel(name.substr(4));
    if (c == "airspeed" || c == "alpha" || c == "beta")
      return truth["sensors"]["air_data_delay_s"].value<double>().value_or(0.0);
    return 0.0;
  }
  return std::nullopt;  // sensor offsets: graded elsewhere
}

}  // namespace

double GradedEstimate::off_by() const {
  const double b = bound();
  return b > 0.0 ? std::abs(value - truth) / b : INFINITY;
}

std::vector<GradedEstimate> GradeModelAgainstTruth(const std::string& model_artifact,
                                                   const std::string& truth_dir,
                                                   const std::string& calibration_artifact,
                                                   std::vector<std::string>* no_truth) {
  namespace fs = std::filesystem;
  const toml::table truth = ParseTomlFile((fs::path(truth_dir) / "truth.toml").string());
  const IncrementModel truth_model =
      LoadModelStructure((fs::path(truth_dir) / "increment.toml").string());
  const ModelArtifact model = ReadModelArtifact(model_artifact);
  std::optional<IncrementModel> identified;  // read when a knot needs it
  std::optional<Calibration> cal;
  if (!calibration_artifact.empty()) cal = ReadCalibrationArtifact(calibration_artifact);
  // The calibration's name of a channel's bias and scale factor (b_V, k_alpha).
  auto calibrated = [&](const std::string& prefix, const std::string& channel) {
    const std::string name = prefix + ShortNameOfChannel(channel);
    const std::vector<std::string>& names = KinematicGlobalNames();
    if (!cal || std::find(names.begin(), names.end(), name) == names.end()) return 0.0;
    return cal->Value(name);
  };
  // The coefficients the truth increment has terms of ("CL" of "CL.alpha[1]").
  auto coefficient_of = [](const std::string& name) { return name.substr(0, name.find('.')); };
  std::vector<std::string> truth_coefficients;
  for (const std::string& n : truth_model.parameter_names())
    truth_coefficients.push_back(coefficient_of(n));
  std::vector<GradedEstimate> out;
  for (size_t j = 0; j < model.estimate_names.size(); ++j) {
    if (std::find(model.not_excited.begin(), model.not_excited.end(), static_cast<int>(j)) !=
        model.not_excited.end())
      continue;
    GradedEstimate g;
    g.name = model.estimate_names[j];
    g.tau_sensitive = std::find(model.tau_sensitive.begin(), model.tau_sensitive.end(),
                                static_cast<int>(j)) != model.tau_sensitive.end();
    g.beyond_envelope = std::find(model.beyond_envelope.begin(), model.beyond_envelope.end(),
                                  static_cast<int>(j)) != model.beyond_envelope.end();
    const bool increment =
        std::find(model.parameter_names.begin(), model.parameter_names.end(), g.name) !=
        model.parameter_names.end();
    if (g.name == "K_e")
      g.truth = truth["engine_scale"].value<double>().value_or(1.0);
    else if (auto p = truth_model.FindParameter(g.name))
      g.truth = truth_model.parameter_values()[*p];
    else if (increment) {
      if (std::find(truth_coefficients.begin(), truth_coefficients.end(), coefficient_of(g.name)) ==
          truth_coefficients.end()) {
        g.truth = 0.0;  // the truth has no increment of this coefficient
      } else {
        if (!identified) identified = LoadModelStructureString(model.structure_toml, model_artifact);
        const auto j_id = identified->FindParameter(g.name);
        const std::optional<double> t =
            j_id ? TruthAtKnot(*identified, *j_id, truth_model, nullptr) : std::nullopt;
        if (!t) {
          if (no_truth) no_truth->push_back(g.name);
          continue;
        }
        g.truth = *t;
        g.at_knot = true;
      }
    } else if (g.name.rfind("bias.", 0) == 0) {
      const std::string channel = g.name.substr(5);
      g.truth = (truth["bias"][channel].value<double>().value_or(0.0) - calibrated("b_", channel)) /
                (1.0 + calibrated("k_", channel));
    }
    else if (g.name.rfind("delay.", 0) == 0)
      g.truth = truth["sensors"]["air_data_delay_s"].value<double>().value_or(0.0);
    g.value = model.estimate_values[j];
    g.bound_white = model.crlb_white[j];
    g.bound_colored = std::isfinite(model.crlb_colored[j]) ? model.crlb_colored[j] : 0.0;
    out.push_back(g);
  }
  return out;
}

std::vector<GradedEstimate> GradeCalibrationAgainstTruth(const std::string& calibration_artifact,
                                                         const std::string& truth_dir) {
  namespace fs = std::filesystem;
  const toml::table truth = ParseTomlFile((fs::path(truth_dir) / "truth.toml").string());
  const Calibration cal = ReadCalibrationArtifact(calibration_artifact);
  const std::vector<std::string>& names = KinematicGlobalNames();
  std::vector<GradedEstimate> out;
  for (int j = 0; j < kin::kNumGlobal; ++j) {
    if (!cal.free[j]) continue;
    const auto t = CalibrationTruth(truth, names[j]);
    if (!t) continue;
    GradedEstimate g;
    g.name = names[j];
    g.truth = *t;
    g.value = cal.value[j];
    g.bound_white = cal.crlb_white[j];
    g.bound_colored = std::isfinite(cal.crlb_colored[j]) ? cal.crlb_colored[j] : 0.0;
    g.flagged = cal.biased[j] != 0;
    out.push_back(g);
  }
  return out;
}

std::string GradingReport(const std::string& title, const std::vector<GradedEstimate>& graded,
                          const std::vector<std::string>& no_truth) {
  std::string s = fmt::format("{} against the archive's truth:\n  {:<24} {:>12} {:>13}   {:<10} {:>8}\n",
                              title, "estimate", "truth", "identified", "bound", "off by");
  int within2 = 0, within3 = 0, flagged = 0, sensitive = 0, at_knot = 0, beyond = 0,
      beyond_missed = 0;
  for (const GradedEstimate& g : graded) {
    const double off = g.off_by();
    within2 += off <= 2.0;
    within3 += off <= 3.0;
    flagged += g.flagged;
    sensitive += g.tau_sensitive;
    at_knot += g.at_knot;
    beyond += g.beyond_envelope;
    beyond_missed += g.beyond_envelope && off > 3.0;
    s += fmt::format("  {:<24} {:>12.6g} {:>13.6g} +- {:<10.3g} {:>7.1f}{}{}{}{}\n", g.name,
                     g.truth, g.value, g.bound(), off, off > 3.0 ? "  <-- outside 3 bounds" : "",
                     g.flagged ? " (flagged BIASED by the stage)" : "",
                     g.tau_sensitive ? " (tau-sensitive)" : "",
                     g.beyond_envelope ? " (beyond the envelope)" : "");
  }
  s += fmt::format("  {} of {} within 2 bounds, {} of {} within 3 ({} bounds)\n", within2,
                   graded.size(), within3, graded.size(),
                   !graded.empty() && graded.front().bound_colored > 0 ? "coloured-residual"
                                                                       : "white-residual");
  if (flagged > 0)
    s += fmt::format("  {} of them flagged by the stage as biased (their bounds do not hold)\n",
                     flagged);
  if (sensitive > 0)
    s += fmt::format(
        "  {} of them tau-sensitive: the stage saw them move by more than their bound between "
        "its last two tau cases (their bounds may be too small)\n",
        sensitive);
  if (beyond > 0)
    s += fmt::format(
        "  {} of them beyond the flown envelope, as the stage marked them: the splines' "
        "extrapolation of the data ({} of them outside 3 bounds)\n",
        beyond, beyond_missed);
  if (at_knot > 0)
    s += fmt::format(
        "  {} of them of another basis than the truth increment's, graded against its value at "
        "their knot (the truth's terms of the same coefficient and multiplier there)\n",
        at_knot);
  if (!no_truth.empty()) {
    s += fmt::format(
        "  {} not graded: of another basis than the truth increment's, and not comparable at "
        "their knot (truth_at_knot.h says when):",
        no_truth.size());
    for (size_t i = 0; i < no_truth.size() && i < 8; ++i) s += (i ? ", " : " ") + no_truth[i];
    if (no_truth.size() > 8) s += fmt::format(" and {} more", no_truth.size() - 8);
    s += "\n";
  }
  return s;
}

}  // namespace aeroid
