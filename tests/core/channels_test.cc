// The canonical channel table: units parse, names are unique, and
// schemas/channels.md documents exactly the same table.
#include "core/channels.h"

#include <fstream>
#include <regex>
#include <set>

#include <gtest/gtest.h>

#include "core/units.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

TEST(Channels, HaveUniqueNamesAndParseableSiUnits) {
  std::set<std::string_view> names;
  for (const auto& c : CanonicalChannels()) {
    EXPECT_TRUE(names.insert(c.name).second) << "duplicate channel " << c.name;
    ParsedUnit u = ParseUnit(c.unit, c.name);
    EXPECT_EQ(u.scale, 1.0) << c.name << " unit " << c.unit << " is not SI";
    EXPECT_LT(c.plausible_min, c.plausible_max) << c.name;
  }
  EXPECT_TRUE(FindChannel("alpha").has_value());
  EXPECT_FALSE(FindChannel("alpha_deg").has_value());
}

TEST(Channels, CoverEveryChannelOfThePapersTableTwo) {
  for (const char* name :
       {"delta_a",     "delta_r",  "delta_e", "delta_sb", "delta_sweep", "delta_f", "temperature",
        "power_lever", "airspeed", "q",       "alpha",    "ax",          "az",      "theta",
        "altitude",    "beta",     "p",       "r",        "ay",          "phi",     "psi",
        "thrust",      "mach",     "qbar",    "gear",     "delta_sp"})
    EXPECT_TRUE(FindChannel(name).has_value()) << name;
}

TEST(Channels, AreDocumentedInSchemasChannelsMdWithTheSameUnits) {
  std::string doc = testing::ReadFileOrEmpty(testing::SourcePath("schemas/channels.md"));
  // Table rows look like: | `alpha` | rad | air data | ... |
  std::regex row(R"(\|\s*`([a-z_]+)`\s*\|\s*([^|]+?)\s*\|)");
  std::map<std::string, std::string> documented;
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), row); it != std::sregex_iterator();
       ++it)
    documented[(*it)[1]] = (*it)[2];
  for (const auto& c : CanonicalChannels()) {
    auto d = documented.find(std::string(c.name));
    ASSERT_NE(d, documented.end()) << "schemas/channels.md does not list " << c.name;
    EXPECT_EQ(d->second, c.unit) << c.name;
  }
  EXPECT_EQ(documented.size(), CanonicalChannels().size())
      << "schemas/channels.md lists channels the code does not know";
}

}  // namespace
}  // namespace aeroid
