// SHA-256 of files and byte strings (OpenSSL), as lowercase hex. Used for the
// input hashes that every artifact carries in its provenance.
#pragma once

#include <string>
#include <string_view>

namespace aeroid {

std::string Sha256Hex(std::string_view bytes);

// Hash of a file's content; throws InputError naming the file if it cannot be read.
std::string Sha256OfFile(const std::string& path);

}  // namespace aeroid
