// SHA-256 against the FIPS 180-2 test vectors.
#include "core/sha256.h"

#include <fstream>

#include <gtest/gtest.h>

#include "core/error.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

TEST(Sha256, MatchesTheFipsTestVectors) {
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Sha256, HashesAFileLikeItsBytes) {
  std::string path = testing::ScratchDir() + "/a.txt";
  std::ofstream(path) << "abc";
  EXPECT_EQ(Sha256OfFile(path), Sha256Hex("abc"));
  EXPECT_THROW(Sha256OfFile(path + ".missing"), InputError);
}

}  // namespace
}  // namespace aeroid
