#include "engine/io/json_text.h"

#include "engine/io/sha256.h"

namespace atlas {

std::string json_sha256(const nlohmann::json& doc) { return sha256_hex(json_text(doc, -1)); }

}  // namespace atlas
