// The model structure TOML: every mistake is an InputError naming file and
// line; units convert at load; the canonical writer round-trips exactly.
#include "model/model_structure.h"

#include <gtest/gtest.h>

#include <random>

#include "core/error.h"

namespace aeroid {
namespace {
using V = IncrementVariable;

constexpr const char* kExample = R"(format = "aeroid-model-structure-1"
name = "example"
[reference]
wing_area = {value = 565.0, unit = "ft^2"}
span = 19.54
chord = 2.99
reference_speed = {value = 200, unit = "kn"}
mach_switch = 0.3
[knots]
alpha = {values = [-4, 5, 14, 25, 40], unit = "deg"}
mach = [0.3, 0.6, 0.9]
[[term]]
coefficient = "CL"
name = "alpha_mach"
inputs = ["alpha", "mach"]
knots = ["alpha", "mach"]
extrapolation = ["linear", "clamp"]
[[term]]
coefficient = "Cm"
name = "q"
inputs = ["alpha"]
knots = [{values = [0, 10, 20], unit = "deg"}]
multiplier = "q*cbar/V0"
initial = [-10, -12, -14]
free = [true, false, true]
description = "pitch damping"
[[term]]
coefficient = "CD"
name = "gear"
multiplier = "gear"
regime = "low"
free = false
)";

TEST(ModelStructure, ReadsReferenceKnotsAndTermsConvertingUnitsToSi) {
  const IncrementModel m = LoadModelStructureString(kExample, "example.toml");
  EXPECT_NEAR(m.reference().wing_area, 565.0 * 0.3048 * 0.3048, 1e-10);
  EXPECT_NEAR(m.reference().reference_speed, 200 * 1852.0 / 3600.0, 1e-10);
  EXPECT_EQ(*m.spec().mach_switch, 0.3);
  ASSERT_EQ(m.term_count(), 3);
  EXPECT_NEAR(m.term(0).inputs[0].knots[0], -4 * 3.14159265358979323846 / 180, 1e-15);
  EXPECT_EQ(m.term(0).inputs[0].extrapolation, Extrapolation::kLinear);
  EXPECT_EQ(m.term(0).inputs[1].knots, (std::vector<double>{0.3, 0.6, 0.9}));
  EXPECT_EQ(m.parameter_count(), 15 + 3 + 1);
  EXPECT_EQ(m.parameter_values()[16], -12.0);
  EXPECT_EQ(m.FreeParameters().size(), 15u + 2u);
  EXPECT_FALSE(m.free_mask()[16]);
  EXPECT_FALSE(m.free_mask()[18]);
  EXPECT_EQ(m.term(2).regime, Regime::kLow);
  EXPECT_NEAR(m.term(1).multiplier.scale(), 2.99 / m.reference().reference_speed, 1e-15);
  EXPECT_EQ(m.term(1).description, "pitch damping");
}

// Replaces the first occurrence of `from` in the example and expects an
// InputError at "example.toml:<line>" whose message contains `needle`.
void ExpectError(const std::string& from, const std::string& to, int line,
                 const std::string& needle) {
  std::string text = kExample;
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  try {
    LoadModelStructureString(text, "example.toml");
    ADD_FAILURE() << "accepted: " << to;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("example.toml:" + std::to_string(line)), std::string::npos) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
  }
}

TEST(ModelStructure, RejectsEveryMistakeNamingFileAndLine) {
  ExpectError("coefficient = \"CL\"", "coefficient = \"CLL\"", 13, "unknown coefficient 'CLL'");
  ExpectError("[-4, 5, 14, 25, 40]", "[-4, 5, 5, 25, 40]", 10, "not strictly increasing");
  ExpectError("initial = [-10, -12, -14]", "initial = [-10, -12]", 24,
              "2 initial values but 3 parameters");
  ExpectError("inputs = [\"alpha\"]", "inputs = [\"alfa\"]", 21, "unknown variable 'alfa'");
  ExpectError("multiplier = \"q*cbar/V0\"", "multiplier = \"q*cbr/V0\"", 23,
              "unknown variable 'cbr'");
  ExpectError("name = \"q\"", "name = \"q\"\n[[term]]\ncoefficient = \"CL\"\nname = \"alpha_mach\"",
              21, "duplicate term 'CL.alpha_mach'");
  ExpectError("free = false", "free = false\nfre = true", 33, "unknown key 'fre'");
  ExpectError("unit = \"deg\"}\nmach", "unit = \"m\"}\nmach", 10, "does not fit");
  ExpectError("knots = [\"alpha\", \"mach\"]", "knots = [\"alpha\", \"mach3\"]", 16,
              "no knot set 'mach3'");
  ExpectError("mach_switch = 0.3\n", "", 30, "no mach_switch");
  ExpectError("regime = \"low\"", "regime = \"lo\"", 31, "unknown regime 'lo'");
  ExpectError("free = [true, false, true]", "free = [true, false]", 25, "2 free flags");
  ExpectError("knots = [\"alpha\", \"mach\"]", "knots = [\"alpha\"]", 16,
              "2 inputs but 1 knot lists");
  ExpectError("span = 19.54", "span = -1", 5, "must be positive");
}

TEST(ModelStructure, ReportsSyntaxErrorsWithTheirLine) {
  try {
    LoadModelStructureString("name = \"x\"\n[[term]\n", "bad.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadModelStructure("/nonexistent/structure.toml"), InputError);
}

TEST(ModelStructure, CanonicalTextRoundTripsValuesFreeSetAndEvaluation) {
  IncrementModel m = LoadModelStructureString(kExample, "example.toml");
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> theta(m.parameter_count());
  for (double& t : theta) t = u(rng) / 3.0;  // not short decimals
  m.SetParameterValues(theta);
  m.SetFree(3, false);
  const std::string text = WriteModelStructureToml(m);
  const IncrementModel back = LoadModelStructureString(text, "written.toml");
  EXPECT_EQ(back.parameter_names(), m.parameter_names());
  EXPECT_EQ(back.parameter_values(), m.parameter_values());
  EXPECT_EQ(back.free_mask(), m.free_mask());
  EXPECT_EQ(WriteModelStructureToml(back), text);
  IncrementEvaluation a = m.MakeEvaluation(), b = back.MakeEvaluation();
  IncrementVariables v;
  v[V::kAlpha] = 0.61, v[V::kMach] = 0.2, v[V::kQ] = 0.1, v[V::kGear] = 1;
  m.Evaluate(v, m.parameter_values(), &a);
  back.Evaluate(v, back.parameter_values(), &b);
  EXPECT_EQ(a.coefficient, b.coefficient);
}

}  // namespace
}  // namespace aeroid
