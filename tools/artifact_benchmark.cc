// Benchmark of the maneuver artifact writer and reader at ingest's size: 40
// canonical channels x 1,200 samples per file. Prints the time per file for
// the whole atomic write (HDF5 + fsync + rename) and for reading, with one and
// two threads, where one write's time goes, and the floor set by the disk:
// a plain file of the same size written and fsynced (and renamed with its
// folder fsynced, as Commit does).
//   artifact_benchmark [folder] [files]      (default: a folder under /tmp, 100)
#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/channels.h"
#include "core/parallel.h"
#include "io/artifact.h"
#include "io/maneuver_artifact.h"

namespace {
namespace fs = std::filesystem;
using aeroid::Maneuver;

Maneuver IngestSizedManeuver() {
  Maneuver m;
  m.info.id = "bench";
  m.info.source_file = "raw/bench.csv";
  m.info.source_sha256 = std::string(64, 'a');
  m.info.aircraft = "F-14";
  m.info.sample_rate = 20.0;
  m.info.mach = 0.6;
  m.info.configuration = {{"flaps", "up"}};
  const int n = 1200;
  m.time = Eigen::VectorXd::LinSpaced(n, 0.0, (n - 1) / 20.0);
  int k = 0;
  for (const aeroid::ChannelInfo& c : aeroid::CanonicalChannels()) {
    if (c.name == "time" || k == 40) continue;
    m.channels[std::string(c.name)] = (m.time.array() * (0.1 + 0.01 * k)).sin().matrix();
    ++k;
  }
  m.sensors["alpha_vane"].position_body = Eigen::Vector3d(5, 0, 0);
  m.quality.push_back({aeroid::Severity::kInfo, "resampled", "", "resampled", 0});
  return m;
}

// CPU seconds (user + system) used by this process so far: under a loaded
// machine this is steadier than wall time.
double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path folder = argc > 1 ? fs::path(argv[1]) : fs::temp_directory_path() / "aeroid-bench";
  const int files = argc > 2 ? std::stoi(argv[2]) : 100;
  fs::remove_all(folder);
  fs::create_directories(folder);
  const Maneuver m = IngestSizedManeuver();
  const aeroid::Provenance provenance{
      "ingest", {{"raw/bench.csv", std::string(64, 'a'), "raw_data"}}, {}};
  const double payload_mb = (m.channels.size() + 1) * m.num_samples() * 8.0 / 1e6;
  // The CSV text of such a maneuver is about 12 characters per value.
  const double csv_mb = (m.channels.size() + 1) * m.num_samples() * 12.0 / 1e6;
  std::printf("maneuver: %zu channels x %d samples (%.2f MB of doubles, ~%.2f MB as CSV)\n",
              m.channels.size(), m.num_samples(), payload_mb, csv_mb);
  for (int threads : {1, 2}) {
    auto start = std::chrono::steady_clock::now();
    double cpu = CpuSeconds();
    aeroid::ParallelFor(files, threads, [&](int i) {
      aeroid::WriteManeuverArtifact((folder / ("m" + std::to_string(i) + ".h5")).string(), m,
                                    provenance);
    });
    const double write = Seconds(start);
    const double write_cpu = CpuSeconds() - cpu;
    start = std::chrono::steady_clock::now();
    cpu = CpuSeconds();
    double check = 0;
    aeroid::ParallelFor(files, threads, [&](int i) {
      const Maneuver back =
          aeroid::ReadManeuverArtifact((folder / ("m" + std::to_string(i) + ".h5")).string());
      if (i == 0) check = back.at("alpha")(5);
    });
    const double read = Seconds(start);
    const double read_cpu = CpuSeconds() - cpu;
    const auto file_size = fs::file_size(folder / "m0.h5");
    std::printf(
        "%d thread(s), %d files of %.2f MB: write %.2f ms/file wall (%.0f MB/s of CSV "
        "equivalent), %.2f ms/file CPU; read %.2f ms/file wall, %.2f ms/file CPU  [check %.3f]\n",
        threads, files, file_size / 1e6, write / files * 1e3, csv_mb * files / write,
        write_cpu / files * 1e3, read / files * 1e3, read_cpu / files * 1e3, check);
  }
  // Where the time of one write goes: opening (H5Fcreate, root attributes,
  // provenance), the 40 channel datasets, and Commit (H5Fclose, fsync, rename).
  double open_s = 0, data_s = 0, commit_s = 0;
  for (int i = 0; i < files; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    aeroid::ArtifactWriter w((folder / ("phase" + std::to_string(i) + ".h5")).string(),
                             "aeroid.bench", 1, provenance);
    auto t1 = std::chrono::steady_clock::now();
    for (const auto& [name, samples] : m.channels) w.WriteVector("/channels/" + name, samples, "1");
    auto t2 = std::chrono::steady_clock::now();
    w.Commit();
    auto t3 = std::chrono::steady_clock::now();
    open_s += std::chrono::duration<double>(t1 - t0).count();
    data_s += std::chrono::duration<double>(t2 - t1).count();
    commit_s += std::chrono::duration<double>(t3 - t2).count();
  }
  std::printf("one write, 1 thread: open %.2f ms, 40 datasets %.2f ms, commit %.2f ms\n",
              open_s / files * 1e3, data_s / files * 1e3, commit_s / files * 1e3);

  // The disk's floor: the same number of bytes written and fsynced, no HDF5;
  // then also renamed with the folder fsynced, as Commit does.
  const std::string bytes(fs::file_size(folder / "m0.h5"), 'x');
  for (bool publish : {false, true}) {
    auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < files; ++i) {
      const std::string p = (folder / ("plain" + std::to_string(i))).string();
      const int fd = ::open(p.c_str(), O_CREAT | O_WRONLY | O_TRUNC, 0644);
      if (fd < 0 || ::write(fd, bytes.data(), bytes.size()) != static_cast<ssize_t>(bytes.size()) ||
          ::fsync(fd) != 0)
        std::perror("plain write");
      ::close(fd);
      if (publish) {
        std::rename(p.c_str(), (p + ".h5").c_str());
        const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
        if (dir < 0 || ::fsync(dir) != 0) std::perror("folder fsync");
        ::close(dir);
      }
    }
    std::printf("plain write + fsync of the same size%s, 1 thread: %.2f ms/file\n",
                publish ? " + rename + folder fsync" : "", Seconds(start) / files * 1e3);
  }
  fs::remove_all(folder);
  return 0;
}
