// SHA-256 over OpenSSL's EVP interface (see sha256.h).
#include "core/sha256.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include <openssl/evp.h>

#include "core/error.h"

namespace aeroid {
namespace {
struct MdCtxDeleter {
  void operator()(EVP_MD_CTX* c) const { EVP_MD_CTX_free(c); }
};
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
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned n = 0;
  AEROID_CHECK(EVP_Digest(bytes.data(), bytes.size(), digest, &n, EVP_sha256(), nullptr) == 1);
  return Hex(digest, n);
}

std::string Sha256OfFile(const std::string& path) {
  std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f)
    throw InputError(path, std::string("cannot open file: ") + std::strerror(errno),
                     "Check the path and its permissions");
  std::unique_ptr<EVP_MD_CTX, MdCtxDeleter> ctx(EVP_MD_CTX_new());
  AEROID_CHECK(ctx && EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) == 1);
  std::vector<char> buf(1 << 16);
  size_t got;
  while ((got = std::fread(buf.data(), 1, buf.size(), f.get())) > 0)
    AEROID_CHECK(EVP_DigestUpdate(ctx.get(), buf.data(), got) == 1);
  if (std::ferror(f.get())) throw InputError(path, "read error while hashing", "Check the disk");
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned n = 0;
  AEROID_CHECK(EVP_DigestFinal_ex(ctx.get(), digest, &n) == 1);
  return Hex(digest, n);
}

}  // namespace aeroid
