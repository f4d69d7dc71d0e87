// The estimate stage on a small synthetic archive: it writes a model
// artifact that conforms to schemas/model.schema.toml and reads back.
#include "stages/estimate.h"

#include <fstream>

#include <gtest/gtest.h>

#include "estimation/aero_test_case.h"
#include "estimation/model_artifact.h"
#include "io/schema_check.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

TEST(Estimate, WritesAModelArtifactThatFollowsItsSchemaAndReadsBack) {
  const std::string dir = testing::ScratchDir();
  const std::string structure = dir + "/structure.toml";
  std::ofstream(structure) << testing_aero::kStructureToml;
  EstimateOptions options;
  options.structure = structure;
  options.output = dir + "/model.h5";
  options.taus_s = {0.05, 0.5};
  options.initial_states = {"u", "w", "q", "theta"};
  options.output_biases = {"alpha"};
  options.prediction = "heun";
  options.num_threads = 2;
  std::string error;
  ASSERT_TRUE(options.IsValid(&error)) << error;
  std::vector<Maneuver> archive =
      testing_aero::SyntheticArchive(testing_aero::TruthModel(), 2, 10.0, 1.0, "heun");
  const EstimateSummary s =
      RunEstimateOnManeuvers(options, MakeLinearBaselineJet(), std::move(archive));
  EXPECT_EQ(s.maneuvers, 2);
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_LT(s.output_error_cost_identified, 0.2 * s.output_error_cost_apriori);
  EXPECT_NE(s.BriefReport().find("K_e"), std::string::npos);

  EXPECT_TRUE(
      CheckArtifactAgainstSchema(options.output, testing::SourcePath("schemas/model.schema.toml"))
          .empty());
  const ModelArtifact a = ReadModelArtifact(options.output);
  ASSERT_EQ(a.schedule.size(), 2u);
  EXPECT_EQ(a.estimate_names.size(), s.parameters.size());
  EXPECT_EQ(a.local_values.rows(), 2);
  EXPECT_EQ(a.local_values.cols(), 5);
  const IncrementModel back = LoadModelStructureString(a.structure_toml, a.path);
  for (int j = 0; j < back.parameter_count(); ++j)
    EXPECT_DOUBLE_EQ(back.parameter_values()[j], a.parameter_values[j]);
  EXPECT_NEAR(a.engine_scale, s.parameters.back().value, 0.0);
}

TEST(Estimate, RejectsANonPositiveTauAndAnUnknownChannel) {
  EstimateOptions options;
  options.structure = "x.toml";
  std::string error;
  options.taus_s = {0.05, -1.0};
  EXPECT_FALSE(options.IsValid(&error));
  options.taus_s = {0.05};
  options.outputs = {"alpha", "nz"};
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("nz"), std::string::npos);
}

}  // namespace
}  // namespace aeroid
