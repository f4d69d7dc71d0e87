// Benchmark of the aerodynamic-mode estimation at the paper's scale: 90
// increment parameters over 90,000 samples (150 maneuvers of 30 s at 20 Hz
// from `aeroid simulate`: the twin-jet archive of workflows/simulate/
// twinjet.toml with a random 90-parameter truth increment, simulated and
// ingested into --work; the paper's run took about 40 h for its whole
// schedule). Prints the time of
// one residual + Jacobian evaluation of the archive (with each maneuver's
// normal-equation block, as the LM forms it) and of the whole four-case tau
// schedule, on 1 and 2 threads, and the peak memory (getrusage).
// With --bounds it also times ComputeParameterStatistics (one evaluation with
// Jacobians and normals, plus the white and the coloured Cramer-Rao bounds);
// --no-schedule skips the schedules.
//   bench_estimate [--maneuvers 150] [--iterations 6] [--bounds] [--no-schedule] [--work DIR]
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include <CLI/CLI.hpp>

#include "core/parallel.h"
#include "estimation/increment_binding.h"
#include "estimation/maneuver_normal_equations.h"
#include "estimation/tau_schedule.h"
#include "io/maneuver_artifact.h"
#include "io/options_toml.h"
#include "model/aircraft_config.h"
#include "model/model_structure.h"
#include "stages/ingest.h"
#include "stages/simulate.h"
#include "bench_archive.h"

using namespace aeroid;

namespace {

// 25 + 25 + 25 + 5 + 5 + 5 = 90 parameters.
const char* kStructure = R"(
format = "aeroid-model-structure-1"
name = "bench 90"
[reference]
wing_area = 50.0
span = 20.0
chord = 2.7
[knots]
alpha = {values = [-2, 1, 4, 7, 10], unit = "deg"}
mach = {values = [0.35, 0.41, 0.47, 0.53, 0.6]}
[[term]]
coefficient = "CL"
name = "alpha_mach"
inputs = ["alpha", "mach"]
knots = ["alpha", "mach"]
[[term]]
coefficient = "CD"
name = "alpha_mach"
inputs = ["alpha", "mach"]
knots = ["alpha", "mach"]
[[term]]
coefficient = "Cm"
name = "alpha_mach"
inputs = ["alpha", "mach"]
knots = ["alpha", "mach"]
[[term]]
coefficient = "CY"
name = "beta"
inputs = ["mach"]
knots = ["mach"]
multiplier = "beta"
[[term]]
coefficient = "Cl_stab"
name = "p"
inputs = ["mach"]
knots = ["mach"]
multiplier = "p_hat"
[[term]]
coefficient = "Cn_stab"
name = "r"
inputs = ["mach"]
knots = ["mach"]
multiplier = "r_hat"
)";

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// CPU time of the whole process (all threads), s: under load the wall time
// of a run says more about the other jobs than about this one.
double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec +
         1e-6 * u.ru_stime.tv_usec;
}

double PeakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // kB on Linux
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  int maneuvers = 150, iterations = 6;
  std::string work = "/tmp/aeroid-bench-estimate";
  const std::string config_path =
      std::string(AEROID_SOURCE_DIR) + "/workflows/simulate/twinjet.toml";
  CLI::App app("aerodynamic-mode estimation benchmark");
  app.add_option("--maneuvers", maneuvers, "maneuvers in the archive (30 s each, 20 Hz)");
  app.add_option("--work", work, "work folder (archive and maneuver artifacts)");
  app.add_option("--iterations", iterations, "LM iterations per tau case at most");
  bool bounds = false, no_schedule = false;
  app.add_flag("--bounds", bounds, "also time the Cramer-Rao bounds (white and coloured)");
  app.add_flag("--no-schedule", no_schedule, "skip the tau schedules");
  CLI11_PARSE(app, argc, argv);

  IncrementModel truth = LoadModelStructureString(kStructure, "bench structure");
  std::vector<double> theta(truth.parameter_count());
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int j = 0; j < truth.parameter_count(); ++j) {
    const Coefficient c = truth.parameter_coefficient(j);
    const double scale = c == Coefficient::kCL ? 0.02 : c == Coefficient::kCD ? 0.002 : 0.004;
    theta[j] = scale * normal(rng);
  }
  truth.SetParameterValues(theta);
  // The twin-jet archive's config with this truth, K_e 0.9 and count.
  auto t0 = std::chrono::steady_clock::now();
  fs::remove_all(work);
  fs::create_directories(work);
  std::ofstream(work + "/truth_increment.toml") << WriteModelStructureToml(truth);
  toml::table sim = ParseTomlFile(config_path);
  const fs::path sim_dir = fs::path(config_path).parent_path();
  const std::string aircraft_path =
      (sim_dir / *sim["truth"]["aircraft"].value<std::string>()).lexically_normal().string();
  sim["truth"].as_table()->insert_or_assign("aircraft", aircraft_path);
  sim["truth"].as_table()->insert_or_assign("increment", work + "/truth_increment.toml");
  sim["truth"].as_table()->insert_or_assign("engine_scale", 0.9);
  // Calm air, as the figures in BENCHMARKS.md were measured (the shipped
  // twin-jet archive flies in light turbulence since 2026-12-17).
  sim["turbulence"].as_table()->insert_or_assign("enabled", false);
  std::vector<Maneuver> archive = SimulateAndIngest(sim, work, maneuvers, 2);
  maneuvers = static_cast<int>(archive.size());
  const Aircraft apriori = LoadAircraftConfig(aircraft_path);
  long samples = 0;
  for (const Maneuver& m : archive) samples += m.num_samples();
  std::printf(
      "archive: %d maneuvers, %ld samples, %d parameters (aeroid simulate + ingest in %.1f s)\n",
              maneuvers, samples, truth.parameter_count(), Seconds(t0));

  AeroProblemConfig config;
  config.estimate_engine_scale = false;  // exactly the 90 increment parameters
  const std::map<std::string, double> weights = ChannelWeights(archive, config, {});
  auto make_problem = [&] {
    std::vector<FilterData> data;
    for (const Maneuver& m : archive) data.push_back(MakeFilterData(m, apriori, config, weights));
    IncrementModel start = LoadModelStructureString(kStructure, "bench structure");
    Aircraft a = apriori;
    a.engine_scale = 0.9;
    return std::make_unique<AeroProblem>(a, std::move(start), std::move(data), config);
  };

  double eval_time[3] = {0, 0, 0}, schedule_time[3] = {0, 0, 0};
  for (int threads : {1, 2}) {
    std::unique_ptr<AeroProblem> problem;
    MultiManeuverEstimate start;
    // One evaluation: residuals, Jacobians and each maneuver's J^T J, J^T r.
    std::vector<double> costs(maneuvers);
    double best = 1e30, best_cpu = 1e30;
    for (int rep = 0; rep < 2; ++rep) {
      // A fresh problem per repetition: an archive whose whole Jacobian fits
      // the evaluation memo (aero_problem.h, up to 128 MiB: about 20 of these
      // maneuvers) would answer the second one from the memo.
      problem = make_problem();
      problem->SetTau(0.5);
      start = problem->InitialEstimate();
      t0 = std::chrono::steady_clock::now();
      const double c0 = CpuSeconds();
      ParallelFor(maneuvers, threads, [&](int k) {
        ManeuverResiduals r;
        problem->Evaluate(k, start.global, start.local[k], true, &r);
        const Eigen::MatrixXd h = internal::SymmetricGram(r.jac_global);  // as EvaluateNormals
        costs[k] = 0.5 * r.residuals.squaredNorm() + 1e-300 * h(0, 0);
      });
      best = std::min(best, Seconds(t0));
      best_cpu = std::min(best_cpu, CpuSeconds() - c0);
    }
    eval_time[threads] = best;
    const int ng = problem->num_global();
    std::printf(
        "threads %d: one residual+Jacobian evaluation %.3f s (cpu %.3f s, %.1f us/sample)\n",
        threads, best, best_cpu, 1e6 * best_cpu / samples);

    if (bounds) {
      LmOptions lm;
      lm.num_threads = threads;
      t0 = std::chrono::steady_clock::now();
      const double c1 = CpuSeconds();
      const ParameterStatistics st = ComputeParameterStatistics(*problem, start, lm);
      std::printf(
          "threads %d: Cramer-Rao bounds (evaluation + normals + white + coloured) %.3f s (cpu "
          "%.3f s); median crlb_colored / crlb_white %.3g\n",
          threads, Seconds(t0), CpuSeconds() - c1, [&] {
            std::vector<double> r;
            for (int j = 0; j < ng; ++j) r.push_back(st.crlb_colored[j] / st.crlb_white[j]);
            std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
            return r.empty() ? 0.0 : r[r.size() / 2];
          }());
    }
    if (no_schedule) continue;
    MultiManeuverEstimate estimate = start;
    TauScheduleOptions options;
    options.lm.num_threads = threads;
    options.lm.max_iterations = iterations;
    options.lm.function_tolerance = 1e-6;
    t0 = std::chrono::steady_clock::now();
    const double c0 = CpuSeconds();
    const TauScheduleResult result = RunTauSchedule(problem.get(), options, &estimate);
    schedule_time[threads] = Seconds(t0);
    std::printf("threads %d: schedule %.1f s (cpu %.1f s);", threads, schedule_time[threads],
                CpuSeconds() - c0);
    for (const TauCase& c : result.cases)
      std::printf(" tau %.2g: %d it cost %.4g;", c.tau_s, c.lm.iterations, c.lm.final_cost);
    double err = 0.0;
    for (int j = 0; j < ng; ++j) err = std::max(err, std::abs(estimate.global[j] - theta[j]));
    std::printf(" max |theta - truth| %.3g\n", err);
  }
  std::printf("speed-up on 2 threads: evaluation %.2f, schedule %.2f\n",
              eval_time[1] / eval_time[2], schedule_time[1] / schedule_time[2]);
  std::printf("peak memory (max RSS): %.0f MB\n", PeakRssMb());
  return 0;
}
