// Archive manifests in CSV and TOML: values, units, look-up by path, errors.
#include "io/manifest.h"

#include <gtest/gtest.h>

#include <fstream>

#include "core/error.h"
#include "core/units.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

std::string Write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string p = dir + "/" + name;
  std::ofstream(p) << text;
  return p;
}

TEST(Manifest, ReadsACsvManifestAndFindsEntriesByPath) {
  const std::string dir = testing::ScratchDir();
  const std::string p = Write(dir, "manifest.csv",
                              "file,maneuver_type,mach,altitude,altitude_unit,configuration\n"
                              "m0001.csv,doublet_pitch,0.62,20000,ft,flaps=up;stores=clean\n"
                              "sub/m0002.csv,,,,,\n");
  Manifest m = ReadManifest(p);
  ASSERT_EQ(m.entries.size(), 2u);
  const ManifestEntry* e = m.Find(dir + "/m0001.csv");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->maneuver_type, "doublet_pitch");
  EXPECT_DOUBLE_EQ(*e->mach, 0.62);
  EXPECT_NEAR(*e->altitude, 20000 * kFtToM, 1e-9);
  EXPECT_EQ(e->configuration.at("stores"), "clean");
  const ManifestEntry* f = m.Find(dir + "/sub/../sub/m0002.csv");
  ASSERT_NE(f, nullptr);
  EXPECT_FALSE(f->mach.has_value());
  EXPECT_EQ(m.Find(dir + "/m0003.csv"), nullptr);
}

TEST(Manifest, ReadsATomlManifest) {
  const std::string dir = testing::ScratchDir();
  const std::string p =
      Write(dir, "manifest.toml",
            "[[maneuver]]\nfile = \"a.csv\"\nmaneuver_type = \"roll\"\nmach = 0.3\n"
            "altitude = 1500.0\nconfiguration = {flaps = \"down\"}\n");
  Manifest m = ReadManifest(p);
  const ManifestEntry* e = m.Find(dir + "/a.csv");
  ASSERT_NE(e, nullptr);
  EXPECT_DOUBLE_EQ(*e->altitude, 1500.0);
  EXPECT_EQ(e->configuration.at("flaps"), "down");
}

TEST(Manifest, RefusesBadRowsNamingTheLine) {
  const std::string dir = testing::ScratchDir();
  auto error = [&](const std::string& text) {
    try {
      ReadManifest(Write(dir, "m.csv", text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("file,mach\na.csv,fast\n").find("m.csv:2 column 'mach'"), std::string::npos);
  EXPECT_NE(error("file,mach\na.csv,0.5\na.csv,0.6\n").find("listed twice"), std::string::npos);
  EXPECT_NE(error("file,speed\n").find("unknown column 'speed'"), std::string::npos);
  EXPECT_NE(error("file,mach\na.csv\n").find("m.csv:2"), std::string::npos);
}

}  // namespace
}  // namespace aeroid
