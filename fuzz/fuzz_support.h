// Shared pieces of the fuzz targets (fuzz/README.md): the libFuzzer entry
// point's declaration, a scratch file for the readers that need a path, and Expect(), which treats an InputError as the reader's expected
// answer to bad input and lets everything else (another exception, a crash,
// a sanitizer report) reach libFuzzer or the corpus replay as a failure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace aeroid::fuzz {

// The input as text.
inline std::string_view AsText(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// The input as a file in the scratch folder, for the readers that take a
// path (matio and HDF5 open it like any file; HDF5 cannot open a memfd's
// /proc/self/fd path). Removed by the destructor.
class InputFile {
 public:
  InputFile(const std::string& name, const uint8_t* data, size_t size);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// A private folder, made once per process under /dev/shm (memory) when it
// exists, else under $TMPDIR or /tmp.
const std::string& ScratchFolder();
// Writes the input to ScratchFolder()/name, replacing it; returns the path.
std::string WriteScratchFile(const std::string& name, const uint8_t* data, size_t size);

void PrintInputError(const InputError& e);
// True when AEROID_FUZZ_VERBOSE is set: Expect() then prints each InputError
// (to see how far a seed gets).
bool Verbose();

// Runs `f`; an InputError is the expected outcome of bad input and is
// swallowed. Anything else propagates.
template <typename F>
void Expect(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    if (Verbose()) PrintInputError(e);
  }
}

}  // namespace aeroid::fuzz
