// Reads back from a model artifact the estimate options it ran with and the
// air-data delays it used (see model_delays.h).
#include "stages/model_delays.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "estimation/model_artifact.h"
#include "io/artifact.h"
#include "io/options_toml.h"

namespace aeroid {

EstimateOptions EstimateOptionsOfModel(const std::string& path) {
  return EstimateOptionsOfModel(
      ArtifactReader(path, kModelSchema, kModelSchemaVersion).ReadProvenance(), path);
}

EstimateOptions EstimateOptionsOfModel(const Provenance& p, const std::string& path) {
  std::string text;
  for (const OptionField& f : p.options) text += f.name + " = " + f.value + "\n";
  const std::string where = ArtifactWhere(path, "/provenance/options");
  const toml::table t = ParseTomlString(text, where);
  EstimateOptions o;
  internal::TomlFieldReader reader{t, where, {}, RenamedKeysOf<EstimateOptions>(t, where)};
  o.VisitFields(reader);
  return o;
}

std::array<ModelAirDataDelay, 3> ModelAirDataDelays(const std::string& path) {
  const EstimateOptions o = EstimateOptionsOfModel(path);
  // With the sensors at the CG the air data were advanced by the
  // calibration's delays before the fit, which modelled none.
  if (o.sensor_model != "instruments")
    throw InputError(ArtifactWhere(path, "/provenance/options"),
                     "the model was fitted with sensor_model = \"" + o.sensor_model +
                         "\": it modelled no air-data delay (the calibration's were applied "
                         "to the data)",
                     "Give a model of the estimate stage with sensor_model = \"instruments\" "
                     "(the default) and instrument_delays");
  const ModelArtifact a = ReadModelArtifact(path);
  std::array<ModelAirDataDelay, 3> out;
  const char* channels[3] = {"airspeed", "alpha", "beta"};
  for (int c = 0; c < 3; ++c) {
    ModelAirDataDelay& d = out[c];
    d.channel = channels[c];
    if (o.air_data_delays_s.size() == 3) d.value = o.air_data_delays_s[c];
    for (size_t k = 0; k < a.estimate_names.size(); ++k) {
      if (a.estimate_names[k] != "delay." + d.channel && a.estimate_names[k] != "delay.air_data")
        continue;
      d.estimated = true;
      d.value = a.estimate_values[k];
      d.crlb_white = a.crlb_white.size() > static_cast<int>(k) ? a.crlb_white[k] : 0.0;
      d.crlb_colored = a.crlb_colored.size() > static_cast<int>(k) ? a.crlb_colored[k] : 0.0;
      d.tau_sensitive = std::find(a.tau_sensitive.begin(), a.tau_sensitive.end(),
                                  static_cast<int>(k)) != a.tau_sensitive.end();
    }
    if (!std::isfinite(d.value) || d.value < 0.0)
      throw InputError(ArtifactWhere(path, "/estimates"),
                       "the " + d.channel + " delay the model used is not a delay (" +
                           std::to_string(d.value) + " s)",
                       "Run the estimate stage again");
  }
  return out;
}

}  // namespace aeroid
