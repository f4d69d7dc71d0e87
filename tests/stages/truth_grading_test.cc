// Grading a model against a synthetic archive's truth (aeroid grade): an
// increment parameter is graded only against a truth the truth increment
// has (by name, or 0 for a coefficient the truth does not touch); a
// parameter of another basis is left out and named, not graded against 0.
// The estimate stage's tau-sensitive marks reach the grade.
#include "stages/truth_grading.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "estimation/model_artifact.h"
#include "io/provenance.h"
#include "support/simulated_archive.h"

namespace aeroid {
namespace {

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

TEST(TruthGrading, GradesOnlyWhatTheTruthHasAndNamesTheRest) {
  const std::string dir = testing::FreshTemporaryFolder();
  const std::string truth = dir + "/truth";
  std::filesystem::create_directories(truth);
  WriteText(truth + "/truth.toml", R"(engine_scale = 0.92
[sensors]
air_data_delay_s = 0.04
)");
  WriteText(truth + "/increment.toml", R"(format = "aeroid-model-structure-1"
name = "truth"
[reference]
wing_area = 27.87
span = 9.144
chord = 3.45
[knots]
alpha = {values = [-5, 5, 15], unit = "deg"}
[[term]]
coefficient = "CL"
name = "alpha"
inputs = ["alpha"]
knots = ["alpha"]
initial = [0.0, 0.04, 0.07]
)");
  ModelArtifact a;
  a.aircraft_name = "test";
  // CL.alpha[1] is the truth's; CL.alpha_mach[0,1] another basis of the same
  // coefficient (no truth); Cm.q a coefficient the truth has no increment of
  // (truth 0).
  a.parameter_names = {"CL.alpha[1]", "CL.alpha_mach[0,1]", "Cm.q"};
  a.parameter_values = Eigen::Vector3d(0.041, 0.01, -0.02);
  a.parameter_free = {1, 1, 1};
  a.estimate_names = {"CL.alpha[1]", "CL.alpha_mach[0,1]", "Cm.q", "K_e", "delay.beta"};
  a.estimate_values.resize(5);
  a.estimate_values << 0.041, 0.01, -0.02, 0.921, 0.035;
  a.crlb_white = Eigen::VectorXd::Constant(5, 0.001);
  a.crlb_colored.resize(5);
  a.crlb_colored << 0.002, 0.001, 0.01, 0.001, 0.001;
  a.covariance_white = a.covariance_colored = Eigen::MatrixXd::Identity(5, 5);
  a.correlation = Eigen::MatrixXd::Identity(5, 5);
  a.tau_sensitive = {4};
  const std::string model = dir + "/model.h5";
  WriteModelArtifact(model, a, Provenance{"estimate", {}, {}});

  std::vector<std::string> no_truth;
  const std::vector<GradedEstimate> g = GradeModelAgainstTruth(model, truth, "", &no_truth);
  ASSERT_EQ(g.size(), 4u);
  EXPECT_EQ(no_truth, std::vector<std::string>{"CL.alpha_mach[0,1]"});
  EXPECT_EQ(g[0].name, "CL.alpha[1]");
  EXPECT_DOUBLE_EQ(g[0].truth, 0.04);
  EXPECT_DOUBLE_EQ(g[0].off_by(), 0.5);
  EXPECT_EQ(g[1].name, "Cm.q");
  EXPECT_EQ(g[1].truth, 0.0);
  EXPECT_EQ(g[2].name, "K_e");
  EXPECT_DOUBLE_EQ(g[2].truth, 0.92);
  EXPECT_EQ(g[3].name, "delay.beta");
  EXPECT_DOUBLE_EQ(g[3].truth, 0.04);
  EXPECT_NEAR(g[3].off_by(), 5.0, 1e-9);
  EXPECT_TRUE(g[3].tau_sensitive);
  EXPECT_FALSE(g[0].tau_sensitive);

  const std::string report = GradingReport("estimates", g, no_truth);
  EXPECT_NE(report.find("3 of 4 within 2 bounds"), std::string::npos) << report;
  EXPECT_NE(report.find("(tau-sensitive)"), std::string::npos) << report;
  EXPECT_NE(report.find("1 not graded"), std::string::npos) << report;
  EXPECT_NE(report.find("CL.alpha_mach[0,1]"), std::string::npos) << report;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace aeroid
