// Implementation of the shared test helpers (see test_support.h).
#include "support/test_support.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace aeroid::testing {
namespace fs = std::filesystem;

std::string SharedDir() {
  if (const char* env = std::getenv("AEROID_SHARED")) return env;
  return AEROID_SHARED_DIR_DEFAULT;
}

std::string SharedPath(const std::string& relative) { return SharedDir() + "/" + relative; }

std::string SourcePath(const std::string& relative) {
  return std::string(AEROID_SOURCE_DIR) + "/" + relative;
}

std::string ScratchDir() {
  const char* base_env = std::getenv("AEROID_TEST_TMP");
  fs::path base = base_env ? fs::path(base_env) : fs::temp_directory_path() / "aeroid-tests";
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "unnamed";
  for (char& c : name)
    if (c == '/') c = '_';
  fs::path dir = base / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

std::string ReadFileOrEmpty(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ADD_FAILURE() << "cannot read " << path;
    return "";
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace aeroid::testing
