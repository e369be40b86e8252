#include "mesh/load_obj.h"

#include <cmath>
#include <fstream>
#include <array>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#include "mesh/mesh_error.h"

namespace atlas {
namespace {

// A 1-based (or negative, relative) OBJ index to 0-based, or -1 when out of range.
long resolve(long index, size_t count) {
  if (index > 0 && static_cast<size_t>(index) <= count) return index - 1;
  if (index < 0 && static_cast<size_t>(-index) <= count) return static_cast<long>(count) + index;
  return -1;
}

/// The folder part of a path, with its trailing slash ("" for a bare file name).
std::string folder_of(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

/// The rest of a statement after its keyword, trimmed (file names may hold spaces).
std::string rest_of(std::istringstream& ls) {
  std::string rest;
  std::getline(ls, rest);
  const size_t a = rest.find_first_not_of(" \t"), b = rest.find_last_not_of(" \t");
  return a == std::string::npos ? std::string() : rest.substr(a, b - a + 1);
}

/// The diffuse texture of material `name` (the first material when empty) in the MTL file
/// `mtl`, as a path next to it; empty when the file or the map is not there (the renderer warns).
std::string diffuse_map(const std::string& mtl, const std::string& name) {
  std::ifstream in(mtl, std::ios::binary);
  if (!in) return mtl;  // kept, so the renderer's warning names the missing file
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
      const std::string full = map[0] == '/' ? map : folder_of(mtl) + map;
      if (!name.empty() && current == name) return full;
      if (first_map.empty()) first_map = full;
    }
  }
  return first_map;
}

}  // namespace

Mesh load_obj(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshError(path, "cannot be opened");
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
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string word;
    if (!(ls >> word) || word[0] == '#') continue;
    if (word == "v") {
      Eigen::Vector3d p;
      if (!(ls >> p.x() >> p.y() >> p.z())) fail("a vertex needs three coordinates");
      Eigen::Vector3d rgb;
      if (ls >> rgb.x() >> rgb.y() >> rgb.z()) {
        colours.resize(positions.size(), Eigen::Vector3d::Constant(0.5));
        colours.push_back(rgb.cwiseMax(0.0).cwiseMin(1.0));
      }
      positions.push_back(p);
    } else if (word == "vt") {
      Eigen::Vector2d t(0, 0);
      if (!(ls >> t.x())) fail("a texture coordinate needs a number");
      ls >> t.y();
      texcoords.push_back(t);
    } else if (word == "mtllib" && mtllib.empty()) {
      mtllib = rest_of(ls);
    } else if (word == "usemtl" && material.empty()) {
      material = rest_of(ls);
    } else if (word == "f") {
      std::vector<std::pair<long, long>> corners;
      for (std::string token; ls >> token;) {
        long v = 0, t = 0;
        const size_t slash = token.find('/');
        try {
          v = std::stol(token.substr(0, slash));
          if (slash != std::string::npos && slash + 1 < token.size() && token[slash + 1] != '/')
            t = std::stol(token.substr(slash + 1, token.find('/', slash + 1) - slash - 1));
        } catch (const std::exception&) {
          fail("face corner '" + token + "' is not an index");
        }
        const long vi = resolve(v, positions.size());
        if (vi < 0) fail("face refers to vertex " + std::to_string(v) + " but " + std::to_string(positions.size()) + " are defined");
        long ti = -1;
        if (t != 0) {
          ti = resolve(t, texcoords.size());
          if (ti < 0) fail("face refers to texture coordinate " + std::to_string(t) + " but " + std::to_string(texcoords.size()) + " are defined");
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
      if (tex_of[i] >= 0) out.UV.row(static_cast<Eigen::Index>(i)) = texcoords[static_cast<size_t>(tex_of[i])].transpose();
  }
  if (!colours.empty()) {
    colours.resize(n, Eigen::Vector3d::Constant(0.5));
    out.C.resize(static_cast<Eigen::Index>(V.size()), 3);
    for (size_t i = 0; i < V.size(); ++i)
      out.C.row(static_cast<Eigen::Index>(i)) = colours[static_cast<size_t>(i < n ? long(i) : copy_of[i - n])].transpose();
  }
  if (!mtllib.empty()) out.texture = diffuse_map(mtllib[0] == '/' ? mtllib : folder_of(path) + mtllib, material);
  if (!out.V.allFinite()) throw MeshError(path, "has non-finite (NaN or infinite) vertex coordinates");
  return out;
}

}  // namespace atlas
