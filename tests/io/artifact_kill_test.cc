// Atomic replacement for real: a child process overwrites an artifact and is
// SIGKILLed at moments spread over the whole write; the final name must
// always hold a complete, valid artifact, the old one or the new one.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include <gtest/gtest.h>

#include "io/artifact.h"
#include "io/artifact_atomic.h"
#include "support/test_support.h"

namespace aeroid {
namespace {
namespace fs = std::filesystem;

constexpr int kDatasets = 16;
constexpr int kRows = 60000;  // 16 x 0.5 MB: a write takes long enough to be hit

// Writes one artifact (published at once, or handed to `batch`).
void WriteGeneration(const std::string& path, int generation, PublishBatch* batch = nullptr) {
  ArtifactWriter w(path, "aeroid.test", 1, {"kill_test", {}, {}});
  w.SetAttribute("/", "generation", generation);
  const Eigen::VectorXd values = Eigen::VectorXd::Constant(kRows, generation);
  for (int d = 0; d < kDatasets; ++d) w.WriteVector("/payload/d" + std::to_string(d), values, "1");
  if (batch)
    w.Commit(batch);
  else
    w.Commit();
}

// Writes generation `generation` of the artifacts a.h5, b.h5, c.h5 in `dir`
// through one PublishBatch.
void WriteBatchedGeneration(const std::string& dir, int generation) {
  PublishBatch batch;
  for (const char* name : {"/a.h5", "/b.h5", "/c.h5"})
    WriteGeneration(dir + name, generation, &batch);
  const auto failures = batch.PublishAll();
  if (!failures.empty()) std::_Exit(3);
}

// Reads the whole artifact; returns its generation after checking every value.
int CheckComplete(const std::string& path) {
  ArtifactReader r(path, "aeroid.test", 1);
  const int generation = r.ReadIntAttribute("/", "generation");
  for (int d = 0; d < kDatasets; ++d) {
    const Eigen::VectorXd v = r.ReadVector("/payload/d" + std::to_string(d), "1");
    EXPECT_EQ(v.size(), kRows);
    EXPECT_TRUE((v.array() == generation).all()) << "dataset d" << d;
  }
  return generation;
}

// Forks a child that writes generation 2 over `path`; kills it after `delay`
// (or lets it finish if delay < 0). Returns the child's run time.
double RunChild(const std::string& path, std::chrono::microseconds delay, bool batched = false) {
  const auto start = std::chrono::steady_clock::now();
  const pid_t child = fork();
  if (child == 0) {
    if (batched)
      WriteBatchedGeneration(path, 2);
    else
      WriteGeneration(path, 2);
    _exit(0);
  }
  EXPECT_GT(child, 0);
  if (delay.count() >= 0) {
    std::this_thread::sleep_for(delay);
    kill(child, SIGKILL);
  }
  int status = 0;
  waitpid(child, &status, 0);
  if (delay.count() < 0) {
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The k-th of `moments` kill times as a fraction of a full write: from the
// start to past the end, with half of them in the last third, where the
// writer, having built the file in memory, writes out and publishes it.
double KillMoment(int k, int moments) {
  const int half = moments / 2;
  if (k < half) return 0.65 * k / half;
  return 0.65 + 0.55 * (k - half) / (moments - half - 1);
}

// Removes temporary leftovers of a killed writer; returns how many there were.
int RemoveLeftovers(const std::string& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (IsTemporaryArtifactName(e.path().filename().string())) {
      fs::remove(e.path());
      ++n;
    }
  return n;
}

TEST(AtomicArtifactWrite, LeavesTheOldOrTheNewArtifactWheneverTheWriterIsKilled) {
  const std::string dir = testing::ScratchDir();
  const std::string path = dir + "/artifact.h5";
  const int moments = 12;
  int old_kept = 0, new_found = 0, killed_mid_write = 0;
  // Up to three sweeps, each timed afresh: on a loaded machine one write's
  // time can be far from the next ones', and a sweep then misses the short
  // window in which the temporary file exists. Every kill is checked.
  for (int sweep = 0; sweep < 3 && killed_mid_write == 0; ++sweep) {
    WriteGeneration(path, 1);
    const double full = RunChild(path, std::chrono::microseconds(-1));
    ASSERT_EQ(CheckComplete(path), 2);
    std::printf("sweep %d: full write by the child: %.1f ms\n", sweep + 1, full * 1e3);
    for (int k = 0; k < moments; ++k) {
      WriteGeneration(path, 1);
      const auto delay =
          std::chrono::microseconds(static_cast<long>(full * 1e6 * KillMoment(k, moments)));
      RunChild(path, delay);
      killed_mid_write += RemoveLeftovers(dir) > 0;
      const int generation = CheckComplete(path);
      ASSERT_TRUE(generation == 1 || generation == 2) << "kill after " << delay.count() << " us";
      (generation == 1 ? old_kept : new_found)++;
    }
  }
  std::printf(
      "kills: %d, old artifact kept: %d, new artifact complete: %d, killed while the "
      "temporary file existed: %d\n",
      old_kept + new_found, old_kept, new_found, killed_mid_write);
  EXPECT_GE(old_kept, 1);
  EXPECT_GE(killed_mid_write, 1) << "no kill landed inside the write; the test proved little";
}

TEST(AtomicArtifactWrite, LeavesEachArtifactOfABatchOldOrNewWheneverTheWriterIsKilled) {
  const std::string dir = testing::ScratchDir();
  WriteBatchedGeneration(dir, 1);
  const double full = RunChild(dir, std::chrono::microseconds(-1), true);
  for (const char* name : {"/a.h5", "/b.h5", "/c.h5"}) ASSERT_EQ(CheckComplete(dir + name), 2);
  std::printf("full batched write of 3 artifacts by the child: %.1f ms\n", full * 1e3);

  const int moments = 12;
  int all_old = 0, all_new = 0, killed_mid_write = 0;
  for (int k = 0; k < moments; ++k) {
    WriteBatchedGeneration(dir, 1);
    const auto delay =
        std::chrono::microseconds(static_cast<long>(full * 1e6 * KillMoment(k, moments)));
    RunChild(dir, delay, true);
    killed_mid_write += RemoveLeftovers(dir) > 0;
    int found[3] = {0, 0, 0};
    for (const char* name : {"/a.h5", "/b.h5", "/c.h5"}) {
      const int generation = CheckComplete(dir + name);
      ASSERT_TRUE(generation == 1 || generation == 2)
          << name << ", kill after " << delay.count() << " us";
      found[generation]++;
    }
    all_old += found[1] == 3;
    all_new += found[2] == 3;
  }
  std::printf(
      "kills: %d, all three old: %d, all three new: %d, killed while temporaries "
      "existed: %d\n",
      moments, all_old, all_new, killed_mid_write);
  EXPECT_GE(all_old, 1);
  EXPECT_GE(killed_mid_write, 1) << "no kill landed inside the write; the test proved little";
}

}  // namespace
}  // namespace aeroid
