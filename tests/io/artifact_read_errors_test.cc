// What ArtifactReader says when a file is not what the caller expects: each
// message names the file (and object path) and what is wrong.
#include <fstream>
#include <functional>

#include <gtest/gtest.h>

#include "core/error.h"
#include "io/artifact.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

// The InputError message of `f`, or "" (and a test failure) if it does not throw one.
std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

std::string WriteSmall(const std::string& dir, const std::string& schema, int version) {
  const std::string path = dir + "/small.h5";
  ArtifactWriter w(path, schema, version, {});
  w.WriteVector("/angles", Eigen::Vector2d(0.1, 0.2), "rad");
  w.WriteMatrix("/m", Eigen::Matrix2d::Identity(), "1");
  w.WriteStrings("/names", {"a"});
  w.SetAttribute("/", "count", 3);
  w.SetAttribute("/", "label", "x");
  w.Commit();
  return path;
}

::testing::AssertionResult Contains(const std::string& message, const std::string& text) {
  if (message.find(text) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "message \"" << message << "\" lacks \"" << text << "\"";
}

TEST(ArtifactReader, SaysWhenTheFileDoesNotExist) {
  const std::string path = testing::ScratchDir() + "/absent.h5";
  EXPECT_TRUE(Contains(ErrorOf([&] { ArtifactReader r(path, "aeroid.maneuver", 1); }),
                       path + ": no such file"));
}

TEST(ArtifactReader, SaysWhenTheFileIsNotHdf5) {
  const std::string path = testing::ScratchDir() + "/text.h5";
  std::ofstream(path) << "time,alpha\n0,1\n";
  EXPECT_TRUE(Contains(ErrorOf([&] { ArtifactReader r(path, "aeroid.maneuver", 1); }),
                       path + ": not an HDF5 file"));
}

TEST(ArtifactReader, RefusesATruncatedFileWithAMessage) {
  const std::string dir = testing::ScratchDir();
  const std::string path = WriteSmall(dir, "aeroid.test", 1);
  const std::string bytes = testing::ReadFileOrEmpty(path);
  for (size_t keep : {size_t{100}, bytes.size() / 2}) {
    const std::string cut = dir + "/cut" + std::to_string(keep) + ".h5";
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, keep);
    const std::string e = ErrorOf([&] {
      ArtifactReader r(cut, "aeroid.test", 1);
      r.ReadVector("/angles", "rad");
      r.ReadMatrix("/m", "1");
    });
    EXPECT_TRUE(Contains(e, cut + ": cannot open the HDF5 file (truncated file"))
        << "kept " << keep << " bytes";
  }
}

TEST(ArtifactReader, NamesBothSchemasWhenGivenAnotherKindOfArtifact) {
  const std::string path = WriteSmall(testing::ScratchDir(), "aeroid.calibration", 1);
  EXPECT_TRUE(Contains(ErrorOf([&] { ArtifactReader r(path, "aeroid.maneuver", 1); }),
                       "file is an \"aeroid.calibration\" artifact but an \"aeroid.maneuver\" was "
                       "expected"));
}

TEST(ArtifactReader, AsksForAnUpgradeWhenTheFileIsNewer) {
  const std::string path = WriteSmall(testing::ScratchDir(), "aeroid.maneuver", 3);
  const std::string e = ErrorOf([&] { ArtifactReader r(path, "aeroid.maneuver", 1); });
  EXPECT_TRUE(Contains(e, "schema_version 3 is newer than this aeroid reads (1)"));
  EXPECT_TRUE(Contains(e, "Upgrade aeroid"));
}

TEST(ArtifactReader, ReadsOlderVersionsOnlyWithinTheRangeItSupports) {
  const std::string path = WriteSmall(testing::ScratchDir(), "aeroid.maneuver", 1);
  EXPECT_TRUE(Contains(ErrorOf([&] { ArtifactReader r(path, "aeroid.maneuver", 3, 2); }),
                       "schema_version 1 is older than this aeroid reads (2..3)"));
  ArtifactReader r(path, "aeroid.maneuver", 3, 1);
  EXPECT_EQ(r.schema_version(), 1);
}

TEST(ArtifactReader, NamesTheMissingDataset) {
  const std::string path = WriteSmall(testing::ScratchDir(), "aeroid.test", 1);
  ArtifactReader r(path, "aeroid.test", 1);
  EXPECT_TRUE(Contains(ErrorOf([&] { r.ReadVector("/channels/alpha", "rad"); }),
                       path + ":/channels/alpha: missing dataset /channels/alpha"));
}

TEST(ArtifactReader, NamesStoredAndExpectedUnitWhenTheyDiffer) {
  const std::string path = WriteSmall(testing::ScratchDir(), "aeroid.test", 1);
  ArtifactReader r(path, "aeroid.test", 1);
  EXPECT_TRUE(Contains(ErrorOf([&] { r.ReadVector("/angles", "rad/s"); }),
                       path + ":/angles: dataset /angles has unit \"rad\" but \"rad/s\" expected"));
}

TEST(ArtifactReader, RefusesTheWrongShapeOrType) {
  const std::string path = WriteSmall(testing::ScratchDir(), "aeroid.test", 1);
  ArtifactReader r(path, "aeroid.test", 1);
  EXPECT_TRUE(Contains(ErrorOf([&] { r.ReadVector("/m", "1"); }),
                       "dataset /m has shape 2x2 but rank 1 was expected"));
  EXPECT_TRUE(Contains(ErrorOf([&] { r.ReadMatrix("/angles", "rad"); }),
                       "dataset /angles has shape 2 but rank 2 was expected"));
  EXPECT_TRUE(Contains(ErrorOf([&] { r.ReadIntVector("/angles", "rad"); }),
                       "holds floating-point numbers but integers were expected"));
  EXPECT_TRUE(Contains(ErrorOf([&] { r.ReadStrings("/angles"); }),
                       "holds floating-point numbers but text were expected"));
  EXPECT_TRUE(Contains(ErrorOf([&] { r.ReadIntAttribute("/", "label"); }),
                       "attribute 'label' of / holds text but integers were expected"));
  EXPECT_TRUE(Contains(ErrorOf([&] { r.ReadStringAttribute("/", "count"); }),
                       "attribute 'count' of / holds integers but text were expected"));
  EXPECT_TRUE(Contains(ErrorOf([&] { r.ReadStringAttribute("/", "missing"); }),
                       path + ":/: missing attribute 'missing' of /"));
  EXPECT_TRUE(Contains(ErrorOf([&] { r.ListChildren("/angles"); }), "/angles is not a group"));
  EXPECT_EQ(r.ReadDoubleAttribute("/", "count"), 3.0);  // integers read as numbers
}

}  // namespace
}  // namespace aeroid
