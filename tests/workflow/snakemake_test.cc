// workflows/Snakefile, run locally with `snakemake --cores 2` on the small
// demo workflow, makes the same artifacts, byte for byte, as `aeroid run`
// (separate processes per unit, per-maneuver ingest jobs, two threads per
// stage job against the default here). Skips when snakemake is not on the
// PATH (tools/setup-debian.sh installs Debian's).
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "support/test_support.h"
#include "workflow/workflow_test_support.h"

namespace aeroid {
namespace {
namespace fs = std::filesystem;

TEST(Snakefile, MakesTheSameArtifactsAsAeroidRunByteForByte) {
  std::string why;
  if (!testing::SmallWorkflowAvailable(&why)) GTEST_SKIP() << why;
  if (std::system("snakemake --version > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "snakemake is not installed (tools/setup-debian.sh installs it)";
  const std::string dir = testing::ScratchDir();
  const std::string workflow = testing::MakeSmallWorkflow(dir);
  RunSummary s;
  testing::RunSmallWorkflow(workflow, {}, &s);
  ASSERT_EQ(s.termination, RunTermination::kDone) << s.BriefReport();
  const auto by_aeroid_run = testing::OutputBytes(dir);
  fs::remove_all(dir + "/out");

  const std::string command = "snakemake -s '" + testing::SourcePath("workflows/Snakefile") +
                              "' --cores 2 --quiet --directory '" + dir +
                              "' --config workflow='" + workflow + "' aeroid='" AEROID_BINARY
                              "' > '" + dir + "/snakemake.log' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0)
      << command << "\n" << testing::ReadFileOrEmpty(dir + "/snakemake.log");
  const auto by_snakemake = testing::OutputBytes(dir);
  ASSERT_EQ(by_snakemake.size(), by_aeroid_run.size());
  for (const auto& [name, bytes] : by_aeroid_run) {
    ASSERT_TRUE(by_snakemake.count(name)) << name << " not made by snakemake";
    EXPECT_TRUE(by_snakemake.at(name) == bytes) << name << " differs";
  }
  // Nothing is out of date afterwards, for aeroid run either.
  testing::RunSmallWorkflow(workflow, {}, &s);
  EXPECT_EQ(s.Count(UnitAction::kRan), 0) << s.BriefReport();
}

}  // namespace
}  // namespace aeroid
