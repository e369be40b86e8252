// What a mesh file declares, checked against what it holds before Assimp sees it: the element
// counts of OFF and PLY headers, the lengths of PLY lists and STL's triangle count, so that a small
// file cannot make the reader allocate gigabytes; OFF's face indices, which the reader would clamp
// silently; and the text encodings the readers cannot read.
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
/// as the grammar writes them, and end_header alone on its line), every element count against the body's size, and (by
/// walking the body, ASCII or binary) every list length against the bytes that remain. Throws MeshError naming the
/// element, the declared count and what is there.
void check_ply_sizes(const std::string& path, const std::string& bytes);

/// The face lines of an OFF text (comments removed), read as Assimp's OFF reader finds them: each
/// must give 1 to 9 corners (the reader drops a larger face without a word) and only indices of
/// declared vertices (the reader clamps the others to the last vertex). Throws MeshError naming the
/// face and the index.
void check_off_faces(const std::string& path, const std::string& text);

/// An STL file's form: ASCII ("solid" and facets), or binary with a triangle count that its bytes
/// can hold (50 bytes each after an 84-byte header). Throws MeshError saying which it is not.
void check_stl_sizes(const std::string& path, const std::string& bytes);

}  // namespace atlas
