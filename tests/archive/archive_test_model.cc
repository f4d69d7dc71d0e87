// Test models for the archive tests (see archive_test_model.h).
#include "archive/archive_test_model.h"

#include <random>

#include "model/model_structure.h"

namespace aeroid::testing {

std::string RichStructureToml() {
  return R"toml(
name = "archive test increment"
[reference]
wing_area = 27.87
span = 9.144
chord = 3.45
reference_speed = 150.0
mach_switch = 0.3
[knots]
alpha = {values = [-5, 0, 5, 10, 20], unit = "deg"}
mach = [0.2, 0.4, 0.6, 0.8]
beta = {values = [-10, 0, 10], unit = "deg"}
[[term]]
coefficient = "CL"
name = "alpha_mach"
inputs = ["alpha", "mach"]
knots = ["alpha", "mach"]
extrapolation = ["linear", "clamp"]
regime = "high"
[[term]]
coefficient = "CL"
name = "alpha_low"
inputs = ["alpha"]
knots = ["alpha"]
regime = "low"
[[term]]
coefficient = "CD"
name = "alpha"
inputs = ["alpha"]
knots = ["alpha"]
extrapolation = "linear"
[[term]]
coefficient = "CD"
name = "beta2"
multiplier = "beta^2"
[[term]]
coefficient = "CY"
name = "beta"
inputs = ["beta"]
knots = ["beta"]
[[term]]
coefficient = "Cl_stab"
name = "p"
multiplier = "p_stab_hat"
[[term]]
coefficient = "Cn_stab"
name = "r"
inputs = ["alpha"]
knots = ["alpha"]
multiplier = "r_stab_hat"
[[term]]
coefficient = "Cm"
name = "q"
multiplier = "q_hat"
[[term]]
coefficient = "Cm"
name = "de_qbar"
multiplier = "delta_e*qbar/1e4"
[[term]]
coefficient = "CX"
name = "v"
multiplier = "v_ratio*mach^-1"
[[term]]
coefficient = "Cn"
name = "dr"
multiplier = "delta_r"
[[term]]
coefficient = "CZ"
name = "gear"
multiplier = "gear"
regime = "low"
[[term]]
coefficient = "Cl"
name = "da"
multiplier = "delta_a*p_hat^3"
)toml";
}

IncrementModel RichModel(unsigned seed) {
  IncrementModel m = LoadModelStructureString(RichStructureToml(), "rich test structure");
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  std::vector<double> values(m.parameter_count());
  for (double& v : values) v = u(rng);
  m.SetParameterValues(values);
  return m;
}

std::string WriteTestArtifact(const std::string& path, const IncrementModel& model,
                              const std::vector<InputRecord>& inputs,
                              const std::string& aircraft_source, double bound_scale) {
  const int n = model.parameter_count();
  ModelArtifact a;
  a.aircraft_name = "test aircraft";
  a.aircraft_source = aircraft_source;
  a.structure_toml = WriteModelStructureToml(model);
  a.parameter_names = model.parameter_names();
  a.parameter_values = Eigen::Map<const Eigen::VectorXd>(model.parameter_values().data(), n);
  a.parameter_free.assign(n, 1);
  a.estimate_names = a.parameter_names;
  a.estimate_values = a.parameter_values;
  a.crlb_white = bound_scale * a.parameter_values.cwiseAbs().array() + 1e-4;
  a.crlb_colored = 2.0 * a.crlb_white;
  a.covariance_white = a.crlb_white.array().square().matrix().asDiagonal();
  a.covariance_colored = a.crlb_colored.array().square().matrix().asDiagonal();
  a.correlation = Eigen::MatrixXd::Identity(n, n);
  a.residual_variance = 1.0;
  a.num_residuals = 1000;
  a.rank = n;
  a.local_values.resize(0, 0);
  a.summary = "test artifact";
  WriteModelArtifact(path, a, Provenance{"estimate", inputs, {}});
  return path;
}

}  // namespace aeroid::testing
