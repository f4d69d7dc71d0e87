// Temporary names, fsync and rename for atomic artifact writes (see
// artifact_atomic.h).
#include "io/artifact_atomic.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <string_view>
#include <utility>

#include "core/error.h"

namespace aeroid {
namespace fs = std::filesystem;

namespace {
std::string Folder(const std::string& path) {
  fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? "." : parent.string();
}

// "" on success, else the reason.
std::string TryFsync(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return std::strerror(errno);
  std::string reason;
  if (::fsync(fd) != 0) reason = std::strerror(errno);
  ::close(fd);
  return reason;
}

// syncfs on the file system holding `folder`; "" on success.
std::string TrySyncfs(const std::string& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return std::strerror(errno);
  std::string reason;
  if (::syncfs(fd) != 0) reason = std::strerror(errno);
  ::close(fd);
  return reason;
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

namespace {
bool AllDigits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The writer's pid when `name` is TemporaryPathFor's ".<name>.tmp.<pid>.<n>"
// (<name> not empty), else -1. Matched by hand: compiling a std::regex took
// a tenth of a short stage's start-up.
long TemporaryWriterPid(std::string_view name) {
  const size_t last_dot = name.rfind('.');
  if (name.size() < 2 || name[0] != '.' || last_dot == std::string_view::npos) return -1;
  if (!AllDigits(name.substr(last_dot + 1))) return -1;
  const std::string_view head = name.substr(0, last_dot);  // .<name>.tmp.<pid>
  const size_t pid_dot = head.rfind('.');
  if (pid_dot == std::string_view::npos || !AllDigits(head.substr(pid_dot + 1))) return -1;
  const std::string_view stem = head.substr(0, pid_dot);  // .<name>.tmp
  constexpr std::string_view kTmp = ".tmp";
  if (stem.size() < kTmp.size() + 2 || stem.substr(stem.size() - kTmp.size()) != kTmp) return -1;
  const std::string_view pid = head.substr(pid_dot + 1);
  if (pid.size() > 18) return std::numeric_limits<long>::max();  // digits, but no pid
  return std::strtol(std::string(pid).c_str(), nullptr, 10);
}
}  // namespace

bool IsTemporaryArtifactName(const std::string& file_name) {
  return TemporaryWriterPid(file_name) >= 0;
}

int RemoveStaleTemporaries(const std::string& folder, fs::file_time_type run_start) {
  std::error_code ec;
  if (!fs::exists("/proc/self", ec)) return 0;  // cannot tell whether a writer runs
  fs::directory_iterator it(folder.empty() ? "." : folder, ec);
  if (ec) return 0;
  int removed = 0;
  for (const fs::directory_entry& e : it) {
    const std::string name = e.path().filename().string();
    const long pid = TemporaryWriterPid(name);
    if (pid < 0) continue;
    if (pid == static_cast<long>(::getpid())) continue;
    // The writer is gone when /proc has no such process (a reused pid keeps
    // the file: it is removed by a later run).
    if (fs::exists("/proc/" + std::to_string(pid), ec) || ec) continue;
    const fs::file_time_type written = fs::last_write_time(e.path(), ec);
    if (ec || written >= run_start) continue;
    if (fs::remove(e.path(), ec) && !ec) ++removed;
  }
  return removed;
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

PublishBatch::~PublishBatch() {
  std::error_code ignored;
  for (const auto& [temp, path] : pending_) fs::remove(temp, ignored);
}

void PublishBatch::Add(std::string temp, std::string path) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_.emplace_back(std::move(temp), std::move(path));
}

size_t PublishBatch::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return pending_.size();
}

std::vector<PublishBatch::Failure> PublishBatch::PublishAll() {
  std::vector<std::pair<std::string, std::string>> files;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    files.swap(pending_);
  }
  std::vector<Failure> failures;
  std::error_code ignored;
  auto fail = [&](const std::pair<std::string, std::string>& f, const std::string& reason) {
    fs::remove(f.first, ignored);
    failures.push_back({f.second, reason});
  };
  // 1. Make the contents durable: one syncfs per folder (normally one); where
  //    it is not available or fails, fsync each file of that folder.
  std::map<std::string, std::vector<size_t>> by_folder;
  for (size_t i = 0; i < files.size(); ++i) by_folder[Folder(files[i].second)].push_back(i);
  std::vector<bool> durable(files.size(), true);
  for (const auto& [folder, members] : by_folder) {
    if (TrySyncfs(folder).empty()) continue;
    for (size_t i : members) {
      const std::string reason = TryFsync(files[i].first, O_RDWR);
      if (!reason.empty()) {
        fail(files[i], "cannot flush " + files[i].first + " to disk: " + reason +
                           ". Check the disk and file system");
        durable[i] = false;
      }
    }
  }
  // 2. Rename into place, in the order added.
  std::vector<bool> renamed(files.size(), false);
  std::map<std::string, bool> renamed_into;
  for (size_t i = 0; i < files.size(); ++i) {
    if (!durable[i]) continue;
    if (std::rename(files[i].first.c_str(), files[i].second.c_str()) != 0) {
      fail(files[i], "cannot rename " + files[i].first + " onto it: " + std::strerror(errno) +
                         ". Check that the folder is writable and that " + files[i].second +
                         " is not a folder");
      continue;
    }
    renamed[i] = true;
    renamed_into[Folder(files[i].second)] = true;
  }
  // 3. Make the renames durable: one fsync per folder.
  for (const auto& [folder, unused] : renamed_into) {
    const std::string reason = TryFsync(folder, O_RDONLY | O_DIRECTORY);
    if (reason.empty()) continue;
    for (size_t i : by_folder[folder])
      if (renamed[i])
        failures.push_back({files[i].second,
                            "was renamed into place but its folder could not "
                            "be flushed to disk: " +
                                reason + ". Check the disk and file system"});
  }
  return failures;
}

}  // namespace aeroid
