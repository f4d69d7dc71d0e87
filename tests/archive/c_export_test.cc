// The exported C code compiled by the system compiler: its generated test
// vector passes, and it reproduces the model artifact's coefficients to 1e-12
// at 10,000 points of the flown envelope.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "archive/archive_test_model.h"
#include "archive/increment_program.h"
#include "archive/model_archive.h"
#include "archive/model_export.h"
#include "archive/registration.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

namespace fs = std::filesystem;

int Shell(const std::string& command) { return std::system(command.c_str()); }

TEST(CExport, CompiledBySystemCompilerReproducesTheArtifactAt10000Points) {
  if (Shell("command -v cc > /dev/null 2>&1") != 0) GTEST_SKIP() << "no C compiler (cc) on PATH";
  const std::string dir = testing::ScratchDir();
  const IncrementModel model = testing::RichModel(21);
  const std::string artifact = testing::WriteTestArtifact(dir + "/model.h5", model, {});
  RegistrationOptions r;
  r.archive = dir + "/archive";
  const std::string id = RegisterModel(artifact, r).id;
  const ModelArchive archive = ModelArchive::Open(r.archive, false);
  const ModelVersion version = archive.Get(id);
  ExportOptions o;
  o.format = "c";
  o.output = dir + "/f16_increment.c";
  o.check_points = 16;
  const ExportSummary s = ExportModelVersion(archive, version, o);
  ASSERT_EQ(s.files.size(), 3u);

  // The generated test vector, built with warnings as errors.
  ASSERT_EQ(Shell("cd " + dir +
                  " && cc -std=c99 -O2 -Wall -Wextra -pedantic -Werror "
                  "f16_increment.c f16_increment_test.c -lm -o selftest && ./selftest"),
            0);

  // A driver reading points (program input order, SI) and printing coefficients.
  const IncrementProgram p = BuildIncrementProgram(model, model.parameter_values());
  std::ofstream driver(dir + "/driver.c");
  driver << "#include <stdio.h>\n#include \"f16_increment.h\"\nint main(void) {\n"
         << "  f16_increment_inputs in; double c[6];\n  for (;;) {\n";
  for (const ProgramInput& in : p.program.inputs)
    driver << "    if (scanf(\"%lf\", &in." << in.name << ") != 1) return 0;\n";
  driver << "    f16_increment(&in, c);\n"
         << "    printf(\"%.17g %.17g %.17g %.17g %.17g %.17g\\n\", c[0], c[1], c[2], c[3], c[4], "
            "c[5]);\n"
         << "  }\n}\n";
  driver.close();
  std::ofstream points(dir + "/points.txt");
  points.precision(17);
  std::vector<std::vector<double>> xs;
  std::mt19937_64 rng(4242);
  for (int k = 0; k < 10000; ++k) {
    xs.push_back(EnvelopePoint(version, p.variables, &rng));
    for (double x : xs.back()) points << x << " ";
    points << "\n";
  }
  points.close();
  ASSERT_EQ(Shell("cd " + dir +
                  " && cc -std=c99 -O2 f16_increment.c driver.c -lm -o driver && "
                  "./driver < points.txt > out.txt"),
            0);
  std::ifstream out(dir + "/out.txt");
  double worst = 0.0, largest = 0.0;
  for (const std::vector<double>& x : xs) {
    const std::array<double, 6> want =
        EvaluateIncrementBody(model, model.parameter_values(), p.variables, x);
    for (int r = 0; r < 6; ++r) {
      double got = 0.0;
      ASSERT_TRUE(out >> got);
      worst = std::max(worst, std::abs(got - want[r]));
      largest = std::max(largest, std::abs(want[r]));
    }
  }
  std::cout << "worst |difference| " << worst << " over coefficients up to " << largest << "\n";
  EXPECT_LE(worst, 1e-12);
  EXPECT_GT(largest, 1e-2);  // the coefficients are not all zero
}

}  // namespace
}  // namespace aeroid
