// InputFile and the scratch folder of the fuzz targets (fuzz_support.h).
#include "fuzz_support.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace aeroid::fuzz {
namespace {
[[noreturn]] void Fatal(const std::string& what) {
  // A broken harness, not a finding: say so and stop.
  std::fprintf(stderr, "fuzz harness: %s: %s\n", what.c_str(), std::strerror(errno));
  std::abort();
}
}  // namespace

InputFile::InputFile(const std::string& name, const uint8_t* data, size_t size)
    : path_(WriteScratchFile(name, data, size)) {}

InputFile::~InputFile() { std::remove(path_.c_str()); }

const std::string& ScratchFolder() {
  // Never destroyed: the exit handler that removes the folder runs after
  // the destructors of function-local statics.
  static const std::string& folder = *[] {
    std::error_code ec;
    const std::filesystem::path base = std::filesystem::is_directory("/dev/shm", ec)
                                           ? std::filesystem::path("/dev/shm")
                                           : std::filesystem::temp_directory_path();
    auto* pattern = new std::string((base / "aeroid-fuzz-XXXXXX").string());
    if (!mkdtemp(pattern->data())) Fatal("mkdtemp " + *pattern);
    std::atexit([] {
      std::error_code ignored;
      std::filesystem::remove_all(ScratchFolder(), ignored);
    });
    return pattern;
  }();
  return folder;
}

std::string WriteScratchFile(const std::string& name, const uint8_t* data, size_t size) {
  const std::string path = ScratchFolder() + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) Fatal("fopen " + path);
  if (size > 0 && std::fwrite(data, 1, size, f) != size) Fatal("fwrite " + path);
  if (std::fclose(f) != 0) Fatal("fclose " + path);
  return path;
}

bool Verbose() {
  static const bool verbose = std::getenv("AEROID_FUZZ_VERBOSE") != nullptr;
  return verbose;
}

void PrintInputError(const InputError& e) { std::fprintf(stderr, "InputError: %s\n", e.what()); }

}  // namespace aeroid::fuzz
