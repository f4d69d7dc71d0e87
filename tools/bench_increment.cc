// Benchmark of the incremental model's per-sample evaluation, the estimator's
// inner loop: the paper's F-14 Table 5 structure (393 parameters over 45
// terms), samples along smooth maneuver-like trajectories over the envelope
// (alpha -4..40 deg, Mach 0.2-0.95, both regimes). Prints the time per sample
// of (1) the stability-axis coefficients with their parameter and variable
// derivatives, (2) that plus the body-axis rotation and the dense 6 x 393
// body-axis parameter Jacobian, and the total for the paper's 90,000 samples
// (process CPU time, single thread, fastest of the repeats).
//   bench_increment --samples 90000 --repeats 5
#include <time.h>

#include <cmath>
#include <cstdio>
#include <random>

#include <CLI/CLI.hpp>

#include "model/increment_forces.h"
#include "model/model_structure.h"

namespace {
using aeroid::IncrementVariable;
using aeroid::IncrementVariables;
using V = IncrementVariable;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::vector<IncrementVariables> Trajectory(const aeroid::IncrementModel& model, int n) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<IncrementVariables> out(n);
  double phase[8];
  for (double& p : phase) p = 6.283 * u(rng);
  for (int i = 0; i < n; ++i) {
    const double t = 0.05 * i;  // 20 samples/s
    IncrementVariables& v = out[i];
    v[V::kAlpha] = (18 + 22 * std::sin(0.11 * t + phase[0])) * kDeg;
    v[V::kMach] = 0.575 + 0.375 * std::sin(0.013 * t + phase[1]);
    v[V::kBeta] = 4 * kDeg * std::sin(0.7 * t + phase[2]);
    v[V::kAirspeed] = 300.0 * v[V::kMach];
    v[V::kQbar] = 0.5 * 0.9 * v[V::kAirspeed] * v[V::kAirspeed];
    v[V::kP] = 0.5 * std::sin(1.3 * t + phase[3]);
    v[V::kQ] = 0.2 * std::sin(0.9 * t + phase[4]);
    v[V::kR] = 0.1 * std::sin(0.6 * t + phase[5]);
    v[V::kDeltaE] = 8 * kDeg * std::sin(0.5 * t + phase[6]);
    v[V::kDeltaA] = 5 * kDeg * std::sin(1.1 * t + phase[7]);
    v[V::kDeltaR] = 3 * kDeg * std::sin(0.8 * t);
    v[V::kDeltaF] = v[V::kMach] < 0.4 ? 10 * kDeg : 0.0;
    v[V::kDeltaSb] = 0.2 * (std::sin(0.05 * t) > 0.8);
    v[V::kDeltaSweep] = 5 * kDeg * std::sin(0.02 * t);
    v[V::kGear] = v[V::kMach] < 0.25 ? 1.0 : 0.0;
    model.FillDerivedVariables(&v);
  }
  return out;
}

// Process CPU time: on a shared, loaded machine it counts only the time this
// process ran, unlike wall-clock time.
double CpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Incremental model evaluation benchmark"};
  std::string structure = std::string(AEROID_SOURCE_DIR) + "/workflows/structures/f14_table5.toml";
  int samples = 90000, repeats = 5;
  app.add_option("--structure", structure, "model structure TOML");
  app.add_option("--samples", samples, "samples per pass")->check(CLI::PositiveNumber);
  app.add_option("--repeats", repeats, "passes; the fastest is reported")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  const aeroid::IncrementModel model = aeroid::LoadModelStructure(structure);
  const std::vector<IncrementVariables> vars = Trajectory(model, samples);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  std::vector<double> theta(model.parameter_count());
  for (double& t : theta) t = u(rng);
  aeroid::IncrementEvaluation eval = model.MakeEvaluation();
  Eigen::MatrixXd jacobian(6, model.parameter_count());

  double best_eval = 1e300, best_full = 1e300, checksum = 0.0;
  int low = 0;
  for (int r = 0; r < repeats; ++r) {
    double start = CpuSeconds();
    for (const auto& v : vars) {
      model.Evaluate(v, theta, &eval);
      checksum += eval.coefficient[0] + eval.d_coefficient_d_parameter[7];
      low += eval.low_regime;
    }
    best_eval = std::min(best_eval, CpuSeconds() - start);
    start = CpuSeconds();
    for (const auto& v : vars) {
      model.Evaluate(v, theta, &eval);
      const aeroid::BodyIncrement body = aeroid::ToBodyAxes(eval, v);
      aeroid::BodyParameterJacobian(model, eval, v[V::kAlpha], &jacobian);
      checksum += body.coefficient[2] + jacobian(2, 3);
    }
    best_full = std::min(best_full, CpuSeconds() - start);
  }
  std::printf("structure: %s\n", structure.c_str());
  std::printf("parameters: %d, terms: %d, samples: %d (%.1f%% low-Mach), repeats: %d\n",
              model.parameter_count(), model.term_count(), samples,
              100.0 * low / (double(samples) * repeats), repeats);
  std::printf("coefficients + parameter/variable derivatives: %.0f ns/sample, %.3f s per %d\n",
              1e9 * best_eval / samples, best_eval, samples);
  std::printf("  + body axes + 6 x %d parameter Jacobian:     %.0f ns/sample, %.3f s per %d\n",
              model.parameter_count(), 1e9 * best_full / samples, best_full, samples);
  std::printf("checksum %.6g\n", checksum);
  return 0;
}
