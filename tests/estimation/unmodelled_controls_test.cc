// FindUnmodelledControls: a control that moves in the data but that no term
// of the structure uses is named, with where it moves and whether the a
// priori model has it; one that a term uses, or that stays within a degree,
// is not.
#include "estimation/unmodelled_controls.h"

#include <gtest/gtest.h>

#include "model/model_structure.h"

namespace aeroid {
namespace {

IncrementModel Structure(bool with_speed_brake) {
  std::string text = R"(
[reference]
wing_area = 27.87
span = 9.144
chord = 3.45
[[term]]
coefficient = "CL"
name = "alpha"
multiplier = "alpha"
[[term]]
coefficient = "Cm"
name = "de"
inputs = ["alpha"]
knots = [[0.0, 0.1, 0.2]]
multiplier = "delta_e"
)";
  if (with_speed_brake) text += "[[term]]\ncoefficient = \"CD\"\nname = \"dsb\"\nmultiplier = \"delta_sb\"\n";
  return LoadModelStructureString(text, "test.toml");
}

Maneuver Record(const std::string& id, double sb_span, double da_span, double gear_span) {
  Maneuver m;
  m.info.id = id;
  const int n = 50;
  m.time = Eigen::VectorXd::LinSpaced(n, 0.0, 2.45);
  m.channels["delta_e"] = Eigen::VectorXd::LinSpaced(n, -0.1, 0.1);
  m.channels["delta_sb"] = Eigen::VectorXd::LinSpaced(n, 0.0, sb_span);
  m.channels["delta_a"] = Eigen::VectorXd::LinSpaced(n, 0.0, da_span);
  m.channels["gear"] = Eigen::VectorXd::LinSpaced(n, 0.0, gear_span);
  m.channels["delta_sb"][7] = std::numeric_limits<double>::quiet_NaN();  // a dropout is skipped
  return m;
}

Aircraft AprioriWithAileron() {
  Aircraft ac;
  ac.source = "test aircraft";
  ac.AddInput("delta_e", 0.0);
  ac.AddInput("delta_a", 0.0);
  return ac;
}

TEST(UnmodelledControls, NamesAMovingControlThatNoTermUsesAndSaysWhetherTheAprioriModelHasIt) {
  // The speed brake moves 60 deg in one maneuver and 0.5 deg (noise) in the
  // other; the aileron 10 deg in both; the gear 0.01 (no more than a sensor
  // wobble); the elevator is used by Cm.de.
  const std::vector<Maneuver> data = {Record("m1", 60.0 * M_PI / 180.0, 0.1745, 0.01),
                                      Record("m2", 0.5 * M_PI / 180.0, 0.1745, 0.0)};
  const std::vector<UnmodelledControl> found =
      FindUnmodelledControls(Structure(false), AprioriWithAileron(), data);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].channel, "delta_a");  // the variable table's order
  EXPECT_TRUE(found[0].in_apriori);
  EXPECT_EQ(found[0].maneuvers_moving, 2);
  EXPECT_EQ(found[1].channel, "delta_sb");
  EXPECT_FALSE(found[1].in_apriori);
  EXPECT_EQ(found[1].maneuvers_moving, 1);
  EXPECT_EQ(found[1].maneuvers_with_channel, 2);
  EXPECT_NEAR(found[1].largest_span, 60.0 * M_PI / 180.0, 1e-12);

  const std::string note = UnmodelledControlsNote(found, "  ");
  EXPECT_NE(note.find("  UNMODELLED: delta_sb moves in 1 of 2 maneuvers, by up to 60 deg;"),
            std::string::npos)
      << note;
  EXPECT_NE(note.find("multiplier = \"delta_sb\""), std::string::npos) << note;
  EXPECT_NE(note.find("taken as exact from the a priori model (no increment term): delta_a "
                      "(moves in 2 of 2 maneuvers, by up to 10 deg)"),
            std::string::npos)
      << note;
  EXPECT_EQ(note.find("UNMODELLED: delta_a"), std::string::npos) << note;
}

TEST(UnmodelledControls, SaysNothingWhenATermUsesEveryMovingControl) {
  const std::vector<Maneuver> data = {Record("m1", 1.0, 0.0, 0.0)};
  Aircraft ac;
  ac.AddInput("delta_e", 0.0);
  EXPECT_TRUE(FindUnmodelledControls(Structure(true), ac, data).empty());
  EXPECT_EQ(UnmodelledControlsNote({}, "  "), "");
}

}  // namespace
}  // namespace aeroid
