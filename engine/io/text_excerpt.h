// Text from a file, made safe to quote in a message: valid UTF-8, printable, and short. A message
// that quoted a token in full would hand the bytes of any file a symbolic link points at back to
// whoever reads the message.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace atlas {

/// `text` with each byte that is not part of valid UTF-8 replaced by U+FFFD.
std::string valid_utf8(std::string_view text);

/// Whether `text` is valid UTF-8 throughout.
bool is_valid_utf8(std::string_view text);

/// At most `limit` characters of `text`, quoted ('...'), with control characters and bytes that are
/// not valid UTF-8 written as \xNN and a cut marked by "...".
std::string quoted_excerpt(std::string_view text, size_t limit = 24);

}  // namespace atlas
