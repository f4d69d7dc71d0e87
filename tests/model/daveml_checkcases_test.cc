// The conformance check: every staticShot NASA ships with the F-16 DAVE-ML
// files passes, a perturbed expected value is caught, and the inertia file
// (no check data) gives its published values in SI.
#include <gtest/gtest.h>

#include <string>

#include "core/units.h"
#include "model/daveml_checkcases.h"
#include "model/daveml_model.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

TEST(DaveMlReader, PassesEveryStaticShotOfTheF16AeroModel) {
  AEROID_REQUIRE_SHARED_FILE(path, "data/daveml/F16_aero.dml");
  StaticShotReport report = CheckStaticShots(LoadDaveMl(path));
  EXPECT_GE(report.cases.size(), 16u);
  EXPECT_TRUE(report.ok()) << report.FullReport();
  EXPECT_LE(report.worst_ratio, 1.0);
  for (const StaticShotCase& c : report.cases) {
    EXPECT_EQ(c.outputs.size(), 9u) << c.name;
    // The file's internal values agree with ours too (printed to ~1e-6).
    EXPECT_LT(c.worst_internal_error, 1e-5) << c.name << " " << c.worst_internal_var;
  }
}

TEST(DaveMlReader, PassesEveryStaticShotOfTheF16PropulsionModel) {
  AEROID_REQUIRE_SHARED_FILE(path, "data/daveml/F16_prop.dml");
  StaticShotReport report = CheckStaticShots(LoadDaveMl(path));
  EXPECT_EQ(report.cases.size(), 9u);
  EXPECT_TRUE(report.ok()) << report.FullReport();
}

TEST(DaveMlReader, ReportsAStaticShotWhoseExpectedValueIsWrong) {
  AEROID_REQUIRE_SHARED_FILE(path, "data/daveml/F16_prop.dml");
  std::string text = testing::ReadFileOrEmpty(path);
  const std::string good = "<signalValue>20000.0</signalValue>";
  const size_t at = text.find(good);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, good.size(), "<signalValue>20000.1</signalValue>");
  StaticShotReport report = CheckStaticShots(ParseDaveMl(text, "perturbed.dml"));
  EXPECT_FALSE(report.ok());
  EXPECT_EQ(report.cases_failed, 1);
  EXPECT_NEAR(report.worst_ratio, 0.1 / 1e-5, 1.0);
  EXPECT_NE(report.BriefReport().find("FAIL"), std::string::npos);
}

TEST(DaveMlReader, GivesTheF16InertiaInSi) {
  AEROID_REQUIRE_SHARED_FILE(path, "data/daveml/F16_inertia.dml");
  DaveMlModel inertia = LoadDaveMl(path);
  ASSERT_EQ(inertia.num_inputs(), 1);  // CG position in percent MAC
  EXPECT_EQ(inertia.input_names()[0], "vrsPositionOfCM");
  EXPECT_NEAR(inertia.default_inputs_si()[0], 0.35, 1e-15);
  std::vector<double> in = {0.30}, out(inertia.num_outputs());
  inertia.Evaluate(in.data(), out.data());
  const double slug_ft2 = kSlugToKg * kFtToM * kFtToM;
  EXPECT_NEAR(out[inertia.OutputIndex("bodyMomentOfInertia_Pitch")], 55814.0 * slug_ft2, 1e-6);
  EXPECT_NEAR(out[inertia.OutputIndex("totalMass")], 637.1595 * kSlugToKg, 1e-9);
  EXPECT_NEAR(out[inertia.OutputIndex("DXCG")], 0.05 * 11.32 * kFtToM, 1e-12);
  EXPECT_EQ(inertia.output_unit_si(inertia.OutputIndex("XIXX")), "kg*m^2");
}

}  // namespace
}  // namespace aeroid
