// Temporary names, fsync and rename for atomic artifact writes (see
// artifact_atomic.h).
#include "io/artifact_atomic.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <regex>

#include "core/error.h"

namespace aeroid {
namespace fs = std::filesystem;

namespace {
std::string Folder(const std::string& path) {
  fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

void Fsync(const std::string& path, int flags, const std::string& where) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const std::string reason = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    throw InputError(where, "cannot flush " + path + " to disk: " + reason,
                     "Check the disk and file system");
  }
  ::close(fd);
}
}  // namespace

std::string TemporaryPathFor(const std::string& path) {
  static std::atomic<unsigned long long> counter{0};
  const fs::path p(path);
  const std::string name = "." + p.filename().string() + ".tmp." + std::to_string(::getpid()) +
                           "." + std::to_string(counter.fetch_add(1));
  return (p.parent_path() / name).string();
}

bool IsTemporaryArtifactName(const std::string& file_name) {
  static const std::regex pattern(R"(\..+\.tmp\.[0-9]+\.[0-9]+)");
  return std::regex_match(file_name, pattern);
}

void PublishFile(const std::string& temp, const std::string& path) {
  Fsync(temp, O_RDWR, path);
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    throw InputError(path, "cannot rename " + temp + " onto it: " + reason,
                     "Check that the folder is writable and that " + path + " is not a folder");
  }
  Fsync(Folder(path), O_RDONLY | O_DIRECTORY, path);
}

}  // namespace aeroid
