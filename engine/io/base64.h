// Base64, as data URIs carry a glTF's buffers inline (RFC 4648, from OpenSSL).
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace atlas {

/// The bytes that the base64 text `text` encodes, or nothing when it is not base64.
std::optional<std::string> base64_decode(std::string_view text);

}  // namespace atlas
