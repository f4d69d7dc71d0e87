// The stages under faults a new user meets: a full disk, a killed run's
// leftovers, an output path that cannot be written (found before the work,
// and a write that fails after it, which must not lose the result), and the
// progress the estimate stage shows while it works.
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/progress.h"
#include "estimation/aero_test_case.h"
#include "estimation/kinematic_test_case.h"
#include "io/artifact.h"
#include "io/artifact_atomic.h"
#include "stages/estimate.h"
#include "stages/ingest.h"
#include "stages/kinematic.h"
#include "support/test_support.h"

namespace aeroid {
namespace {
namespace fs = std::filesystem;

const char* kMap = R"(aircraft = "Testjet"
include = ["*.csv"]
required = ["alpha", "q"]
[time]
column = "time"
unit = "s"
[[channel]]
name = "alpha"
column = "alpha_deg"
unit = "deg"
[[channel]]
name = "q"
column = "q_dps"
unit = "deg/s"
)";

// An archive of `files` 20 Hz CSV files of 400 samples; returns the options.
IngestOptions MakeArchive(const std::string& root, const std::string& out, int files) {
  fs::create_directories(root + "/raw");
  std::ofstream(root + "/map.toml") << kMap;
  for (int k = 1; k <= files; ++k) {
    std::ofstream f(root + "/raw/m" + std::to_string(100 + k) + ".csv");
    f << "time,alpha_deg,q_dps\n";
    for (int i = 0; i < 400; ++i)
      f << 0.05 * i << "," << 2.0 + std::sin(0.05 * i) << "," << std::cos(0.05 * i) << "\n";
  }
  IngestOptions o;
  o.inputs = {root + "/raw"};
  o.channel_map = root + "/map.toml";
  o.output = out;
  o.num_threads = 2;
  return o;
}

std::vector<std::string> Names(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

// Runs `body` in a child process that ends through exit() (so HDF5's exit
// handlers run, where a leaked file once crashed it); returns its wait status.
int RunInChild(const std::function<int()>& body) {
  std::fflush(nullptr);
  const pid_t child = fork();
  if (child == 0) std::exit(body());
  int status = 0;
  waitpid(child, &status, 0);
  return status;
}

// A small tmpfs mounted for the test (root only); unmounted at the end.
struct Tmpfs {
  std::string dir;
  bool mounted = false;
  Tmpfs(std::string d, const char* options, unsigned long flags = 0) : dir(std::move(d)) {
    fs::create_directories(dir);
    mounted = ::mount("tmpfs", dir.c_str(), "tmpfs", flags, options) == 0;
  }
  ~Tmpfs() {
    if (mounted) ::umount2(dir.c_str(), MNT_DETACH);
  }
};

// The checks of an ingest onto a full disk, in the child: every file failed
// with a message naming its artifact, nothing under a final name, no
// temporaries. Returns 0 when all hold, else which failed.
int IngestOntoAFullDisk(IngestOptions o) {
  SetProgressSink({});
  o.num_threads = 1;  // no TBB pool in a forked child
  const IngestSummary s = RunIngest(o);
  if (s.outcome.succeeded != 0 || s.outcome.failures.size() != 6) return 10;
  for (const ItemFailure& f : s.outcome.failures) {
    if (f.reason.find(o.output + "/m1") == std::string::npos) return 11;
    if (f.reason.find("Check free disk space") == std::string::npos) return 12;
  }
  for (const std::string& name : Names(o.output))
    if (name.size() > 0) return 13;  // neither artifacts nor temporaries
  return 0;
}

TEST(IngestFaults, FailsEachFileCleanlyWhenWritesFailAsOnAFullDisk) {
  const std::string root = testing::ScratchDir();
  const IngestOptions o = MakeArchive(root, root + "/out", 6);
  fs::create_directories(o.output);
  // Files may not grow beyond 4 KB in the child: every artifact write fails
  // (EFBIG) the way it does on a full disk (ENOSPC).
  const int status = RunInChild([&] {
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    return IngestOntoAFullDisk(o);
  });
  ASSERT_TRUE(WIFEXITED(status)) << "the child died of signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0) << "check " << WEXITSTATUS(status) << " failed";
}

TEST(IngestFaults, FailsEachFileCleanlyOnAFullTmpfs) {
  const std::string root = testing::ScratchDir();
  Tmpfs full(root + "/full", "size=8k");
  if (!full.mounted) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  const IngestOptions o = MakeArchive(root, full.dir + "/out", 6);
  const int status = RunInChild([&] { return IngestOntoAFullDisk(o); });
  ASSERT_TRUE(WIFEXITED(status)) << "the child died of signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0) << "check " << WEXITSTATUS(status) << " failed";
}

TEST(IngestFaults, RemovesTheTemporariesOfKilledWritersAndKeepsThoseOfLiveOnes) {
  const std::string root = testing::ScratchDir();
  const IngestOptions o = MakeArchive(root, root + "/out", 2);
  fs::create_directories(o.output);
  // Two writers killed (kill -9) while writing out their temporary file.
  for (int k = 0; k < 2; ++k) {
    std::fflush(nullptr);
    const pid_t child = fork();
    if (child == 0) {
      std::ofstream(TemporaryPathFor(o.output + "/m101.h5")) << "half an artifact";
      ::kill(::getpid(), SIGKILL);
    }
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
  }
  // A temporary of a live writer (this process) stays.
  const std::string live = TemporaryPathFor(o.output + "/m102.h5");
  std::ofstream(live) << "in progress";
  int stale = 0;
  for (const std::string& n : Names(o.output)) stale += IsTemporaryArtifactName(n);
  ASSERT_EQ(stale, 3);

  SetProgressSink({});
  const IngestSummary s = RunIngest(o);
  EXPECT_TRUE(s.outcome.ok()) << s.BriefReport();
  EXPECT_EQ(s.stale_temporaries_removed, 2);
  EXPECT_NE(s.BriefReport().find("removed 2 temporary file(s)"), std::string::npos)
      << s.BriefReport();
  EXPECT_EQ(Names(o.output), (std::vector<std::string>{fs::path(live).filename(), "m101.h5",
                                                       "m102.h5"}));
}

// Estimate options on the synthetic twin-jet case of tests/estimation.
struct JetCase {
  std::string dir;
  EstimateOptions options;
};

JetCase MakeJetCase() {
  JetCase c;
  c.dir = testing::ScratchDir();
  c.options.structure = c.dir + "/structure.toml";
  std::ofstream(c.options.structure) << testing_aero::kStructureToml;
  c.options.output = c.dir + "/out/model.h5";
  fs::create_directories(c.dir + "/out");
  c.options.taus_s = {0.05, 0.5};
  c.options.initial_states = {"u", "w", "q", "theta"};
  c.options.output_biases = {"alpha"};
  c.options.max_iterations = 3;
  c.options.num_threads = 2;
  return c;
}

std::vector<Maneuver> Jet() {
  return testing_aero::SyntheticArchive(2, 10.0);
}

// Progress lines of the stage run by `fn`.
std::vector<std::string> LinesOf(const std::function<void()>& fn) {
  std::vector<std::string> lines;
  ProgressSink old = SetProgressSink([&](const std::string& l) { lines.push_back(l); });
  try {
    fn();
  } catch (...) {
    SetProgressSink(old);
    throw;
  }
  SetProgressSink(old);
  return lines;
}

// Where an output path cannot be written: inside a regular file (as root a
// chmod'ed folder is still writable), or an existing folder.
std::vector<std::string> UnwritableOutputs(const std::string& dir) {
  std::ofstream(dir + "/a_file") << "x";
  fs::create_directories(dir + "/a_folder");
  return {dir + "/a_file/model.h5", dir + "/a_folder", dir + "/absent/model.h5"};
}

TEST(StageOutputs, EstimateRefusesAnUnwritableOutputBeforeItWorks) {
  JetCase c = MakeJetCase();
  for (const std::string& out : UnwritableOutputs(c.dir)) {
    c.options.output = out;
    std::vector<std::string> lines;
    try {
      lines = LinesOf([&] { RunEstimateOnManeuvers(c.options, testing_aero::Baseline(), Jet()); });
      ADD_FAILURE() << out << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(out), std::string::npos) << e.what();
    }
    EXPECT_TRUE(lines.empty()) << out << ": the stage worked before refusing it";
  }
}

TEST(StageOutputs, KinematicRefusesAnUnwritableOutputBeforeItWorks) {
  const std::string dir = testing::ScratchDir();
  const std::vector<Maneuver> archive = testing_kin::Maneuvers(testing_kin::Config(1), 10.0);
  for (const std::string& out : UnwritableOutputs(dir)) {
    KinematicOptions o;
    o.noise_cycles = 0;
    o.output = out;
    std::vector<std::string> lines;
    try {
      lines = LinesOf([&] { RunKinematicOnManeuvers(o, archive, {}); });
      ADD_FAILURE() << out << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(out), std::string::npos) << e.what();
    }
    EXPECT_TRUE(lines.empty()) << out << ": the stage worked before refusing it";
  }
}

TEST(StageOutputs, EstimateKeepsItsResultInTheSummaryWhenTheArtifactCannotBeWritten) {
  JetCase c = MakeJetCase();
  // The folder turns into a file while the stage works (a disk that fills,
  // a folder removed): the write at the end fails.
  bool sabotaged = false;
  ProgressSink old = SetProgressSink([&](const std::string&) {
    if (sabotaged) return;
    sabotaged = true;
    fs::remove_all(c.dir + "/out");
    std::ofstream(c.dir + "/out") << "not a folder";
  });
  const EstimateSummary s = RunEstimateOnManeuvers(c.options, testing_aero::Baseline(), Jet());
  SetProgressSink(old);
  ASSERT_TRUE(sabotaged);
  EXPECT_EQ(s.maneuvers, 2);
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_FALSE(s.outcome.ok());
  EXPECT_TRUE(s.artifact.empty());
  ASSERT_EQ(s.outcome.output_failures.size(), 1u);
  EXPECT_EQ(s.outcome.output_failures[0].item, c.options.output);
  const std::string report = s.BriefReport();
  EXPECT_NE(report.find("NOT WRITTEN"), std::string::npos) << report;
  EXPECT_NE(report.find("estimates +- Cramer-Rao bounds"), std::string::npos) << report;
  EXPECT_NE(s.outcome.FailureLines().find("not written: " + c.options.output),
            std::string::npos)
      << s.outcome.FailureLines();
}

TEST(StageProgress, EstimateShowsEachTauCaseAndEachIteration) {
  JetCase c = MakeJetCase();
  EstimateSummary s;
  const std::vector<std::string> lines =
      LinesOf([&] { s = RunEstimateOnManeuvers(c.options, testing_aero::Baseline(), Jet()); });
  int cases = 0, iterations = 0;
  for (const std::string& l : lines) {
    cases += l.find("estimate: tau case") == 0;
    iterations += l.find("iteration") != std::string::npos && l.find("cost") != std::string::npos;
  }
  EXPECT_EQ(cases, 2);
  int total = 0;
  for (const auto& k : s.cases) total += k.iterations;
  // One line per accepted iteration (a case that ends on a rejected step
  // counts that step among its iterations).
  EXPECT_GE(iterations, 2);
  EXPECT_LE(iterations, total);
  EXPECT_EQ(lines.front().find("estimate: tau case 1 of 2, tau = 0.05 s"), 0u) << lines.front();
}

}  // namespace
}  // namespace aeroid
