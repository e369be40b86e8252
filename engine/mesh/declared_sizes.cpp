#include "engine/mesh/declared_sizes.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string_view>
#include <vector>

#include "engine/io/text_excerpt.h"
#include "engine/mesh/mesh_error.h"

namespace atlas {
namespace {

std::string count_text(long double n) {
  std::ostringstream s;
  s.precision(0);
  s << std::fixed << n;
  return s.str();
}

/// One PLY property: a scalar of `size` bytes, or a list with a count of `count_size` bytes.
struct PlyProperty {
  bool list = false;
  int size = 0, count_size = 0;
};

struct PlyElement {
  std::string name;
  int line = 0;  ///< of the header, where it is declared
  long double count = 0;
  std::vector<PlyProperty> properties;
};

int ply_type_size(const std::string& t) {
  if (t == "char" || t == "int8" || t == "uchar" || t == "uint8") return 1;
  if (t == "short" || t == "int16" || t == "ushort" || t == "uint16") return 2;
  if (t == "int" || t == "int32" || t == "uint" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

/// An unsigned list count of `size` bytes at p (little or big endian).
uint64_t read_count(const unsigned char* p, int size, bool big_endian) {
  uint64_t v = 0;
  for (int i = 0; i < size; ++i) v |= uint64_t(p[big_endian ? i : size - 1 - i]) << (8 * (size - 1 - i));
  return v;
}

}  // namespace

void check_text_encoding(const std::string& path, const std::string& head, bool text_format) {
  if (head.size() >= 2 && ((uint8_t(head[0]) == 0xFF && uint8_t(head[1]) == 0xFE) ||
                           (uint8_t(head[0]) == 0xFE && uint8_t(head[1]) == 0xFF)))
    throw MeshError(path, "is UTF-16 text (it starts with a UTF-16 byte-order mark); save it as UTF-8 or ASCII");
  if (!text_format) return;
  const size_t line_end = std::min(head.find('\n'), head.size());
  if (std::memchr(head.data(), '\0', line_end) != nullptr)
    throw MeshError(path, "holds NUL bytes in its first line: UTF-16 or binary data, not a text mesh file");
}

void check_off_counts(const std::string& path, const std::string& text, size_t bytes) {
  // The first non-blank line holds the keyword; Assimp reads any line that starts with "OFF" (or a
  // prefixed form) as one, whatever follows ("OFF35" too, found by fuzzing), and takes the counts
  // from the keyword's line or the next. Every reading of the counts is checked.
  std::istringstream in(text);
  std::string first, second;
  auto blank = [](const std::string& line) { return line.find_first_not_of(" \t\r") == std::string::npos; };
  while (std::getline(in, first) && blank(first)) {
  }
  while (std::getline(in, second) && blank(second)) {
  }
  std::istringstream head(first);
  std::string keyword;
  if (!(head >> keyword) || keyword.find("OFF") == std::string::npos) return;
  if (first.find("BINARY") != std::string::npos) return;
  auto check = [&](const char* what, long double n, long double min_bytes) {
    if (n * min_bytes > static_cast<long double>(bytes))
      throw MeshError(path, "header declares " + count_text(n) + " " + what + " but the file has only " +
                                std::to_string(bytes) + " bytes (truncated or corrupt)");
  };
  // The leading digits of the first two words, as Assimp's integer reader takes them ("60.5" is 60,
  // found by fuzzing); a word that does not start with a digit is not a count.
  auto counts_in = [&](std::istream& line) {
    std::string a, b;
    if (!(line >> a >> b)) return;
    const size_t da = a.find_first_not_of("0123456789"), db = b.find_first_not_of("0123456789");
    if (da == 0 || db == 0) return;
    check("vertices", std::strtold(a.substr(0, da).c_str(), nullptr), 6);  // "0 0 0\n"
    check("faces", std::strtold(b.substr(0, db).c_str(), nullptr), 8);     // "3 0 1 2\n"
  };
  const std::string glued = keyword.substr(keyword.find("OFF") + 3);  // "OFF35": Assimp may read 35
  if (!glued.empty() && glued.find_first_not_of("0123456789") == std::string::npos) {
    std::istringstream line(glued + " " + first.substr(first.find(keyword) + keyword.size()));
    counts_in(line);
  }
  if (keyword.find('n') != std::string::npos) {  // nOFF: the dimension comes before the counts
    std::string dimension;
    head >> dimension;
  }
  counts_in(head);
  std::istringstream next(second);
  counts_in(next);
}

namespace {

/// A PLY file's header as read: its format, its elements, and where its body starts.
struct PlyHeader {
  std::string format = "ascii";
  std::vector<PlyElement> elements;
  size_t body = 0;
};

/// The "ply" magic and the end_header line, which must be just that: Assimp takes a .ply file
/// whatever its first bytes and loops forever on some ("plY"), and on a header that never ends, or
/// ends in "end_header" with more on its line (all found by fuzzing). Returns where end_header's
/// line starts and where the body starts.
std::pair<size_t, size_t> ply_header_bounds(const std::string& path, const std::string& bytes) {
  if (bytes.rfind("ply", 0) != 0) throw MeshError(path, "is not a PLY file: it does not start with 'ply'");
  const size_t magic_end = bytes.find('\n');
  if (bytes.substr(0, magic_end).find_first_not_of(" \t\r", 3) != std::string::npos)  // "plyply": a bad free in Assimp
    throw MeshError(path, "is not a PLY file: its first line is not 'ply'");
  const size_t at = bytes.find("\nend_header");
  if (at == std::string::npos) throw MeshError(path, "PLY header has no end_header line (truncated or corrupt)");
  const size_t header_end = at + 1;
  size_t body = bytes.find('\n', header_end);
  body = body == std::string::npos ? bytes.size() : body + 1;
  const std::string end_line = bytes.substr(header_end, body - header_end);
  if (end_line.find_first_not_of(" \t\r\n", 10) != std::string::npos)
    throw MeshError(path, "PLY header ends in " +
                              quoted_excerpt(end_line.substr(0, end_line.find_last_not_of(" \t\r\n") + 1), 40) +
                              ", not 'end_header'");
  return {header_end, body};
}

/// The header's lines, read strictly: Assimp's reader loops forever on some malformed lines (an
/// element without a count, found by fuzzing), so every line must be one the PLY grammar allows.
PlyHeader read_ply_header(const std::string& path, const std::string& bytes) {
  const auto [header_end, body] = ply_header_bounds(path, bytes);
  PlyHeader h;
  h.body = body;
  std::istringstream header(bytes.substr(0, header_end));
  int line_number = 0;
  auto bad = [&](const std::string& what) {
    throw MeshError(path, "PLY header line " + std::to_string(line_number) + ": " + what);
  };
  bool has_format = false;
  for (std::string line; std::getline(header, line);) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // Control bytes in a header line (NUL, 0x1f, DEL): Assimp corrupted its heap on such a header
    // (found by fuzzing, tests/fuzz/findings/ply-unknown-header-lines.ply).
    for (const unsigned char c : line)
      if ((c < 0x20 && c != '\t') || c == 0x7f) {
        char code[8];
        std::snprintf(code, sizeof code, "0x%02x", c);
        bad(std::string("has the control byte ") + code + "; a PLY header is text");
      }
    std::istringstream ls(line);
    std::string word;
    if (!(ls >> word) || line_number == 1) continue;  // "ply"
    std::vector<std::string> rest;
    for (std::string w; ls >> w;) rest.push_back(w);
    if (word == "comment" || word == "obj_info") continue;
    if (word != "format" && !has_format)
      bad(quoted_excerpt(line, 40) + " comes before the format line; a PLY header's second line is 'format ...'");
    if (word == "format") {
      has_format = true;
      if (rest.size() != 2 ||
          (rest[0] != "ascii" && rest[0] != "binary_little_endian" && rest[0] != "binary_big_endian"))
        bad(quoted_excerpt(line, 40) + " is not 'format ascii|binary_little_endian|binary_big_endian VERSION'");
      h.format = rest[0];
    } else if (word == "element") {
      if (rest.size() != 2 || rest[1].find_first_not_of("0123456789") != std::string::npos)
        bad(quoted_excerpt(line, 40) + " is not 'element NAME COUNT' with a whole-number count");
      // A name declared twice: after a second 'vertex' element Assimp corrupted its heap and the
      // process aborted (found by fuzzing, tests/fuzz/findings/ply-vertex-element-twice.ply).
      for (const PlyElement& seen : h.elements)
        if (seen.name == rest[0])
          bad("element " + quoted_excerpt(rest[0]) + " is declared again (first on line " + std::to_string(seen.line) +
              "); a PLY header declares each element once");
      PlyElement e;
      e.name = rest[0];
      e.line = line_number;
      e.count = std::strtold(rest[1].c_str(), nullptr);
      h.elements.push_back(e);
    } else if (word == "property") {
      if (h.elements.empty()) bad("a property before any element");
      PlyProperty p;
      if (!rest.empty() && rest[0] == "list") {
        if (rest.size() != 4) bad(quoted_excerpt(line, 40) + " is not 'property list COUNT_TYPE ITEM_TYPE NAME'");
        p.list = true;
        p.count_size = ply_type_size(rest[1]);
        p.size = ply_type_size(rest[2]);
        if (p.count_size == 0 || p.size == 0) bad("unknown type in " + quoted_excerpt(line, 40));
        if (rest[1] == "float" || rest[1] == "float32" || rest[1] == "double" || rest[1] == "float64")
          bad("a list count of floating type in " + quoted_excerpt(line, 40));
      } else {
        if (rest.size() != 2) bad(quoted_excerpt(line, 40) + " is not 'property TYPE NAME'");
        p.size = ply_type_size(rest[0]);
        if (p.size == 0) bad("unknown type " + quoted_excerpt(rest[0]));
      }
      h.elements.back().properties.push_back(p);
    }  // other lines (e.g. a comment without its keyword, as some exporters write) are skipped, as Assimp skips them
  }
  if (!has_format) throw MeshError(path, "PLY header has no format line");
  if (std::none_of(h.elements.begin(), h.elements.end(), [](const PlyElement& e) { return e.name == "vertex"; }))
    throw MeshError(path, "PLY header declares no 'vertex' element");
  return h;
}

/// An ASCII body is text: after a control byte in a face line Assimp's triangulation asserts and
/// aborts the process (found by fuzzing, tests/fuzz/findings/ply-ascii-body-with-control-bytes.ply).
void check_ply_ascii_text(const std::string& path, const std::string& bytes, size_t body) {
  int body_line = 1;
  for (size_t i = body; i < bytes.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(bytes[i]);
    if (c == '\n') ++body_line;
    if ((c < 0x20 && !std::isspace(c)) || c == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "0x%02x", c);
      throw MeshError(path, std::string("ASCII PLY body line ") + std::to_string(body_line) + " has the control byte " +
                                code + "; an ASCII body is text");
    }
  }
}

/// Every element's count against the bytes its smallest record takes.
void check_ply_counts(const std::string& path, const PlyHeader& h, size_t available) {
  const bool binary = h.format != "ascii";
  for (const PlyElement& e : h.elements) {
    size_t min_each = 0;
    for (const PlyProperty& p : e.properties) min_each += binary ? size_t(p.list ? p.count_size : p.size) : 2;
    if (e.count < 0 || e.count * std::max<size_t>(min_each, 1) > static_cast<long double>(available))
      throw MeshError(path, "header declares " + count_text(e.count) + " " + quoted_excerpt(e.name) +
                                " elements but the body has only " + std::to_string(available) +
                                " bytes (truncated or corrupt)");
  }
}

/// The body walked element by element: each list's length against what remains. ASCII is read as
/// Assimp reads it, one element per line.
void walk_ply_body(const std::string& path, const std::string& bytes, const PlyHeader& h) {
  const bool binary = h.format != "ascii";
  const bool big_endian = h.format == "binary_big_endian";
  size_t at = h.body, line_end = bytes.size();
  const unsigned char* data = reinterpret_cast<const unsigned char*>(bytes.data());
  auto skip_token = [&]() {  // the next word of the line: its extent [start, at)
    while (at < line_end && std::isspace(data[at])) ++at;
    const size_t start = at;
    while (at < line_end && !std::isspace(data[at])) ++at;
    return start;
  };
  for (const PlyElement& e : h.elements) {
    for (long long i = 0; i < static_cast<long long>(e.count); ++i) {
      if (!binary) {  // the element's line: the next one that is not blank
        while (at < bytes.size() && std::isspace(data[at])) ++at;
        const size_t nl = bytes.find('\n', at);
        line_end = nl == std::string::npos ? bytes.size() : nl;
      }
      for (const PlyProperty& p : e.properties) {
        if (!p.list) {
          if (binary)
            at += size_t(p.size);
          else
            skip_token();
          continue;
        }
        long double n = 0;
        if (binary) {
          if (at + size_t(p.count_size) > bytes.size()) break;
          n = static_cast<long double>(read_count(data + at, p.count_size, big_endian));
          at += size_t(p.count_size);
        } else {
          const size_t start = skip_token();
          n = start == at ? 0 : std::strtold(bytes.substr(start, at - start).c_str(), nullptr);
        }
        // Assimp aborts the process (an assertion in its triangulation) on a face of fewer than 3
        // corners (found by fuzzing), so such a face is refused here.
        if (e.name == "face" && !(n >= 3))
          throw MeshError(path, "'face' element " + std::to_string(i) + " lists " + count_text(n) +
                                    " corners; a face needs at least 3");
        const size_t remain = at < bytes.size() ? bytes.size() - at : 0;
        const long double need = n * (binary ? p.size : 2);
        if (n < 0 || need > static_cast<long double>(remain) + (binary ? 0 : 1))
          throw MeshError(path, quoted_excerpt(e.name) + " element " + std::to_string(i) + " declares a list of " +
                                    count_text(n) + " items but only " + std::to_string(remain) +
                                    " bytes remain (corrupt)");
        if (binary)
          at += size_t(n) * size_t(p.size);
        else
          for (long long k = 0; k < static_cast<long long>(n); ++k) skip_token();
      }
      if (!binary) at = line_end;
      if (at > bytes.size()) return;  // truncated: Assimp reports it
    }
  }
}

}  // namespace

void check_ply_sizes(const std::string& path, const std::string& bytes) {
  const PlyHeader h = read_ply_header(path, bytes);
  if (h.format == "ascii") check_ply_ascii_text(path, bytes, h.body);
  check_ply_counts(path, h, bytes.size() - h.body);
  walk_ply_body(path, bytes, h);
}

}  // namespace atlas

namespace atlas {
namespace {

/// The lines of `text` as Assimp's line reader returns them: a run of line ends (CR, LF, both, or
/// several) separates two lines, so empty lines are skipped, while lines of only spaces count.
std::vector<std::string_view> off_lines(std::string_view text) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < text.size() && (text[i] == '\n' || text[i] == '\r')) ++i;
  while (i < text.size()) {
    const size_t end = std::min(text.find_first_of("\r\n", i), text.size());
    out.push_back(text.substr(i, end - i));
    i = end;
    while (i < text.size() && (text[i] == '\n' || text[i] == '\r')) ++i;
  }
  return out;
}

/// The whitespace-separated words of a line.
std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

bool all_digits(std::string_view w) {
  return !w.empty() && w.find_first_not_of("0123456789") == std::string_view::npos;
}

}  // namespace

void check_off_faces(const std::string& path, const std::string& text) {
  const std::vector<std::string_view> lines = off_lines(text);
  if (lines.empty()) return;
  // The keyword ([ST][C][N][4][n]OFF), then the counts on its line or the next (after nOFF's dimension).
  std::vector<std::string_view> head = words(lines[0]);
  if (head.empty() || head[0].find("OFF") == std::string_view::npos ||
      lines[0].find("BINARY") != std::string_view::npos)
    return;
  size_t at = 1;
  if (head[0].find('n') != std::string_view::npos && head.size() > 1) head.erase(head.begin() + 1);
  std::vector<std::string_view> counts(head.begin() + 1, head.end());
  if (counts.size() < 2 && at < lines.size()) counts = words(lines[at++]);
  if (counts.size() < 2 || !all_digits(counts[0]) || !all_digits(counts[1]) || counts[0].size() > 9 ||
      counts[1].size() > 9)
    return;  // no counts to walk by: check_off_counts and Assimp decide
  const uint64_t vertices = std::stoull(std::string(counts[0])), faces = std::stoull(std::string(counts[1]));
  const size_t first_face = at + static_cast<size_t>(vertices);
  for (uint64_t f = 0; f < faces && first_face + f < lines.size(); ++f) {
    const std::vector<std::string_view> w = words(lines[first_face + static_cast<size_t>(f)]);
    const std::string face = "face " + std::to_string(f + 1);
    if (w.empty() || !all_digits(w[0]))
      throw MeshError(path, face + " does not start with its number of corners (" +
                                quoted_excerpt(w.empty() ? std::string_view() : w[0]) + ")");
    const uint64_t corners = w[0].size() > 9 ? UINT64_MAX : std::stoull(std::string(w[0]));
    if (corners == 0 || corners > 9)
      throw MeshError(path, face + " has " + (corners == UINT64_MAX ? std::string(w[0]) : std::to_string(corners)) +
                                " corners; the OFF reader takes 1 to 9 and would drop it (triangulate the polygons)");
    if (w.size() < corners + 1)
      throw MeshError(
          path, face + " lists " + std::to_string(w.size() - 1) + " of its " + std::to_string(corners) + " corners");
    for (uint64_t k = 1; k <= corners; ++k) {
      const std::string_view c = w[static_cast<size_t>(k)];
      if (!all_digits(c))
        throw MeshError(path,
                        face + ": corner " + std::to_string(k) + " (" + quoted_excerpt(c) + ") is not a vertex index");
      if (c.size() > 9 || std::stoull(std::string(c)) >= vertices)
        throw MeshError(path, face + " refers to vertex " + std::string(c.substr(0, 24)) + " but " +
                                  std::to_string(vertices) + " are defined (indices count from 0)");
    }
  }
}

void check_stl_sizes(const std::string& path, const std::string& bytes) {
  // Assimp reads a file as binary STL when its size is exactly an 84-byte header (with the triangle
  // count at byte 80) and 50 bytes per triangle, else as ASCII STL when it starts with "solid".
  uint64_t triangles = 0;
  if (bytes.size() >= 84)
    triangles = uint32_t(uint8_t(bytes[80])) | uint32_t(uint8_t(bytes[81])) << 8 | uint32_t(uint8_t(bytes[82])) << 16 |
                uint32_t(uint8_t(bytes[83])) << 24;
  const uint64_t need = 84 + 50 * triangles;
  if (bytes.size() >= 84 && need == bytes.size()) {
    if (triangles == 0) throw MeshError(path, "binary STL declares 0 triangles");
    return;
  }
  const size_t start = bytes.find_first_not_of(" \t\r\n");
  if (start != std::string::npos && bytes.compare(start, 5, "solid") == 0) {
    if (bytes.find("facet", start) == std::string::npos)
      throw MeshError(path, "starts with 'solid' as ASCII STL does, but holds no facet");
    return;
  }
  if (bytes.size() < 84)
    throw MeshError(path,
                    "is neither ASCII STL (text starting with 'solid') nor binary STL (an 84-byte header with "
                    "the triangle count, then 50 bytes per triangle): it has " +
                        std::to_string(bytes.size()) + " bytes");
  throw MeshError(path, "binary STL declares " + std::to_string(triangles) + " triangles, which take " +
                            std::to_string(need) + " bytes, but the file has " + std::to_string(bytes.size()) +
                            " (truncated or corrupt)");
}

}  // namespace atlas
