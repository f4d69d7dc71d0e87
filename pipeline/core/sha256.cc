// SHA-256 over OpenSSL's one-algorithm functions (see sha256.h). They are
// deprecated in OpenSSL 3 in favour of EVP, but EVP's first digest loads the
// configuration file and initialises the provider machinery: about 9 M
// instructions and a file read, a tenth of the HFB-320 estimate's whole
// process, for the same assembly block function.
#define OPENSSL_SUPPRESS_DEPRECATED
#include "core/sha256.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include <openssl/sha.h>

#include "core/error.h"

namespace aeroid {
namespace {
std::string Hex(const unsigned char* d, unsigned n) {
  static const char* digits = "0123456789abcdef";
  std::string s(2 * n, '0');
  for (unsigned i = 0; i < n; ++i) {
    s[2 * i] = digits[d[i] >> 4];
    s[2 * i + 1] = digits[d[i] & 15];
  }
  return s;
}
}  // namespace

std::string Sha256Hex(std::string_view bytes) {
  unsigned char digest[SHA256_DIGEST_LENGTH];
  SHA256_CTX ctx;
  AEROID_CHECK(SHA256_Init(&ctx) == 1);
  AEROID_CHECK(SHA256_Update(&ctx, bytes.data(), bytes.size()) == 1);
  AEROID_CHECK(SHA256_Final(digest, &ctx) == 1);
  return Hex(digest, SHA256_DIGEST_LENGTH);
}

std::string Sha256OfFile(const std::string& path) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f)
    throw InputError(path, std::string("cannot open file: ") + std::strerror(errno),
                     "Check the path and its permissions");
  SHA256_CTX ctx;
  AEROID_CHECK(SHA256_Init(&ctx) == 1);
  std::vector<char> buf(1 << 16);
  size_t got;
  while ((got = std::fread(buf.data(), 1, buf.size(), f.get())) > 0)
    AEROID_CHECK(SHA256_Update(&ctx, buf.data(), got) == 1);
  if (std::ferror(f.get())) throw InputError(path, "read error while hashing", "Check the disk");
  unsigned char digest[SHA256_DIGEST_LENGTH];
  AEROID_CHECK(SHA256_Final(digest, &ctx) == 1);
  return Hex(digest, SHA256_DIGEST_LENGTH);
}

}  // namespace aeroid
