// What a mesh file declares, checked against what it holds before Assimp sees it: the element
// counts of OFF and PLY headers and the lengths of PLY lists, so that a small file cannot make the
// reader allocate gigabytes; and the text encodings the readers cannot read.
#pragma once

#include <string>

namespace atlas {

/// Throws MeshError for a file that starts with a UTF-16 byte-order mark, or (for the text formats
/// OBJ and OFF) holds NUL bytes in its first line: UTF-16 or binary data, not text.
void check_text_encoding(const std::string& path, const std::string& head, bool text_format);

/// The OFF grammar's header of `text` (comments removed): the keyword ([ST][C][N][4][n]OFF), then
/// the vertex and face counts on the same line or the next; throws MeshError naming the counts when
/// they exceed what `bytes` bytes could hold (a vertex takes at least 6, a face at least 8).
void check_off_counts(const std::string& path, const std::string& text, size_t bytes);

/// A PLY file's header and body: the "ply" magic, the header's lines (format, element, property
/// as the grammar writes them, and end_header alone on its line), every element count against the body's size, and (by walking the
/// body, ASCII or binary) every list length against the bytes that remain. Throws MeshError naming
/// the element, the declared count and what is there.
void check_ply_sizes(const std::string& path, const std::string& bytes);

}  // namespace atlas
