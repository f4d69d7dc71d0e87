// Fuzz target: the MATLAB .mat reader (io/mat_reader.h, matio underneath),
// reading the input as a file: the variable listing, every numeric variable,
// and each variable by name as a channel map asks for it.
#include <matio.h>

#include "fuzz_support.h"
#include "io/mat_reader.h"

namespace {
// matio prints its own warnings and errors; the reader turns failures into
// InputErrors, so the fuzz run stays quiet.
void Quiet(int, char*) {}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace aeroid;
  static const bool quiet = (Mat_LogInitFunc("aeroid-fuzz", Quiet), true);
  (void)quiet;
  const fuzz::InputFile file("input.mat", data, size);
  std::vector<std::string> names;
  fuzz::Expect([&] { names = MatVariableNames(file.path()); });
  fuzz::Expect([&] { (void)ReadMatFile(file.path(), {}); });
  if (names.size() > 8) names.resize(8);
  for (const std::string& name : names)
    fuzz::Expect([&] {
      const RawFile raw = ReadMatFile(file.path(), {name});
      const RawMatrix& m = raw.variables.at(name);
      if (m.rows < 0 || m.cols < 0 ||
          m.values.size() != static_cast<size_t>(m.rows) * static_cast<size_t>(m.cols))
        __builtin_trap();
    });
  fuzz::Expect([&] { (void)ReadMatFile(file.path(), {"fAttasElv1"}); });
  return 0;
}
