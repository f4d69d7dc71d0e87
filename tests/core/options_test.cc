// The Options visitor: canonical text and field documentation.
#include "core/options.h"

#include <gtest/gtest.h>

namespace aeroid {
namespace {

struct ExampleOptions {
  int num_threads = 0;
  double tau = 0.05;
  bool verbose = false;
  std::string name = "a \"quoted\" name";
  std::vector<double> schedule{0.05, 0.5, 1.0, 3.0};
  std::vector<std::string> channels{"alpha", "q"};
  template <typename V>
  void VisitFields(V& v) {
    v("num_threads", num_threads, "worker threads, 0 = all cores", "");
    v("tau", tau, "filter time constant", "s");
    v("verbose", verbose, "print more", "");
    v("name", name, "a name", "");
    v("schedule", schedule, "tau schedule", "s");
    v("channels", channels, "channels", "");
  }
};

TEST(OptionsText, WritesEveryFieldAsCanonicalTomlInDeclarationOrder) {
  ExampleOptions o;
  EXPECT_EQ(OptionsText(o),
            "num_threads = 0\n"
            "tau = 0.05\n"
            "verbose = false\n"
            "name = \"a \\\"quoted\\\" name\"\n"
            "schedule = [0.05, 0.5, 1.0, 3.0]\n"
            "channels = [\"alpha\", \"q\"]\n");
}

TEST(OptionFields, ReportTypeUnitAndDocumentation) {
  auto fields = OptionFields(ExampleOptions{});
  ASSERT_EQ(fields.size(), 6u);
  EXPECT_EQ(fields[1].name, "tau");
  EXPECT_EQ(fields[1].type, "double");
  EXPECT_EQ(fields[1].unit, "s");
  EXPECT_EQ(fields[4].type, "array of double");
}

TEST(FormatOptionValue, RoundTripsDoublesExactly) {
  for (double v : {0.1, 1.0 / 3.0, 1e-300, 6.02214076e23, -2.5})
    EXPECT_EQ(std::stod(FormatOptionValue(v)), v);
}

}  // namespace
}  // namespace aeroid
