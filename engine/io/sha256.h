// Content hashes for provenance and the results store's item keys (SHA-256, from OpenSSL).
#pragma once

#include <string>
#include <string_view>

namespace atlas {

/// The SHA-256 of `bytes` as 64 lower-case hex digits.
std::string sha256_hex(std::string_view bytes);

/// The SHA-256 of the file at `path`. Throws std::runtime_error naming the file when it cannot be read.
std::string sha256_file(const std::string& path);

}  // namespace atlas
