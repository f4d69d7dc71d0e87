// Benchmark of `aeroid simulate`: writes a synthetic archive of N maneuvers
// (default 1,000, about 9 h of flight data as in the paper) on 1 and 2
// threads into a temporary folder, prints maneuvers/s and flight hours per
// minute of wall time, and checks that both runs wrote identical files.
//   bench_simulate [--maneuvers 1000] [--config workflows/simulate/f16_demo.toml]
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "core/progress.h"
#include "core/sha256.h"
#include "stages/simulate.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"bench_simulate: speed of the synthetic archive generator"};
  int maneuvers = 1000;
  std::string config = std::string(AEROID_SOURCE_DIR) + "/workflows/simulate/f16_demo.toml";
  app.add_option("--maneuvers", maneuvers, "maneuvers to write");
  app.add_option("--config", config, "simulation config");
  CLI11_PARSE(app, argc, argv);
  aeroid::SetProgressSink({});
  const fs::path base =
      fs::temp_directory_path() / fmt::format("aeroid-bench-simulate-{}", getpid());
  std::string digest[3];
  for (int threads : {1, 2}) {
    aeroid::SimulateOptions o;
    o.config = config;
    o.output = (base / std::to_string(threads)).string();
    o.maneuvers = maneuvers;
    o.num_threads = threads;
    const auto t0 = std::chrono::steady_clock::now();
    aeroid::SimulateSummary s = aeroid::RunSimulate(o);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::string all;
    for (int i = 1; i <= maneuvers; ++i)
      for (const auto& e : fs::directory_iterator(fs::path(o.output) / "raw"))
        if (e.path().filename().string().rfind(fmt::format("m{:04d}_", i), 0) == 0)
          all += aeroid::Sha256OfFile(e.path().string());
    digest[threads] = aeroid::Sha256Hex(all);
    fmt::print(
        "{} thread(s): {} maneuvers, {:.2f} h of flight data, {} samples in {:.1f} s: "
        "{:.1f} maneuvers/s, {:.1f} h of data per minute ({} ended early, {} failed)\n",
        threads, s.maneuvers, s.flight_hours, s.samples, sec, s.maneuvers / sec,
        s.flight_hours / sec * 60.0, s.ended_early, s.outcome.failures.size());
  }
  fmt::print("1 and 2 threads wrote {} files\n",
             digest[1] == digest[2] ? "identical" : "DIFFERENT");
  fs::remove_all(base);
  return digest[1] == digest[2] ? 0 : 1;
}
