// Ingest benchmark: writes an archive of maneuver CSV files (by default 1,000
// files of 40 channels, 60 s at 20 Hz) into a temporary folder, ingests it on
// 1 and 2 threads, and prints MB/s of CSV and maneuvers/s (plus the parser
// alone, for comparison). The archive is deleted afterwards unless --keep.
//   bench_ingest                    # 1,000 files, threads 1 and 2
//   bench_ingest --files 200 --threads 1,2 --keep
#include <CLI/CLI.hpp>

#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/channels.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "io/delimited_reader.h"
#include "io/maneuver_builder.h"
#include "io/map_channels.h"
#include "stages/ingest.h"

namespace {

namespace fs = std::filesystem;

// A value inside the channel's plausible range that varies smoothly with t.
double Signal(const aeroid::ChannelInfo& c, int k, double t) {
  double lo = std::isfinite(c.plausible_min) ? c.plausible_min : -1.0;
  double hi = std::isfinite(c.plausible_max) ? c.plausible_max : 1.0;
  const double mid = 0.5 * (lo + hi), half = 0.25 * (hi - lo);
  return mid + half * std::sin(0.3 * t * (1 + k % 7) + k);
}

void WriteArchive(const fs::path& dir, int files, int rows, double rate) {
  std::vector<aeroid::ChannelInfo> chans;
  for (const auto& c : aeroid::CanonicalChannels())
    if (c.name != "time") chans.push_back(c);
  std::string map =
      "aircraft = \"Benchjet\"\ninclude = [\"*.csv\"]\n[time]\ncolumn = 1\nunit = \"s\"\n";
  for (size_t k = 0; k < chans.size(); ++k)
    map += "[[channel]]\nname = \"" + std::string(chans[k].name) +
           "\"\ncolumn = " + std::to_string(k + 2) + "\nunit = \"" + std::string(chans[k].unit) +
           "\"\n";
  std::ofstream(dir / "map.toml") << map;
  fs::create_directories(dir / "raw");
  char buf[64];
  for (int f = 0; f < files; ++f) {
    std::string s = "time";
    for (const auto& c : chans) s += "," + std::string(c.name);
    s += "\n";
    for (int i = 0; i < rows; ++i) {
      const double t = i / rate;
      std::snprintf(buf, sizeof buf, "%.2f", t);
      s += buf;
      for (size_t k = 0; k < chans.size(); ++k) {
        std::snprintf(buf, sizeof buf, ",%.7g", Signal(chans[k], static_cast<int>(k) + f, t));
        s += buf;
      }
      s += "\n";
    }
    std::snprintf(buf, sizeof buf, "m%05d.csv", f);
    std::ofstream(dir / "raw" / buf, std::ios::binary) << s;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Ingest throughput on a generated CSV archive"};
  int files = 1000;
  double duration = 60.0, rate = 20.0;
  std::vector<int> threads{1, 2};
  bool keep = false;
  app.add_option("--files", files, "maneuver files to generate");
  app.add_option("--duration", duration, "seconds per maneuver");
  app.add_option("--rate", rate, "samples per second");
  app.add_option("--threads", threads, "thread counts to run")->delimiter(',');
  app.add_flag("--keep", keep, "keep the generated archive");
  CLI11_PARSE(app, argc, argv);

  const fs::path dir =
      fs::temp_directory_path() / ("aeroid_bench_ingest_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const int rows = static_cast<int>(std::lround(duration * rate));
  auto t0 = std::chrono::steady_clock::now();
  WriteArchive(dir, files, rows, rate);
  const double gen_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int64_t bytes = 0;
  for (const auto& e : fs::directory_iterator(dir / "raw")) bytes += e.file_size();
  std::printf(
      "archive: %d files x 40 channels x %d samples, %.1f MB of CSV in %s (made in %.1f s)\n",
      files, rows, bytes / 1e6, dir.c_str(), gen_s);

  // The parser alone, one thread, files already in the page cache.
  {
    auto s = std::chrono::steady_clock::now();
    int64_t values = 0;
    for (const auto& e : fs::directory_iterator(dir / "raw")) {
      aeroid::RawFile f = aeroid::ReadDelimitedFile(e.path().string(), {});
      values += static_cast<int64_t>(f.variables.at("").values.size());
    }
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - s).count();
    std::printf("parse only (read + sha256 + parse), 1 thread: %.1f MB/s, %.1f M values/s\n",
                bytes / 1e6 / sec, values / 1e6 / sec);
  }

  // Everything ingest does but writing (read, sha256, parse, map, checks,
  // maneuver building): the part that does not wait on the disk.
  std::vector<std::string> paths;
  for (const auto& e : fs::directory_iterator(dir / "raw")) paths.push_back(e.path().string());
  const aeroid::ChannelMap map = aeroid::ReadChannelMap((dir / "map.toml").string());
  for (int n : threads) {
    auto s = std::chrono::steady_clock::now();
    std::vector<int64_t> samples(paths.size());
    aeroid::ParallelFor(static_cast<int>(paths.size()), n, [&](int i) {
      aeroid::RawFile raw = aeroid::ReadRawFile(map, paths[i]);
      auto ms = aeroid::BuildManeuvers(aeroid::ApplyChannelMap(map, raw, nullptr), map,
                                       aeroid::QualityPolicy{}, aeroid::ManeuverInfo{});
      samples[i] = ms[0].num_samples();
    });
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - s).count();
    std::printf(
        "ingest without writing, %d thread(s): %.2f s, %.1f MB/s of CSV, %.1f maneuvers/s\n", n,
        sec, bytes / 1e6 / sec, paths.size() / sec);
  }

  aeroid::SetProgressSink({});
  int exit_code = 0;
  for (int n : threads) {
    aeroid::IngestOptions o;
    o.inputs = {(dir / "raw").string()};
    o.channel_map = (dir / "map.toml").string();
    o.output = (dir / ("out" + std::to_string(n))).string();
    o.num_threads = n;
    const std::clock_t cpu0 = std::clock();
    const aeroid::IngestSummary s = aeroid::RunIngest(o);
    const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
    if (!s.outcome.ok()) {
      std::printf("%s\n", s.BriefReport().c_str());
      exit_code = 1;
    }
    std::printf(
        "ingest with artifacts, %d thread(s): %.2f s, %.1f MB/s of CSV, %.1f maneuvers/s "
        "(%d maneuvers, %.2f h of flight data; %.1f s of CPU, the rest waits on fsync)\n",
        n, s.seconds, s.MegabytesPerSecond(), s.maneuvers / s.seconds, s.maneuvers, s.flight_hours,
        cpu);
  }
  if (!keep) fs::remove_all(dir);
  return exit_code;
}
