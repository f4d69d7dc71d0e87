// Benchmark of the kinematic stage: synthetic maneuvers from `aeroid
// simulate` (default 1,000 of the twin-jet archive, workflows/simulate/
// twinjet.toml: 30 s at 25 Hz, with its sensor errors; simulated and
// ingested into --work), maneuvers per second on 1 and 2
// threads for (a) one evaluation of every maneuver's weighted innovations and
// exact Jet Jacobians (the unit of work of each Levenberg-Marquardt
// iteration) and (b) the whole stage (LM fits, statistics; noise updates as
// --noise-cycles says), and whether both thread counts give identical numbers.
// --gusts runs the filter with its three gust (turbulence) states.
// With --config (a stage config's [kinematic] table) and maneuver artifacts
// it times those maneuvers with those options instead (e.g. the demo's);
// --evaluation-only runs (a) once on 1 thread and stops (for callgrind).
//   bench_kinematic --maneuvers 1000 --rate 25 --iterations 3 [--gusts] [--work DIR]
//   bench_kinematic --config workflows/kinematic/f16_demo.toml --evaluation-only demo-output/maneuvers/*.h5
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>

#include "core/parallel.h"
#include "core/progress.h"
#include "estimation/kinematic_data.h"
#include "estimation/kinematic_noise.h"
#include "estimation/kinematic_problem.h"
#include "io/maneuver_artifact.h"
#include "io/options_toml.h"
#include "stages/ingest.h"
#include "stages/kinematic.h"
#include "stages/simulate.h"
#include "bench_archive.h"

namespace {
double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

static int Run(int argc, char** argv) {
  using namespace aeroid;
  namespace fs = std::filesystem;
  int count = 1000, iterations = 3, noise_cycles = 0;
  double rate = 25.0;
  bool gusts = false, evaluation_only = false;
  std::string config;
  std::vector<std::string> files;
  std::string work = "/tmp/aeroid-bench-kinematic";
  const std::string config_path = std::string(AEROID_SOURCE_DIR) + "/workflows/simulate/twinjet.toml";
  CLI::App app{"kinematic stage benchmark"};
  app.add_option("--maneuvers", count, "synthetic maneuvers");
  app.add_option("--rate", rate, "Hz");
  app.add_option("--work", work, "work folder (archive and maneuver artifacts)");
  app.add_option("--iterations", iterations, "LM iterations of the whole-stage run");
  app.add_option("--noise-cycles", noise_cycles, "noise updates of the whole-stage run");
  app.add_flag("--gusts", gusts, "filter with gust states");
  app.add_option("--config", config, "a kinematic stage config: its [kinematic] options");
  app.add_flag("--evaluation-only", evaluation_only, "(a) once on 1 thread, nothing else");
  app.add_option("maneuvers", files, "maneuver artifacts (instead of simulating; needs --config)");
  CLI11_PARSE(app, argc, argv);
  SetProgressSink({});
  if (files.empty() != config.empty()) {
    std::fprintf(stderr, "bench_kinematic: --config and maneuver artifacts go together\n");
    return 2;
  }

  KinematicOptions options;
  std::vector<Maneuver> maneuvers;
  auto t0 = std::chrono::steady_clock::now();
  if (!config.empty()) {
    const toml::table table = ParseTomlFile(config);
    ReadOptionsToml(*table["kinematic"].as_table(), config + " [kinematic]", &options);
    for (const std::string& f : files) maneuvers.push_back(ReadManeuverArtifact(f));
    count = static_cast<int>(maneuvers.size());
    gusts = options.gust_states;
    std::printf("read %d maneuvers (%s) in %.1f s\n", count, config.c_str(), Seconds(t0));
  } else {
    // The twin-jet archive's config with this count and rate, its paths absolute.
    t0 = std::chrono::steady_clock::now();
    toml::table sim = ParseTomlFile(config_path);
    const fs::path sim_dir = fs::path(config_path).parent_path();
    for (const char* k : {"aircraft", "increment"})
      if (auto p = sim["truth"][k].value<std::string>())
        sim["truth"].as_table()->insert_or_assign(k, (sim_dir / *p).lexically_normal().string());
    sim["archive"].as_table()->insert_or_assign("output_rate_hz", rate);
    // Calm air, as the figures in BENCHMARKS.md were measured (the shipped
    // twin-jet archive flies in light turbulence since 2026-12-17).
    sim["turbulence"].as_table()->insert_or_assign("enabled", false);
    fs::remove_all(work);
    fs::create_directories(work);
    maneuvers = SimulateAndIngest(sim, work, count, 2);
    count = static_cast<int>(maneuvers.size());
    std::printf("simulated and ingested %d maneuvers (aeroid simulate, %s) at %.0f Hz (%d samples "
                "each) in %.1f s\n",
                count, config_path.c_str(), rate, maneuvers[0].num_samples(), Seconds(t0));
    options.noise_cycles = noise_cycles;
    options.max_iterations = iterations;
    options.gust_states = gusts;
  }
  options.keep_states = false;

  // (a) residuals + Jacobians of every maneuver.
  std::vector<KinematicData> data;
  KinematicLayout layout;
  layout.global = Eigen::VectorXd::Zero(kin::kNumGlobal);
  for (const auto& n : options.free) layout.free_global.push_back(FindKinematicGlobal(n));
  std::sort(layout.free_global.begin(), layout.free_global.end());
  for (const auto& n : options.free_local) layout.free_local.push_back(FindKinematicLocal(n));
  layout.max_delay_s = options.max_delay;
  for (const Maneuver& m : maneuvers) {
    data.push_back(KinematicDataFromManeuver(m, options.outputs, options.use_angular_accelerations));
    // The stage's comparison window of the channels with a free delay.
    for (int j = 0; j < kKinOutputs; ++j)
      data.back().delayed[j] = std::binary_search(layout.free_global.begin(),
                                                  layout.free_global.end(), kin::kDelayOut + j);
    data.back().delay_margin = static_cast<int>(std::ceil(options.max_delay / data.back().dt));
    Eigen::VectorXd l = Eigen::VectorXd::Zero(kin::kNumLocal);
    l.head<kKinStates>() = KinematicStateFromMeasurements(data.back(), 0);
    layout.local.push_back(l);
  }
  KinematicNoise noise = InitialKinematicNoise(data, {1, 1, 1, 0.01, 0.01, 0.01, 5});
  noise.prediction = options.Prediction();
  if (gusts) {
    noise.gust_length = options.gust_scale_length;
    noise.gust_rms.fill(options.gust_rms);
  }
  KinematicProblem problem(&data, layout, noise, {0.1, 0.001, 0.001, 0.001, 0.001, 0.001, 0.5});
  const MultiManeuverEstimate est = problem.InitialEstimate();
  std::printf("filter states: %d%s\n", gusts ? kKinFilterStates : kKinStates,
              gusts ? " (with gust states)" : "");
  std::printf("free: %d global + %d local per maneuver (%d Jet passes of width %d)\n",
              problem.num_global(), problem.num_local(0),
              (problem.num_global() + problem.num_local(0) + kKinJetWidth - 1) / kKinJetWidth,
              kKinJetWidth);
  // FNV-1a over the bytes of every residual and Jacobian entry, in maneuver
  // order: equal hashes before and after a change mean bitwise equal numbers.
  std::vector<uint64_t> checksum(3, 0);
  for (int threads : {1, 2}) {
    if (evaluation_only && threads > 1) break;
    std::vector<uint64_t> sums(count);
    t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    ParallelFor(count, threads, [&](int k) {
      ManeuverResiduals r;
      problem.Evaluate(k, est.global, est.local[k], true, &r);
      uint64_t h = 14695981039346656037ull;
      for (const Eigen::MatrixXd& m : {Eigen::MatrixXd(r.residuals), r.jac_global, r.jac_local}) {
        const auto* b = reinterpret_cast<const unsigned char*>(m.data());
        for (size_t i = 0; i < sizeof(double) * m.size(); ++i) h = (h ^ b[i]) * 1099511628211ull;
      }
      sums[k] = h;
    });
    const double s = Seconds(t0);
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    uint64_t total = 14695981039346656037ull;
    for (uint64_t x : sums) total = (total ^ x) * 1099511628211ull;
    checksum[threads] = total;
    std::printf("(a) residuals + exact Jacobians, %d thread%s: %.2f s (%.2f CPU-s), %.1f "
                "maneuvers/s, hash %016llx\n",
                threads, threads > 1 ? "s" : "", s, cpu, count / s,
                static_cast<unsigned long long>(total));
  }
  if (evaluation_only) return 0;
  std::printf("(a) identical on 1 and 2 threads: %s\n", checksum[1] == checksum[2] ? "yes" : "NO");

  // (b) the whole stage.
  std::vector<KinematicSummary> runs;
  for (int threads : {1, 2}) {
    options.num_threads = threads;
    t0 = std::chrono::steady_clock::now();
    runs.push_back(RunKinematicOnManeuvers(options, maneuvers));
    const double s = Seconds(t0);
    std::printf(
        "(b) whole stage (%d LM iterations at most, %d noise cycles), %d thread%s: %.1f s, "
        "%.2f maneuvers/s, %d iterations done\n",
        iterations, noise_cycles, threads, threads > 1 ? "s" : "", s, count / s,
        runs.back().lm.iterations);
  }
  bool same = runs[0].final_cost == runs[1].final_cost;
  for (size_t i = 0; i < runs[0].estimates.size(); ++i)
    same &= runs[0].estimates[i].value == runs[1].estimates[i].value &&
            runs[0].estimates[i].crlb_white == runs[1].estimates[i].crlb_white &&
            runs[0].estimates[i].crlb_colored == runs[1].estimates[i].crlb_colored;
  std::printf("(b) identical estimates and bounds on 1 and 2 threads: %s\n", same ? "yes" : "NO");
  std::printf("%s", runs[1].BriefReport().c_str());
  return same && checksum[1] == checksum[2] ? 0 : 1;
}

// A bad config or maneuver path is an InputError naming the file: printed,
// exit 1 (it was uncaught and aborted).
int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_kinematic: %s\n", e.what());
    return 1;
  }
}
