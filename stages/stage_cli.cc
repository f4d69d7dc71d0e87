// StageMain (see stage_cli.h).
#include "stage_cli.h"

#include <filesystem>
#include <iostream>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace aeroid {

int StageMain(const std::string& program, const std::function<int()>& body) {
#if defined(__GLIBC__)
  // A stage is a short process: glibc's allocator is told to keep the memory
  // it has (no trimming of the heap's top below 256 MiB, 8 MiB of pad per
  // growth, blocks below 32 MiB from the heap) instead of returning it and
  // faulting it in again. On the HFB-320 textbook estimate: 1436 -> 1019
  // page faults, about 5 ms of 55 (BENCHMARKS.md). Memory use is bounded as
  // before; it is released at exit.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TOP_PAD, 8 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);
#endif
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitNothingDone;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << program << ": " << e.what()
              << ". Check that the output is writable and has free space\n";
    return kExitNothingDone;
  }
}

}  // namespace aeroid
