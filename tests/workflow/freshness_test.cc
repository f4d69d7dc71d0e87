// Up-to-date checks (workflow/freshness.h): a completion record round-trips,
// and a changed or missing output, a changed input or a changed option is
// named as the reason; an artifact's provenance names a changed input.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/sha256.h"
#include "io/artifact.h"
#include "support/test_support.h"
#include "workflow/freshness.h"

namespace aeroid {
namespace {
namespace fs = std::filesystem;

TEST(CompletionRecord, RoundTripsAndNamesWhatChanged) {
  const std::string dir = testing::ScratchDir();
  std::ofstream(dir + "/out.h5") << "artifact";
  std::ofstream(dir + "/in.toml") << "input";
  CompletionRecord r;
  r.unit = "kinematic";
  r.outputs = {{dir + "/out.h5", Sha256OfFile(dir + "/out.h5")}};
  r.inputs = {{dir + "/in.toml", Sha256OfFile(dir + "/in.toml")}};
  r.options = {{"tau_s", "", "0.5", "", ""}, {"free", "", "[\"b_ax\", \"b \\\"q\\\"\"]", "", ""}};
  r.failures = {"m7: no alpha channel"};
  WriteCompletionRecord(dir + "/state/kinematic.toml", r);
  const auto back = ReadCompletionRecord(dir + "/state/kinematic.toml");
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->unit, "kinematic");
  ASSERT_EQ(back->outputs.size(), 1u);
  EXPECT_EQ(back->outputs[0].sha256, r.outputs[0].sha256);
  EXPECT_EQ(back->failures, r.failures);

  FileHashes hashes;
  EXPECT_EQ(RecordStaleReason(*back, r.options, &hashes), "");
  std::vector<OptionField> changed = r.options;
  changed[0].value = "0.25";
  EXPECT_EQ(RecordStaleReason(*back, changed, &hashes), "option 'tau_s' changed (0.5 -> 0.25)");
  changed.pop_back();
  changed[0].value = "0.5";
  EXPECT_EQ(RecordStaleReason(*back, changed, &hashes), "option 'free' is gone");

  std::ofstream(dir + "/in.toml") << "input, edited";
  FileHashes fresh;
  EXPECT_EQ(RecordStaleReason(*back, r.options, &fresh), "input " + dir + "/in.toml changed");
  fs::remove(dir + "/out.h5");
  FileHashes fresh2;
  EXPECT_EQ(RecordStaleReason(*back, r.options, &fresh2), "output " + dir + "/out.h5 is missing");

  std::ofstream(dir + "/state/broken.toml") << "unit = [";
  EXPECT_FALSE(ReadCompletionRecord(dir + "/state/broken.toml").has_value());
  EXPECT_FALSE(ReadCompletionRecord(dir + "/state/absent.toml").has_value());
}

TEST(ProvenanceCheck, NamesAChangedOrMissingInputAndAnOtherAircraft) {
  const std::string dir = testing::ScratchDir();
  std::ofstream(dir + "/raw.csv") << "t,q\n0,1\n";
  std::ofstream(dir + "/f16.toml") << "name = 'f16'\n";
  Provenance p{"structure",
               {{dir + "/f16.toml", Sha256OfFile(dir + "/f16.toml"), "aircraft"},
                {dir + "/raw.csv", Sha256OfFile(dir + "/raw.csv"), "maneuver"}},
               {{"tau_s", "double", "0.5", "s", "tau"}}};
  {
    ArtifactWriter w(dir + "/a.h5", "aeroid.test", 1, p);
    w.Commit();
  }
  const ExpectedProvenance expected{"aeroid.test", 1, dir + "/f16.toml"};
  FileHashes h1;
  EXPECT_EQ(ProvenanceStaleReason(dir + "/a.h5", expected, &h1), "");
  FileHashes h2;
  EXPECT_EQ(ProvenanceStaleReason(dir + "/a.h5", {"aeroid.test", 1, dir + "/other.toml"}, &h2),
            "aircraft config changed (" + dir + "/f16.toml -> " + dir + "/other.toml)");
  std::ofstream(dir + "/raw.csv", std::ios::app) << "1,2\n";
  FileHashes h3;
  EXPECT_EQ(ProvenanceStaleReason(dir + "/a.h5", expected, &h3),
            "maneuver input " + dir + "/raw.csv changed");
  fs::remove(dir + "/raw.csv");
  FileHashes h4;
  EXPECT_EQ(ProvenanceStaleReason(dir + "/a.h5", expected, &h4),
            "maneuver input " + dir + "/raw.csv is gone");
  FileHashes h5;
  EXPECT_NE(ProvenanceStaleReason(dir + "/a.h5", {"aeroid.model", 2, ""}, &h5).find("unreadable"),
            std::string::npos);
}

}  // namespace
}  // namespace aeroid
