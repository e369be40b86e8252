#include "engine/mesh/load_obj.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/io/confined_path.h"
#include "engine/io/file_error.h"
#include "engine/io/regular_file.h"
#include "engine/io/text_excerpt.h"
#include "engine/mesh/mesh_error.h"

namespace atlas {
namespace {

// A 1-based (or negative, relative) OBJ index to 0-based, or -1 when out of range.
long resolve(long index, size_t count) {
  if (index > 0 && static_cast<size_t>(index) <= count) return index - 1;
  if (index < 0 && static_cast<size_t>(-index) <= count) return static_cast<long>(count) + index;
  return -1;
}

/// The rest of a statement after its keyword, trimmed (file names may hold spaces).
std::string rest_of(std::istringstream& ls) {
  std::string rest;
  std::getline(ls, rest);
  const size_t a = rest.find_first_not_of(" \t"), b = rest.find_last_not_of(" \t");
  return a == std::string::npos ? std::string() : rest.substr(a, b - a + 1);
}

/// The path of `name` as written in `file`, relative to file's folder.
std::string beside(const std::string& file, const std::string& name) {
  return (std::filesystem::path(folder_of(file)) / name).lexically_normal().string();
}

/// A material's texture `map`, resolved inside the folder of its library `mtl` (itself inside the
/// OBJ's); a missing one is kept as its path, so the renderer's warning names it.
std::string texture_path(const std::string& obj, const std::string& mtl, const std::string& map) {
  try {
    const std::string found = resolve_reference(mtl, map, "map_Kd", IfMissing::kAllow);
    return found.empty() ? beside(mtl, map) : found;
  } catch (const FileError& e) {
    throw MeshError(obj, e.what());
  }
}

/// The diffuse texture of material `name` (the first material when empty) in the MTL file of
/// `obj`'s `mtllib` statement, resolved inside the OBJ's folder; "" when the library or the map is
/// missing (the renderer warns). Throws MeshError for a reference that leaves the folder or names
/// something other than a regular file.
std::string diffuse_map(const std::string& obj, const std::string& mtllib, const std::string& name) {
  std::string mtl;
  try {
    mtl = resolve_reference(obj, mtllib, "mtllib", IfMissing::kAllow);
  } catch (const FileError& e) {
    throw MeshError(obj, e.problem());
  }
  if (mtl.empty()) return beside(obj, mtllib);  // kept, so the renderer's warning names the missing file
  std::istringstream in;
  try {
    in.str(read_regular_file(mtl, 16 * kMegabyte, "material library"));
  } catch (const FileError& e) {
    throw MeshError(obj, e.what());
  }
  std::string line, current, first_map;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string word;
    if (!(ls >> word)) continue;
    if (word == "newmtl") {
      current = rest_of(ls);
    } else if (word == "map_Kd") {
      std::string map = rest_of(ls);
      // Options (-s, -o, -bm, ...) come before the file name; the name is the last word.
      if (map.find(' ') != std::string::npos && map[0] == '-') map = map.substr(map.find_last_of(' ') + 1);
      if (map.empty()) continue;
      if (!name.empty() && current == name) return texture_path(obj, mtl, map);
      if (first_map.empty()) first_map = map;
    }
  }
  return first_map.empty() ? std::string() : texture_path(obj, mtl, first_map);
}

/// One word of a statement and its 1-based column.
struct Word {
  std::string_view text;
  size_t column = 0;
};

/// The words of a line, split at spaces and tabs, up to a word that starts a '#' comment, and at
/// most `limit` of them (a longer line is refused by its statement, so its memory stays bounded).
std::vector<Word> words_of(std::string_view line, size_t limit) {
  std::vector<Word> out;
  size_t i = 0;
  while (i < line.size() && out.size() < limit) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) {
      if (line[start] == '#' && !out.empty()) break;
      out.push_back({line.substr(start, i - start), start + 1});
    }
  }
  return out;
}

/// The whole text as a double (from_chars: no locale, no trailing characters), or nothing.
bool parse_number(std::string_view text, double& value) {
  const char* end = text.data() + text.size();
  const char* first = text.data() + (!text.empty() && text[0] == '+' ? 1 : 0);
  const auto [ptr, ec] = std::from_chars(first, end, value);
  if (ptr != end) return false;
  if (ec == std::errc::result_out_of_range) value = std::strtod(std::string(text).c_str(), nullptr);  // ±inf or 0
  return ec == std::errc() || ec == std::errc::result_out_of_range;
}

/// 'text', quoted for a message: a short, printable excerpt (the file may be a link to any file).
std::string quoted(std::string_view text) { return quoted_excerpt(text); }

/// The whole text as a whole number, or nothing.
bool parse_index(std::string_view text, long& value) {
  const char* end = text.data() + text.size();
  const char* first = text.data() + (!text.empty() && text[0] == '+' ? 1 : 0);
  const auto [ptr, ec] = std::from_chars(first, end, value);
  return ptr == end && ec == std::errc() && first != end;
}

}  // namespace

Mesh load_obj(const std::string& path, const std::string& bytes) {
  std::istringstream in(bytes);
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector2d> texcoords;
  std::vector<Eigen::Vector3d> colours;  // `v x y z r g b`: one per position when any vertex has one
  std::string mtllib, material;
  std::vector<std::array<std::pair<long, long>, 3>> triangles;  // (position, texcoord or -1) per corner
  std::string line;
  long line_number = 0;
  auto fail = [&](const std::string& what) {
    throw MeshError(path, "line " + std::to_string(line_number) + ": " + what);
  };
  auto fail_at = [&](size_t column, const std::string& what) {
    throw MeshError(path, "line " + std::to_string(line_number) + ", column " + std::to_string(column) + ": " + what);
  };
  // The numbers of a statement's words from index `from`: each must be a whole number word; one
  // that overflows or reads nan/inf is named with its column.
  auto numbers = [&](const std::vector<Word>& w, size_t from, const char* what) {
    std::vector<double> out;
    for (size_t i = from; i < w.size(); ++i) {
      double x = 0;
      if (!parse_number(w[i].text, x)) fail_at(w[i].column, quoted(w[i].text) + " is not a number");
      if (!std::isfinite(x))
        fail_at(w[i].column, std::string(what) + " " + std::to_string(i - from + 1) + " (" + quoted(w[i].text) +
                                 ") is not a finite number");
      out.push_back(x);
    }
    return out;
  };
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_number == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 byte-order mark
    const std::vector<Word> w = words_of(line, kMaxFaceCorners + 2);
    if (w.empty() || w[0].text[0] == '#') continue;
    const std::string_view word = w[0].text;
    if (word == "v") {
      const std::vector<double> x = numbers(w, 1, "coordinate");
      // x y z, x y z w, or x y z r g b (colours per vertex)
      if (x.size() != 3 && x.size() != 4 && x.size() != 6)
        fail("a vertex has 3 numbers (or 4 with a weight, or 6 with a colour), not " + std::to_string(x.size()));
      if (x.size() == 6) {
        colours.resize(positions.size(), Eigen::Vector3d::Constant(0.5));
        colours.push_back(Eigen::Vector3d(x[3], x[4], x[5]).cwiseMax(0.0).cwiseMin(1.0));
      }
      positions.emplace_back(x[0], x[1], x[2]);
    } else if (word == "vt") {
      const std::vector<double> x = numbers(w, 1, "texture coordinate");
      if (x.empty() || x.size() > 3) fail("a texture coordinate has 1 to 3 numbers, not " + std::to_string(x.size()));
      texcoords.emplace_back(x[0], x.size() > 1 ? x[1] : 0.0);
    } else if (word == "mtllib" && mtllib.empty()) {
      std::istringstream ls(line);
      std::string keyword;
      ls >> keyword;
      mtllib = rest_of(ls);
    } else if (word == "usemtl" && material.empty()) {
      std::istringstream ls(line);
      std::string keyword;
      ls >> keyword;
      material = rest_of(ls);
    } else if (word == "f") {
      if (w.size() - 1 > kMaxFaceCorners)
        fail("a face has more than " + std::to_string(kMaxFaceCorners) + " corners, the limit (split the polygon)");
      std::vector<std::pair<long, long>> corners;
      for (size_t i = 1; i < w.size(); ++i) {
        // v, v/t, v//n or v/t/n: every part present must be a whole number
        const std::string_view token = w[i].text;
        const size_t s1 = token.find('/');
        const size_t s2 = s1 == std::string_view::npos ? std::string_view::npos : token.find('/', s1 + 1);
        long v = 0, t = 0, n = 0;
        bool ok = parse_index(token.substr(0, s1), v);
        if (ok && s1 != std::string_view::npos) {
          const std::string_view tt =
              token.substr(s1 + 1, s2 == std::string_view::npos ? std::string_view::npos : s2 - s1 - 1);
          ok = tt.empty() ? s2 != std::string_view::npos : parse_index(tt, t);
          if (ok && s2 != std::string_view::npos) ok = parse_index(token.substr(s2 + 1), n);
        }
        if (!ok) fail_at(w[i].column, "face corner " + quoted(token) + " is not an index (v, v/t, v//n or v/t/n)");
        const long vi = resolve(v, positions.size());
        if (vi < 0)
          fail("face refers to vertex " + std::to_string(v) + " but " + std::to_string(positions.size()) +
               " are defined");
        long ti = -1;
        if (t != 0) {
          ti = resolve(t, texcoords.size());
          if (ti < 0)
            fail("face refers to texture coordinate " + std::to_string(t) + " but " + std::to_string(texcoords.size()) +
                 " are defined");
        }
        corners.emplace_back(vi, ti);
      }
      if (corners.size() < 3) fail("a face needs at least three corners");
      for (size_t k = 1; k + 1 < corners.size(); ++k) triangles.push_back({corners[0], corners[k], corners[k + 1]});
    }
  }
  if (triangles.empty()) throw MeshError(path, "contains no triangles");

  // Each position keeps its index with the first texture coordinate it is used with; other
  // pairings become appended copies.
  const size_t n = positions.size();
  std::vector<long> first_tex(n, -2);  // -2: not used yet
  std::map<std::pair<long, long>, int> extra;
  std::vector<Eigen::Vector3d> V = positions;
  std::vector<long> tex_of(n, -1);
  std::vector<long> copy_of;  // the position each appended copy repeats
  bool any_uv = false;
  Mesh out;
  out.source = path;
  out.F.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t f = 0; f < triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const auto [v, t] = triangles[f][static_cast<size_t>(k)];
      any_uv = any_uv || t >= 0;
      int index = static_cast<int>(v);
      if (first_tex[static_cast<size_t>(v)] == -2) {
        first_tex[static_cast<size_t>(v)] = t;
        tex_of[static_cast<size_t>(v)] = t;
      } else if (first_tex[static_cast<size_t>(v)] != t) {
        const auto [it, fresh] = extra.emplace(std::pair{v, t}, static_cast<int>(V.size()));
        if (fresh) {
          V.push_back(positions[static_cast<size_t>(v)]);
          tex_of.push_back(t);
          copy_of.push_back(v);
        }
        index = it->second;
      }
      out.F(static_cast<Eigen::Index>(f), k) = index;
    }
  }
  out.V.resize(static_cast<Eigen::Index>(V.size()), 3);
  for (size_t i = 0; i < V.size(); ++i) out.V.row(static_cast<Eigen::Index>(i)) = V[i].transpose();
  if (any_uv) {
    out.UV = Eigen::MatrixX2d::Zero(static_cast<Eigen::Index>(V.size()), 2);
    for (size_t i = 0; i < V.size(); ++i)
      if (tex_of[i] >= 0)
        out.UV.row(static_cast<Eigen::Index>(i)) = texcoords[static_cast<size_t>(tex_of[i])].transpose();
  }
  if (!colours.empty()) {
    colours.resize(n, Eigen::Vector3d::Constant(0.5));
    out.C.resize(static_cast<Eigen::Index>(V.size()), 3);
    for (size_t i = 0; i < V.size(); ++i)
      out.C.row(static_cast<Eigen::Index>(i)) =
          colours[static_cast<size_t>(i < n ? long(i) : copy_of[i - n])].transpose();
  }
  if (!mtllib.empty()) out.texture = diffuse_map(path, mtllib, material);
  if (!out.V.allFinite()) throw MeshError(path, "has non-finite (NaN or infinite) vertex coordinates");
  return out;
}

}  // namespace atlas
