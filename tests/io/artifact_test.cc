// ArtifactWriter / ArtifactReader: typed round trips, byte-identical output,
// atomic replacement, provenance, and the messages a reader gives when the
// file is not what it expects.
#include "io/artifact.h"

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/parallel.h"
#include "core/version.h"
#include "io/artifact_atomic.h"
#include "io/hdf5_support.h"
#include "support/test_support.h"

namespace aeroid {
namespace {
namespace fs = std::filesystem;

Provenance TestProvenance() {
  Provenance p;
  p.stage = "calibration";
  p.inputs = {{"in/a.h5", std::string(64, 'a'), "maneuver"}, {"map.toml", "b1", "channel_map"}};
  p.options = {{"tau", "double", "0.05", "s", "time constant"},
               {"mode", "string", "\"fast = yes\"", "", "mode"},
               {"num_threads", "int", "0", "", "threads"}};
  return p;
}

// Writes an artifact using every kind of object; `scale` changes the numbers.
void WriteEverything(const std::string& path, double scale,
                     ArtifactStorage storage = ArtifactStorage::kOnDisk) {
  ArtifactWriter w(path, "aeroid.test", 2, TestProvenance(), storage);
  Eigen::VectorXd v(4);
  v << 1.0, -2.5, 1e-300, scale;
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, scale;
  w.WriteVector("/estimates/values", v, "1");
  w.WriteMatrix("/estimates/covariance", m, "rad^2");
  w.WriteIntVector("/counts", {3, -1, 7}, "1");
  w.WriteString("/note", "drag polar, \xce\xb1 in rad");
  w.WriteStrings("/names", {"CL", "", "Cm_alpha_long_name"});
  w.WriteVector("/empty", Eigen::VectorXd(0), "m");
  Eigen::VectorXd series = Eigen::VectorXd::LinSpaced(20000, 0.0, scale);
  w.WriteVector("/series/long", series, "m/s", DatasetOptions::Compressed(1024, 6));
  w.CreateGroup("/empty_group");
  w.SetAttribute("/", "converged", 1);
  w.SetAttribute("/estimates", "cost", 0.125 * scale);
  w.SetAttribute("/estimates", "solver", "levenberg-marquardt");
  w.SetAttribute("/estimates", "empty_text", std::string());
  w.SetAttribute("/estimates/values", "bounds", std::vector<double>{-1.0, 1.0});
  w.SetAttribute("/estimates/values", "no_bounds", std::vector<double>{});
  w.Commit();
}

TEST(Artifact, RoundTripsEveryDatasetAndAttributeType) {
  const std::string path = testing::ScratchDir() + "/all.h5";
  WriteEverything(path, 9.0);
  ArtifactReader r(path, "aeroid.test", 2);
  EXPECT_EQ(r.schema_version(), 2);
  EXPECT_EQ(r.aeroid_version(), kAeroidVersion);
  Eigen::VectorXd v = r.ReadVector("/estimates/values", "1");
  ASSERT_EQ(v.size(), 4);
  EXPECT_EQ(v(2), 1e-300);
  EXPECT_EQ(v(3), 9.0);
  Eigen::MatrixXd m = r.ReadMatrix("/estimates/covariance", "rad^2");
  ASSERT_EQ(m.rows(), 2);
  ASSERT_EQ(m.cols(), 3);
  EXPECT_EQ(m(0, 2), 3.0);
  EXPECT_EQ(m(1, 0), 4.0);
  EXPECT_EQ(m(1, 2), 9.0);
  EXPECT_EQ(r.ReadIntVector("/counts", "1"), (std::vector<int>{3, -1, 7}));
  EXPECT_EQ(r.ReadString("/note"), "drag polar, \xce\xb1 in rad");
  EXPECT_EQ(r.ReadStrings("/names"), (std::vector<std::string>{"CL", "", "Cm_alpha_long_name"}));
  EXPECT_EQ(r.ReadVector("/empty", "m").size(), 0);
  Eigen::VectorXd series = r.ReadVector("/series/long", "m/s");
  ASSERT_EQ(series.size(), 20000);
  EXPECT_EQ(series(19999), 9.0);
  EXPECT_EQ(series(5000), Eigen::VectorXd::LinSpaced(20000, 0.0, 9.0)(5000));
  EXPECT_TRUE(r.IsGroup("/empty_group"));
  EXPECT_TRUE(r.ListChildren("/empty_group").empty());
  EXPECT_EQ(r.ReadIntAttribute("/", "converged"), 1);
  EXPECT_EQ(r.ReadDoubleAttribute("/estimates", "cost"), 0.125 * 9.0);
  EXPECT_EQ(r.ReadStringAttribute("/estimates", "solver"), "levenberg-marquardt");
  EXPECT_EQ(r.ReadStringAttribute("/estimates", "empty_text"), "");
  EXPECT_EQ(r.ReadDoubleArrayAttribute("/estimates/values", "bounds"),
            (std::vector<double>{-1.0, 1.0}));
  EXPECT_TRUE(r.ReadDoubleArrayAttribute("/estimates/values", "no_bounds").empty());
  EXPECT_EQ(r.ReadUnit("/estimates/covariance"), "rad^2");
  EXPECT_EQ(r.ReadUnit("/names"), "1");
  EXPECT_EQ(r.ListChildren("/"),
            (std::vector<std::string>{"counts", "empty", "empty_group", "estimates", "names",
                                      "note", "provenance", "series"}));
  EXPECT_FALSE(r.Has("/estimates/nothing"));
  EXPECT_FALSE(r.Has("/nothing/deeper"));
  EXPECT_TRUE(r.IsDataset("/note"));
}

TEST(Artifact, AcceptsAnEquivalentSpellingOfTheExpectedUnit) {
  const std::string path = testing::ScratchDir() + "/u.h5";
  ArtifactWriter w(path, "aeroid.test", 1, {});
  w.WriteVector("/a", Eigen::Vector3d(0, 0, -9.8), "m/s^2");
  w.Commit();
  ArtifactReader r(path, "aeroid.test", 1);
  EXPECT_EQ(r.ReadVector("/a", "m/s2")(2), -9.8);
}

TEST(Artifact, KeepsProvenanceWithInputsAndOptionsInOrder) {
  const std::string path = testing::ScratchDir() + "/p.h5";
  WriteEverything(path, 1.0);
  ArtifactReader r(path, "aeroid.test", 2);
  const Provenance p = r.ReadProvenance();
  const Provenance want = TestProvenance();
  EXPECT_EQ(p.stage, "calibration");
  ASSERT_EQ(p.inputs.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(p.inputs[i].path, want.inputs[i].path);
    EXPECT_EQ(p.inputs[i].sha256, want.inputs[i].sha256);
    EXPECT_EQ(p.inputs[i].role, want.inputs[i].role);
  }
  ASSERT_EQ(p.options.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(p.options[i].name, want.options[i].name);
    EXPECT_EQ(p.options[i].value, want.options[i].value);
  }
  EXPECT_EQ(r.ReadStringAttribute("/provenance", "tool_version"), kAeroidVersion);
  EXPECT_EQ(r.ReadStringAttribute("/provenance", "options_text"),
            "tau = 0.05\nmode = \"fast = yes\"\nnum_threads = 0\n");
  EXPECT_EQ(r.ReadStringAttribute("/provenance/options", "tau"), "0.05");
}

TEST(Artifact, WritesByteIdenticalFilesForIdenticalInputEvenFromAnotherProcess) {
  const std::string dir = testing::ScratchDir();
  WriteEverything(dir + "/a.h5", 3.0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::vector<double> noise(100000, 1.234);  // a different heap history
    WriteEverything(dir + "/b.h5", 3.0 + 0.0 * noise[7]);
    _exit(0);
  }
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  WriteEverything(dir + "/c.h5", 3.0);
  WriteEverything(dir + "/d.h5", 4.0);
  const std::string a = testing::ReadFileOrEmpty(dir + "/a.h5");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == testing::ReadFileOrEmpty(dir + "/b.h5")) << "child process wrote other bytes";
  EXPECT_TRUE(a == testing::ReadFileOrEmpty(dir + "/c.h5")) << "second write gave other bytes";
  EXPECT_FALSE(a == testing::ReadFileOrEmpty(dir + "/d.h5")) << "different input, same bytes";
}

TEST(Artifact, ChecksumsMetadataAsHdf5Does) {
  // Bob Jenkins' published lookup3 values, and the superblock checksum HDF5
  // wrote into a closed file (the writer recomputes it in the file image).
  EXPECT_EQ(hdf5::MetadataChecksum(nullptr, 0), 0xdeadbeefu);
  const std::string text = "Four score and seven years ago";
  EXPECT_EQ(hdf5::MetadataChecksum(reinterpret_cast<const unsigned char*>(text.data()),
                                   text.size()),
            0x17770551u);
  const unsigned char superblock[44] = {
      0x89, 0x48, 0x44, 0x46, 0x0d, 0x0a, 0x1a, 0x0a, 0x02, 0x08, 0x08, 0x00, 0x00, 0x00, 0x00,
      0x00, 0x00, 0x00, 0x00, 0x00, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x62, 0x41,
      0x03, 0x00, 0x00, 0x00, 0x00, 0x00, 0x30, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
  EXPECT_EQ(hdf5::MetadataChecksum(superblock, sizeof superblock), 0xcdc7c90au);
}

TEST(Artifact, WritesNothingToDiskBeforeCommitAndTheSameBytesWhicheverGrowthStep) {
  const std::string dir = testing::ScratchDir();
  {
    ArtifactWriter w(dir + "/a.h5", "aeroid.test", 1, {});
    w.WriteVector("/x", Eigen::VectorXd::Ones(10), "1");
    EXPECT_FALSE(fs::exists(w.temp_path()));  // HDF5 never writes to disk itself
  }
  WriteEverything(dir + "/disk.h5", 3.0, ArtifactStorage::kOnDisk);
  WriteEverything(dir + "/memory.h5", 3.0, ArtifactStorage::kInMemory);
  const std::string disk = testing::ReadFileOrEmpty(dir + "/disk.h5");
  ASSERT_GT(disk.size(), 1000u);
  EXPECT_TRUE(disk == testing::ReadFileOrEmpty(dir + "/memory.h5"));
}

TEST(Artifact, WriterDestroyedWithoutCommitRemovesItsTempFileAndKeepsTheOldArtifact) {
  const std::string dir = testing::ScratchDir();
  const std::string path = dir + "/keep.h5";
  WriteEverything(path, 1.0);
  const std::string before = testing::ReadFileOrEmpty(path);
  std::string temp;
  {
    ArtifactWriter w(path, "aeroid.test", 2, TestProvenance());
    w.WriteVector("/x", Eigen::VectorXd::Ones(10), "1");
    temp = w.temp_path();
    EXPECT_EQ(fs::path(temp).parent_path(), fs::path(path).parent_path());
    EXPECT_TRUE(IsTemporaryArtifactName(fs::path(temp).filename().string())) << temp;
  }
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_TRUE(before == testing::ReadFileOrEmpty(path));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(Artifact, GivesEveryWriterItsOwnTemporaryName) {
  const std::string path = testing::ScratchDir() + "/same.h5";
  ArtifactWriter a(path, "aeroid.test", 1, {});
  ArtifactWriter b(path, "aeroid.test", 1, {});
  EXPECT_NE(a.temp_path(), b.temp_path());
  EXPECT_FALSE(IsTemporaryArtifactName("same.h5"));
  EXPECT_FALSE(IsTemporaryArtifactName(".same.h5.tmp.12"));
}

// The hand-written matcher against the pattern it replaced (a std::regex,
// the independent reference), on names either side of every rule.
TEST(Artifact, TellsTemporaryNamesApartExactlyAsTheirPatternDoes) {
  const std::regex pattern(R"(\..+\.tmp\.[0-9]+\.[0-9]+)");
  const std::vector<std::string> names = {
      ".a.h5.tmp.12.0", ".model.h5.tmp.999999.17", ".x.tmp.1.2", ".a.b.c.tmp.3.4",
      ".a.tmp.1.2.tmp.3.4", "..tmp.1.2", ".tmp.1.2", "a.h5.tmp.1.2", ".a.h5.tmp.1.",
      ".a.h5.tmp..2", ".a.h5.tmp.1x.2", ".a.h5.tmp.1.2x", ".a.h5.tmp.12", ".a.h5.tmpx.1.2",
      ".a.h5.TMP.1.2", "", ".", "..", ".a", ".a.h5", "same.h5", ".same.h5.tmp.12",
      ". .tmp.0.0", ".a.h5.tmp.123456789012345678901234.5"};
  for (const std::string& n : names)
    EXPECT_EQ(IsTemporaryArtifactName(n), std::regex_match(n, pattern)) << '"' << n << '"';
  const std::string written = fs::path(TemporaryPathFor("/tmp/out/model.h5")).filename().string();
  EXPECT_TRUE(IsTemporaryArtifactName(written)) << written;
  EXPECT_TRUE(std::regex_match(written, pattern)) << written;
}

TEST(Artifact, RefusesTextWithANulCharacterAndThenRefusesToCommit) {
  const std::string path = testing::ScratchDir() + "/nul.h5";
  ArtifactWriter w(path, "aeroid.test", 1, {});
  try {
    w.WriteString("/bad", std::string("a\0b", 3));
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nul.h5:/bad"), std::string::npos) << e.what();
  }
  EXPECT_DEATH(w.Commit(), "after a failed write");
}

TEST(Artifact, RefusesToCreateAFileInAFolderThatDoesNotExist) {
  const std::string path = testing::ScratchDir() + "/no/such/folder/x.h5";
  try {
    ArtifactWriter w(path, "aeroid.test", 1, {});
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
}

TEST(Artifact, WritesFromManyThreadsGiveTheSameFilesAsOneThread) {
  const std::string dir = testing::ScratchDir();
  const int n = 12;
  auto write = [&](const std::string& sub, int threads) {
    fs::create_directories(dir + "/" + sub);
    ParallelFor(n, threads, [&](int k) {
      WriteEverything(dir + "/" + sub + "/" + std::to_string(k) + ".h5", 1.0 + k);
    });
  };
  write("serial", 1);
  write("parallel", 4);
  for (int k = 0; k < n; ++k) {
    const std::string name = "/" + std::to_string(k) + ".h5";
    EXPECT_TRUE(testing::ReadFileOrEmpty(dir + "/serial" + name) ==
                testing::ReadFileOrEmpty(dir + "/parallel" + name))
        << name;
  }
  std::vector<double> cost(n);
  ParallelFor(n, 4, [&](int k) {
    ArtifactReader r(dir + "/parallel/" + std::to_string(k) + ".h5", "aeroid.test", 2);
    cost[k] = r.ReadDoubleAttribute("/estimates", "cost");
  });
  for (int k = 0; k < n; ++k) EXPECT_EQ(cost[k], 0.125 * (1.0 + k));
}

TEST(PublishBatch, PublishesEveryArtifactOnlyWhenTheBatchIsPublished) {
  const std::string dir = testing::ScratchDir();
  const int n = 8;
  for (int k = 0; k < n; ++k) WriteEverything(dir + "/" + std::to_string(k) + ".h5", 1.0);
  const std::string old_bytes = testing::ReadFileOrEmpty(dir + "/0.h5");
  PublishBatch batch;
  ParallelFor(n, 4, [&](int k) {
    ArtifactWriter w(dir + "/" + std::to_string(k) + ".h5", "aeroid.test", 2, TestProvenance());
    w.WriteVector("/x", Eigen::VectorXd::Constant(3, k), "1");
    w.Commit(&batch);
  });
  EXPECT_EQ(batch.size(), static_cast<size_t>(n));
  EXPECT_TRUE(old_bytes == testing::ReadFileOrEmpty(dir + "/0.h5")) << "published too early";
  EXPECT_TRUE(batch.PublishAll().empty());
  EXPECT_EQ(batch.size(), 0u);
  for (int k = 0; k < n; ++k) {
    ArtifactReader r(dir + "/" + std::to_string(k) + ".h5", "aeroid.test", 2);
    EXPECT_EQ(r.ReadVector("/x", "1")[2], k);
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), n)
      << "temporary files left behind";
}

TEST(PublishBatch, RemovesItsTemporariesAndKeepsTheOldArtifactsWhenNeverPublished) {
  const std::string dir = testing::ScratchDir();
  WriteEverything(dir + "/keep.h5", 1.0);
  const std::string before = testing::ReadFileOrEmpty(dir + "/keep.h5");
  {
    PublishBatch batch;
    ArtifactWriter w(dir + "/keep.h5", "aeroid.test", 2, TestProvenance());
    w.Commit(&batch);
    ArtifactWriter v(dir + "/new.h5", "aeroid.test", 2, TestProvenance());
    v.Commit(&batch);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 3);
  }
  EXPECT_TRUE(before == testing::ReadFileOrEmpty(dir + "/keep.h5"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(PublishBatch, NamesTheArtifactThatCannotBePublishedAndPublishesTheOthers) {
  const std::string dir = testing::ScratchDir();
  fs::create_directories(dir + "/taken.h5/inside");  // a non-empty folder: rename fails
  PublishBatch batch;
  for (const char* name : {"/a.h5", "/taken.h5", "/b.h5"}) {
    ArtifactWriter w(dir + name, "aeroid.test", 2, TestProvenance());
    w.Commit(&batch);
  }
  const auto failures = batch.PublishAll();
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_EQ(failures[0].path, dir + "/taken.h5");
  EXPECT_NE(failures[0].reason.find("cannot rename"), std::string::npos) << failures[0].reason;
  EXPECT_NO_THROW(ArtifactReader(dir + "/a.h5", "aeroid.test", 2));
  EXPECT_NO_THROW(ArtifactReader(dir + "/b.h5", "aeroid.test", 2));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_FALSE(IsTemporaryArtifactName(e.path().filename().string())) << e.path();
}

}  // namespace
}  // namespace aeroid
