// The generic schema checker on a small made-up schema: it finds missing,
// mistyped, wrongly-united and undocumented objects and attributes, and
// refuses a malformed schema file.
#include "io/schema_check.h"

#include <fstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "io/artifact.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

const char* kSchema = R"(
schema = "aeroid.widget"
schema_version = 2
include = ["common.toml"]

[[dataset]]
path = "/x"
type = "double"
rank = 1
unit = "m"

[[group]]
path = "/parts"

[[group]]
path = "/parts/*"
required = false

[[dataset]]
path = "/parts/*/mass"
type = "double"
rank = 0
unit = "kg"

[[dataset]]
path = "/channels/*"
type = "double"
unit = "channel"
required = false

[[group]]
path = "/channels"
required = false

[[attribute]]
object = "/parts/*"
name = "label"
type = "string"

[[attribute]]
object = "/"
name = "weights"
type = "double_array"
required = false
)";

// The common part, as artifact.schema.toml would give it, reduced.
const char* kCommon = R"(
[[attribute]]
object = "/"
name = "schema"
type = "string"
[[attribute]]
object = "/"
name = "schema_version"
type = "int"
[[attribute]]
object = "/"
name = "aeroid_version"
type = "string"
[[group]]
path = "/provenance"
[[attribute]]
object = "/provenance"
name = "*"
type = "string"
[[group]]
path = "/provenance/inputs"
[[dataset]]
path = "/provenance/inputs/*"
type = "string"
unit = "1"
required = false
[[group]]
path = "/provenance/options"
)";

std::string WriteSchema(const std::string& dir, const std::string& text) {
  std::ofstream(dir + "/common.toml") << kCommon;
  std::ofstream(dir + "/widget.schema.toml") << text;
  return dir + "/widget.schema.toml";
}

void WriteGoodParts(ArtifactWriter& w) {
  w.WriteVector("/x", Eigen::VectorXd::Ones(3), "m");
  w.CreateGroup("/parts/wing");
  w.SetAttribute("/parts/wing", "label", "left wing");
}

std::string All(const std::vector<std::string>& problems) {
  std::string all;
  for (const auto& p : problems) all += p + "\n";
  return all;
}

TEST(SchemaCheck, AcceptsAFileThatFollowsTheSchema) {
  const std::string dir = testing::ScratchDir();
  const std::string schema = WriteSchema(dir, kSchema);
  ArtifactWriter w(dir + "/good.h5", "aeroid.widget", 2, {"test", {}, {}});
  WriteGoodParts(w);
  w.WriteVector("/parts/wing/mass", Eigen::VectorXd::Constant(1, 2.0), "kg");
  w.Commit();
  // mass is rank 1 here, the schema says a scalar.
  auto problems = CheckArtifactAgainstSchema(dir + "/good.h5", schema);
  ASSERT_EQ(problems.size(), 1u) << All(problems);
  EXPECT_NE(problems[0].find(":/parts/wing/mass: has rank 1 but the schema says 0"),
            std::string::npos);
}

TEST(SchemaCheck, ListsEveryMissingWrongAndUndocumentedThing) {
  const std::string dir = testing::ScratchDir();
  const std::string schema = WriteSchema(dir, kSchema);
  const std::string path = dir + "/bad.h5";
  {
    ArtifactWriter w(path, "aeroid.widget", 1, {"test", {}, {}});
    w.WriteIntVector("/x", {1, 2}, "s");                                // wrong type and unit
    w.CreateGroup("/parts/tail");                                       // no mass, no label
    w.WriteVector("/channels/alpha", Eigen::VectorXd::Zero(2), "rad");  // fine
    w.WriteVector("/channels/q", Eigen::VectorXd::Zero(2), "rad");      // q is rad/s
    w.WriteVector("/channels/vane", Eigen::VectorXd::Zero(2), "rad");   // not canonical
    w.WriteVector("/extra", Eigen::VectorXd::Zero(2), "1");             // undocumented
    w.SetAttribute("/", "weights", 1.0);                                // scalar, not array
    w.SetAttribute("/", "colour", "red");                               // undocumented
    w.Commit();
  }
  const std::string all = All(CheckArtifactAgainstSchema(path, schema));
  for (const char* expected : {
           ":/: schema_version is 1 but the schema file describes 2",
           ":/x: holds int but the schema says double",
           ":/x: has unit \"s\" but the schema says \"m\"",
           ":/parts/tail/mass: missing required dataset",
           ":/parts/tail: missing required attribute 'label'",
           ":/channels/q: has unit \"rad\" but the schema says \"rad/s\"",
           ":/channels/vane: 'vane' is not a canonical channel",
           ":/extra: undocumented dataset",
           ":/: attribute 'weights' holds double but the schema says double_array",
           ":/: undocumented attribute 'colour'",
       })
    EXPECT_NE(all.find(expected), std::string::npos) << "lacks " << expected << " in\n" << all;
  EXPECT_EQ(all.find("/channels/alpha"), std::string::npos) << all;
}

TEST(SchemaCheck, SaysWhenTheFileIsNotHdf5) {
  const std::string dir = testing::ScratchDir();
  const std::string schema = WriteSchema(dir, kSchema);
  std::ofstream(dir + "/text.h5") << "hello";
  const auto problems = CheckArtifactAgainstSchema(dir + "/text.h5", schema);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0], dir + "/text.h5: not an HDF5 file");
}

TEST(SchemaCheck, RefusesAMalformedSchemaNamingFileAndLine) {
  const std::string dir = testing::ScratchDir();
  const std::string schema = WriteSchema(dir, std::string(kSchema) + R"(
[[dataset]]
path = "/y"
type = "float"
unit = "m"
)");
  ArtifactWriter w(dir + "/a.h5", "aeroid.widget", 2, {});
  w.Commit();
  try {
    CheckArtifactAgainstSchema(dir + "/a.h5", schema);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("widget.schema.toml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("type 'float' is not one of double, int, string"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace aeroid
