# Files: read only when regular and only inside their mesh's folder, written whole (temporary
# name, then rename), content hashes, base64, and text made safe for messages and JSON.
atlas_library(atlas_io write_atomic.cpp append_lines.cpp sha256.cpp read_json.cpp regular_file.cpp confined_path.cpp
              text_excerpt.cpp base64.cpp json_text.cpp number_text.cpp)
target_link_libraries(atlas_io PUBLIC nlohmann_json::nlohmann_json PRIVATE OpenSSL::Crypto)
atlas_sanitized(atlas_io)
