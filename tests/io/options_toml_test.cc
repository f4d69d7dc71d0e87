// Reading Options from TOML: field names are the keys; bad keys, types and
// values are refused with the file and line.
#include "io/options_toml.h"

#include <gtest/gtest.h>

namespace aeroid {
namespace {

struct Opts {
  int num_threads = 0;
  double tau = 0.05;
  std::vector<double> schedule{0.05, 0.5};
  std::string mode = "fast";
  template <typename V>
  void VisitFields(V& v) {
    v("num_threads", num_threads, "threads", "");
    v("tau", tau, "time constant", "s");
    v("schedule", schedule, "schedule", "s");
    v("mode", mode, "mode", "");
  }
  bool IsValid(std::string* error) const {
    if (tau <= 0) {
      *error = "tau must be positive, got " + std::to_string(tau);
      return false;
    }
    return true;
  }
};

TEST(ReadOptionsToml, FillsTheFieldsNamedInTheTableAndKeepsDefaultsElsewhere) {
  auto t = ParseTomlString("tau = 3\nschedule = [1.0, 2]\n", "w.toml");
  Opts o;
  ReadOptionsToml(t, "w.toml", &o);
  EXPECT_EQ(o.tau, 3.0);
  EXPECT_EQ(o.schedule, (std::vector<double>{1.0, 2.0}));
  EXPECT_EQ(o.mode, "fast");
}

TEST(ReadOptionsToml, RefusesAnUnknownKeyNamingFileAndLine) {
  auto t = ParseTomlString("tau = 3\n\ntua = 4\n", "w.toml");
  Opts o;
  try {
    ReadOptionsToml(t, "w.toml", &o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("w.toml:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tua"), std::string::npos);
  }
}

TEST(ReadOptionsToml, RefusesAWrongTypeAndAnInvalidValue) {
  Opts o;
  EXPECT_THROW(ReadOptionsToml(ParseTomlString("mode = 3\n", "w.toml"), "w.toml", &o), InputError);
  EXPECT_THROW(ReadOptionsToml(ParseTomlString("tau = -1\n", "w.toml"), "w.toml", &o), InputError);
}

TEST(ParseTomlString, ReportsASyntaxErrorWithLineAndColumn) {
  try {
    ParseTomlString("a = 1\nb = = 2\n", "w.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("w.toml:2:"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace aeroid
