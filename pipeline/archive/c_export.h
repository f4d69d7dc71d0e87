// C export of an identified increment: a header and a source file with one
// function from the flight condition and controls (a struct of SI values) to
// the six body-axis increment coefficients, using only <math.h>, and a third
// file with a generated test vector (points computed by aeroid's own
// evaluation) and a main() that checks the function against them.
//
//   CExport c = IncrementC(program, header, "f16_increment", shots);
//   // c.header -> f16_increment.h, c.source -> f16_increment.c,
//   // c.test -> f16_increment_test.c:
//   //   cc -O2 f16_increment.c f16_increment_test.c -lm && ./a.out
#pragma once

#include <string>
#include <vector>

#include "archive/daveml_export.h"
#include "archive/program.h"

namespace aeroid {

struct CExport {
  std::string header, source, test;
  std::string header_name, source_name, test_name;  // file names (no folder)
};

// `symbol` (a C identifier) names the function; its input struct is
// `<symbol>_inputs`; files are <symbol>.h, <symbol>.c, <symbol>_test.c. The
// test vector's points are `shots` (inputs in program order, SI).
CExport IncrementC(const Program& program, const ExportHeader& header, const std::string& symbol,
                   const std::vector<ExportShot>& shots);

// Absolute error the generated test main() accepts.
inline constexpr double kCTestTolerance = 1e-12;

// The C expression text of one program expression (tests).
std::string ProgramExprC(const ProgramExpr& e);

}  // namespace aeroid
