// Helpers shared by the tests: where ../shared is, a fresh scratch folder per
// test, and a skip for tests that need real data that is absent.
//   AEROID_REQUIRE_SHARED_FILE(path, "data/flight/hfb320/hfb320_1_10.asc");
#pragma once

#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace aeroid::testing {

// The shared folder: $AEROID_SHARED if set, else the one configured at build
// time (../shared beside the checkout).
std::string SharedDir();
// SharedDir() + "/" + relative.
std::string SharedPath(const std::string& relative);
// The source tree (for schemas/, examples/ ...).
std::string SourcePath(const std::string& relative);
// An empty folder unique to the running test; created fresh on every call.
std::string ScratchDir();
// Reads a whole file (test helper; aborts the test on failure via ADD_FAILURE).
std::string ReadFileOrEmpty(const std::string& path);

}  // namespace aeroid::testing

// Sets `var` to the shared file's path, or skips the test saying what is absent.
#define AEROID_REQUIRE_SHARED_FILE(var, relative)                                        \
  std::string var = ::aeroid::testing::SharedPath(relative);                             \
  if (!std::ifstream(var).good()) {                                                      \
    GTEST_SKIP() << "shared data absent: " << var << " (set AEROID_SHARED to the shared" \
                 << " folder to run this test)";                                         \
  }
