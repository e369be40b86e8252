#include "engine/mesh/plane_cut.h"

#include <algorithm>
#include <array>
#include <map>
#include <stdexcept>

#include "engine/mesh/cap_polygon.h"

namespace atlas {
namespace {

using Point = std::array<double, 3>;

Point point_of(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

// The cut edges, chained into loops through the points they share.
struct CutSegments {
  std::vector<std::array<Point, 2>> segments;
  std::map<Point, int> vertex_of;  ///< a cut point -> the first new vertex made there
};

}  // namespace

PlaneCut cut_below_plane(const Mesh& mesh, double z) {
  const Eigen::Index n = mesh.V.rows();
  if (n == 0) throw std::invalid_argument(mesh.source + ": nothing to cut (no vertices)");
  const double height = mesh.V.col(2).maxCoeff() - mesh.V.col(2).minCoeff();
  PlaneCut out;
  // No vertex on the plane: each cut edge then has one end strictly on either side.
  for (int tries = 0; tries < 100; ++tries) {
    bool clear = true;
    for (Eigen::Index i = 0; i < n && clear; ++i) clear = std::abs(mesh.V(i, 2) - z) > 1e-9 * height;
    if (clear) break;
    z += 1e-8 * height;
  }
  out.z = z;
  std::vector<int> index(size_t(n), -1);
  for (Eigen::Index i = 0; i < n; ++i)
    if (mesh.V(i, 2) > z) index[size_t(i)] = out.kept_vertices++;
  if (out.kept_vertices == 0)
    throw std::invalid_argument(mesh.source + ": nothing lies above the cut at z = " + std::to_string(z));
  const bool uv = mesh.UV.rows() == n, colour = mesh.C.rows() == n;
  std::vector<Eigen::Vector3d> V;
  std::vector<Eigen::Vector2d> UV;
  std::vector<Eigen::Vector3d> C;
  for (Eigen::Index i = 0; i < n; ++i)
    if (index[size_t(i)] >= 0) {
      V.push_back(mesh.V.row(i).transpose());
      if (uv) UV.push_back(mesh.UV.row(i).transpose());
      if (colour) C.push_back(mesh.C.row(i).transpose());
    }
  std::map<std::pair<int, int>, int> on_edge;  // (below, above) input vertices -> new vertex
  CutSegments cut;
  auto cut_vertex = [&](int below, int above) {
    const auto key = std::make_pair(below, above);
    if (const auto it = on_edge.find(key); it != on_edge.end()) return it->second;
    const double t = (z - mesh.V(below, 2)) / (mesh.V(above, 2) - mesh.V(below, 2));
    Eigen::Vector3d p = mesh.V.row(below).transpose() + t * (mesh.V.row(above) - mesh.V.row(below)).transpose();
    p.z() = z;
    const int k = int(V.size());
    V.push_back(p);
    if (uv) UV.push_back(mesh.UV.row(below).transpose() + t * (mesh.UV.row(above) - mesh.UV.row(below)).transpose());
    if (colour) C.push_back(mesh.C.row(below).transpose() + t * (mesh.C.row(above) - mesh.C.row(below)).transpose());
    on_edge[key] = k;
    cut.vertex_of.emplace(point_of(p), k);
    return k;
  };
  std::vector<std::array<int, 3>> F;
  for (Eigen::Index f = 0; f < mesh.F.rows(); ++f) {
    const std::array<int, 3> c = {mesh.F(f, 0), mesh.F(f, 1), mesh.F(f, 2)};
    int above = 0;
    for (int v : c) above += index[size_t(v)] >= 0;
    if (above == 3) F.push_back({index[size_t(c[0])], index[size_t(c[1])], index[size_t(c[2])]});
    if (above == 0 || above == 3) continue;
    // Rotate the corners so the lone one (the only above, or the only below) comes first.
    int lone = 0;
    for (int k = 0; k < 3; ++k)
      if ((index[size_t(c[k])] >= 0) == (above == 1)) lone = k;
    const int a = c[size_t(lone)], b = c[size_t((lone + 1) % 3)], d = c[size_t((lone + 2) % 3)];
    if (above == 1) {  // a above; b, d below
      const int ab = cut_vertex(b, a), ad = cut_vertex(d, a);
      F.push_back({index[size_t(a)], ab, ad});
      cut.segments.push_back({point_of(V[size_t(ab)]), point_of(V[size_t(ad)])});
    } else {  // a below; b, d above
      const int ab = cut_vertex(a, b), ad = cut_vertex(a, d);
      F.push_back({ab, index[size_t(b)], index[size_t(d)]});
      F.push_back({ab, index[size_t(d)], ad});
      cut.segments.push_back({point_of(V[size_t(ad)]), point_of(V[size_t(ab)])});
    }
  }
  out.new_vertices = int(V.size()) - out.kept_vertices;
  // Chain the segments into closed loops through their shared points.
  std::map<Point, std::vector<int>> at;
  for (size_t s = 0; s < cut.segments.size(); ++s)
    for (const Point& p : cut.segments[s]) at[p].push_back(int(s));
  std::vector<bool> used(cut.segments.size(), false);
  std::vector<std::vector<Eigen::Vector2d>> loops;
  std::vector<std::vector<int>> loop_vertices;
  int open_chains = 0;
  for (size_t s0 = 0; s0 < cut.segments.size(); ++s0) {
    if (used[s0]) continue;
    std::vector<Point> chain = {cut.segments[s0][0]};
    used[s0] = true;
    Point p = cut.segments[s0][1];
    bool closed = false;
    while (true) {
      if (p == chain.front()) {
        closed = true;
        break;
      }
      chain.push_back(p);
      int next = -1;
      for (int s : at[p])
        if (!used[size_t(s)]) next = s;
      if (next < 0 || at[p].size() != 2) break;
      used[size_t(next)] = true;
      p = cut.segments[size_t(next)][0] == p ? cut.segments[size_t(next)][1] : cut.segments[size_t(next)][0];
    }
    if (!closed || chain.size() < 3) {
      ++open_chains;
      continue;
    }
    std::vector<Eigen::Vector2d> loop;
    std::vector<int> vs;
    for (const Point& q : chain) {
      loop.emplace_back(q[0], q[1]);
      vs.push_back(cut.vertex_of.at(q));
    }
    loops.push_back(loop);
    loop_vertices.push_back(vs);
  }
  if (open_chains > 0)
    out.notes.push_back(std::to_string(open_chains) +
                        " chains of cut edges did not close (an open or non-manifold surface): left uncapped");
  const auto cap = triangulate_cap(loops);
  for (const auto& t : cap) {
    const int a = loop_vertices[size_t(t[0][0])][size_t(t[0][1])], b = loop_vertices[size_t(t[1][0])][size_t(t[1][1])],
              c = loop_vertices[size_t(t[2][0])][size_t(t[2][1])];
    F.push_back({a, c, b});  // counter-clockwise seen from above: flipped to face down
    const Eigen::Vector3d e1 = V[size_t(b)] - V[size_t(a)], e2 = V[size_t(c)] - V[size_t(a)];
    out.cap_area += 0.5 * std::abs(e1.x() * e2.y() - e1.y() * e2.x());
  }
  out.cap_loops = int(loops.size());
  out.cap_triangles = int(cap.size());
  Mesh& m = out.mesh;
  m.source = mesh.source;
  m.texture = mesh.texture;
  m.centroid_origin = mesh.centroid_origin;
  m.V.resize(Eigen::Index(V.size()), 3);
  for (size_t i = 0; i < V.size(); ++i) m.V.row(Eigen::Index(i)) = V[i].transpose();
  m.F.resize(Eigen::Index(F.size()), 3);
  for (size_t f = 0; f < F.size(); ++f) m.F.row(Eigen::Index(f)) << F[f][0], F[f][1], F[f][2];
  if (uv) {
    m.UV.resize(Eigen::Index(UV.size()), 2);
    for (size_t i = 0; i < UV.size(); ++i) m.UV.row(Eigen::Index(i)) = UV[i].transpose();
  }
  if (colour) {
    m.C.resize(Eigen::Index(C.size()), 3);
    for (size_t i = 0; i < C.size(); ++i) m.C.row(Eigen::Index(i)) = C[i].transpose();
  }
  return out;
}

}  // namespace atlas
