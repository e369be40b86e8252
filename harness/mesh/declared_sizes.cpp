#include "mesh/declared_sizes.h"

#include <cctype>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <vector>

#include "mesh/mesh_error.h"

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
  std::istringstream in(text);
  std::string keyword;
  if (!(in >> keyword)) return;
  // [ST][C][N][4][n]OFF, possibly with the counts glued on ("OFF8 4 0" does not occur; "OFF" then counts)
  if (keyword.size() < 3 || keyword.compare(keyword.size() - 3, 3, "OFF") != 0) return;
  if (keyword.find("BINARY") != std::string::npos) return;
  if (keyword.find('n') != std::string::npos) {  // nOFF: the dimension comes first
    long double dimension = 0;
    in >> dimension;
  }
  std::string rest;
  std::getline(in, rest);
  if (rest.find("BINARY") != std::string::npos) return;
  std::istringstream counts(rest.find_first_not_of(" \t\r") == std::string::npos ? std::string() : rest);
  long double nv = -1, nf = -1;
  if (!(counts >> nv >> nf)) {
    if (!(in >> nv >> nf)) return;  // no counts: Assimp's own error names it
  }
  auto check = [&](const char* what, long double n, long double min_bytes) {
    if (n < 0 || n * min_bytes > static_cast<long double>(bytes))
      throw MeshError(path, "header declares " + count_text(n) + " " + what + " but the file has only " +
                                std::to_string(bytes) + " bytes (truncated or corrupt)");
  };
  check("vertices", nv, 6);  // "0 0 0\n"
  check("faces", nf, 8);     // "3 0 1 2\n"
}

void check_ply_sizes(const std::string& path, const std::string& bytes) {
  const size_t header_end = bytes.find("end_header");
  if (bytes.rfind("ply", 0) != 0 || header_end == std::string::npos) return;  // Assimp names what is wrong
  size_t body = bytes.find('\n', header_end);
  body = body == std::string::npos ? bytes.size() : body + 1;
  std::istringstream header(bytes.substr(0, header_end));
  std::vector<PlyElement> elements;
  std::string format = "ascii";
  for (std::string line; std::getline(header, line);) {
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "format") {
      ls >> format;
    } else if (word == "element") {
      PlyElement e;
      ls >> e.name >> e.count;
      elements.push_back(e);
    } else if (word == "property" && !elements.empty()) {
      std::string type;
      ls >> type;
      PlyProperty p;
      if (type == "list") {
        std::string count_type, item_type;
        ls >> count_type >> item_type;
        p.list = true;
        p.count_size = ply_type_size(count_type);
        p.size = ply_type_size(item_type);
      } else {
        p.size = ply_type_size(type);
      }
      if (p.size == 0 || (p.list && p.count_size == 0)) return;  // an unknown type: Assimp's error names it
      elements.back().properties.push_back(p);
    }
  }
  const size_t available = bytes.size() - body;
  const bool binary = format != "ascii";
  const bool big_endian = format == "binary_big_endian";
  for (const PlyElement& e : elements) {
    size_t min_each = 0;
    for (const PlyProperty& p : e.properties) min_each += binary ? size_t(p.list ? p.count_size : p.size) : 2;
    if (e.count < 0 || e.count * std::max<size_t>(min_each, 1) > static_cast<long double>(available))
      throw MeshError(path, "header declares " + count_text(e.count) + " '" + e.name + "' elements but the body has only " +
                                std::to_string(available) + " bytes (truncated or corrupt)");
  }
  // Walk the body: each list's length against what remains.
  size_t at = body;
  const unsigned char* data = reinterpret_cast<const unsigned char*>(bytes.data());
  auto skip_token = [&]() {  // the next word's extent [start, at)
    while (at < bytes.size() && std::isspace(data[at])) ++at;
    const size_t start = at;
    while (at < bytes.size() && !std::isspace(data[at])) ++at;
    return start;
  };
  for (const PlyElement& e : elements) {
    for (long long i = 0; i < static_cast<long long>(e.count); ++i) {
      for (const PlyProperty& p : e.properties) {
        if (!p.list) {
          if (binary) at += size_t(p.size); else skip_token();
          continue;
        }
        long double n = 0;
        if (binary) {
          if (at + size_t(p.count_size) > bytes.size()) break;
          n = static_cast<long double>(read_count(data + at, p.count_size, big_endian));
          at += size_t(p.count_size);
        } else {
          const size_t start = skip_token();
          if (start == at) break;
          n = std::strtold(bytes.substr(start, at - start).c_str(), nullptr);
        }
        const size_t remain = at < bytes.size() ? bytes.size() - at : 0;
        const long double need = n * (binary ? p.size : 2);
        if (n < 0 || need > static_cast<long double>(remain) + (binary ? 0 : 1))
          throw MeshError(path, "'" + e.name + "' element " + std::to_string(i) + " declares a list of " + count_text(n) +
                                    " items but only " + std::to_string(remain) + " bytes remain (corrupt)");
        if (binary) at += size_t(n) * size_t(p.size); else for (long long k = 0; k < static_cast<long long>(n); ++k) skip_token();
      }
      if (at > bytes.size()) return;  // truncated: Assimp reports it
    }
  }
}

}  // namespace atlas
