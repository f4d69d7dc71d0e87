// Grading a model against a synthetic archive's truth (aeroid grade): an
// increment parameter is graded against the truth increment's parameter of
// its name, 0 for a coefficient the truth does not touch, or the truth's
// value at its knot (another basis); one not comparable there is left out
// and named, not graded against 0. The estimate stage's tau-sensitive marks
// reach the grade.
#include "stages/truth_grading.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "estimation/model_artifact.h"
#include "io/provenance.h"
#include "model/model_structure.h"
#include "stages/truth_at_knot.h"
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
[[term]]
coefficient = "CD"
name = "alpha"
inputs = ["alpha"]
knots = ["alpha"]
initial = [0.0, 0.04, 0.07]
)");
  ModelArtifact a;
  a.aircraft_name = "test";
  // CL.alpha[1] is the truth's; CD.alpha_mach[1,1] another basis of the
  // same coefficient, graded at its knot (alpha 0 deg: the truth's natural
  // spline through (-5, 0), (5, 0.04), (15, 0.07) deg there, by hand:
  // (y0 + y1)/2 - 1.5 (y0 - 2 y1 + y2)/16 = 0.0209375); CD.de a term on
  // delta_e, which the truth's CD has none of (truth 0 at its knot); CL.zero
  // a second CL term on 1 beside CL.alpha (its knot is not CL's value: no
  // truth); Cm.q a coefficient the truth has no increment of (truth 0).
  a.structure_toml = R"(format = "aeroid-model-structure-1"
name = "identified"
[reference]
wing_area = 27.87
span = 9.144
chord = 3.45
[knots]
alpha = {values = [-5, 5, 15], unit = "deg"}
alpha2 = {values = [-5, 0, 5], unit = "deg"}
mach = {values = [0.3, 0.6]}
[[term]]
coefficient = "CL"
name = "alpha"
inputs = ["alpha"]
knots = ["alpha"]
[[term]]
coefficient = "CL"
name = "zero"
[[term]]
coefficient = "CD"
name = "alpha_mach"
inputs = ["alpha", "mach"]
knots = ["alpha2", "mach"]
[[term]]
coefficient = "CD"
name = "de"
multiplier = "delta_e"
[[term]]
coefficient = "Cm"
name = "q"
multiplier = "q_hat"
)";
  a.parameter_names = {"CL.alpha[1]", "CL.zero", "CD.alpha_mach[1,1]", "CD.de", "Cm.q"};
  a.parameter_values.resize(5);
  a.parameter_values << 0.041, 0.0, 0.0219375, 0.003, -0.02;
  a.parameter_free = {1, 1, 1, 1, 1};
  a.estimate_names = {"CL.alpha[1]", "CL.zero", "CD.alpha_mach[1,1]", "CD.de", "Cm.q", "K_e",
                      "delay.beta"};
  a.estimate_values.resize(7);
  a.estimate_values << 0.041, 0.0, 0.0219375, 0.003, -0.02, 0.921, 0.035;
  a.crlb_white = Eigen::VectorXd::Constant(7, 0.001);
  a.crlb_colored.resize(7);
  a.crlb_colored << 0.002, 0.001, 0.001, 0.001, 0.01, 0.001, 0.001;
  a.covariance_white = a.covariance_colored = Eigen::MatrixXd::Identity(7, 7);
  a.correlation = Eigen::MatrixXd::Identity(7, 7);
  a.tau_sensitive = {6};
  const std::string model = dir + "/model.h5";
  WriteModelArtifact(model, a, Provenance{"estimate", {}, {}});

  std::vector<std::string> no_truth;
  const std::vector<GradedEstimate> g = GradeModelAgainstTruth(model, truth, "", &no_truth);
  ASSERT_EQ(g.size(), 6u);
  EXPECT_EQ(no_truth, std::vector<std::string>{"CL.zero"});
  EXPECT_EQ(g[0].name, "CL.alpha[1]");
  EXPECT_DOUBLE_EQ(g[0].truth, 0.04);
  EXPECT_DOUBLE_EQ(g[0].off_by(), 0.5);
  EXPECT_FALSE(g[0].at_knot);
  EXPECT_EQ(g[1].name, "CD.alpha_mach[1,1]");
  EXPECT_NEAR(g[1].truth, 0.0209375, 1e-15);
  EXPECT_NEAR(g[1].off_by(), 1.0, 1e-9);
  EXPECT_TRUE(g[1].at_knot);
  EXPECT_EQ(g[2].name, "CD.de");
  EXPECT_EQ(g[2].truth, 0.0);
  EXPECT_TRUE(g[2].at_knot);
  EXPECT_EQ(g[3].name, "Cm.q");
  EXPECT_EQ(g[3].truth, 0.0);
  EXPECT_EQ(g[4].name, "K_e");
  EXPECT_DOUBLE_EQ(g[4].truth, 0.92);
  EXPECT_EQ(g[5].name, "delay.beta");
  EXPECT_DOUBLE_EQ(g[5].truth, 0.04);
  EXPECT_NEAR(g[5].off_by(), 5.0, 1e-9);
  EXPECT_TRUE(g[5].tau_sensitive);
  EXPECT_FALSE(g[0].tau_sensitive);

  const std::string report = GradingReport("estimates", g, no_truth);
  EXPECT_NE(report.find("4 of 6 within 2 bounds"), std::string::npos) << report;
  EXPECT_NE(report.find("(tau-sensitive)"), std::string::npos) << report;
  EXPECT_NE(report.find("2 of them of another basis"), std::string::npos) << report;
  EXPECT_NE(report.find("1 not graded"), std::string::npos) << report;
  EXPECT_NE(report.find("CL.zero"), std::string::npos) << report;
  std::filesystem::remove_all(dir);
}

// TruthAtKnot's refusals and the multiplier's constant scale.
TEST(TruthAtKnot, ComparesOnlyWhereTheKnotFixesTheTruthAndScalesByTheMultiplier) {
  const std::string head = R"(
[reference]
wing_area = 27.87
span = 9.144
chord = 3.45
)";
  const IncrementModel truth = LoadModelStructureString(head + R"(
[[term]]
coefficient = "Cm"
name = "q"
multiplier = "q_hat"
initial = [-1.5]
[[term]]
coefficient = "Cn_stab"
name = "beta"
inputs = ["beta"]
knots = [[-0.1, 0.0, 0.1]]
initial = [0.001, 0.0, 0.002]
)", "truth.toml");
  // Cm.q on 2 q_hat: its knot is half the truth's -1.5 (in alpha: the truth
  // is constant there). Cn_stab.alpha: the truth varies with beta, which
  // its knot does not fix.
  const IncrementModel id = LoadModelStructureString(head + R"(
[[term]]
coefficient = "Cm"
name = "q"
inputs = ["alpha"]
knots = [[0.0, 0.2]]
multiplier = "q_hat*2"
[[term]]
coefficient = "Cn_stab"
name = "alpha"
inputs = ["alpha"]
knots = [[0.0, 0.2]]
)", "identified.toml");
  std::string why;
  const auto q1 = TruthAtKnot(id, *id.FindParameter("Cm.q[1]"), truth, &why);
  ASSERT_TRUE(q1.has_value()) << why;
  EXPECT_DOUBLE_EQ(*q1, -0.75);
  EXPECT_FALSE(TruthAtKnot(id, *id.FindParameter("Cn_stab.alpha[0]"), truth, &why).has_value());
  EXPECT_NE(why.find("varies with beta"), std::string::npos) << why;
  // Another reference geometry: coefficients of other sizes, not compared.
  const IncrementModel other = LoadModelStructureString(R"(
[reference]
wing_area = 30.0
span = 9.144
chord = 3.45
[[term]]
coefficient = "Cm"
name = "q"
multiplier = "q_hat"
)", "other.toml");
  EXPECT_FALSE(TruthAtKnot(other, 0, truth, &why).has_value());
  EXPECT_NE(why.find("reference geometry"), std::string::npos) << why;
}

}  // namespace
}  // namespace aeroid
