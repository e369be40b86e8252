#include "engine/mesh/cap_polygon.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <deque>
#include <stdexcept>

namespace atlas {
namespace {

// CGAL's constrained Delaunay triangulation with a (loop, point) label on each vertex and a
// nesting depth on each face (how many loops separate it from the unbounded face).
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<std::array<int, 2>, Kernel>;
using FaceInfoBase = CGAL::Triangulation_face_base_with_info_2<int, Kernel>;
using FaceBase = CGAL::Constrained_triangulation_face_base_2<Kernel, FaceInfoBase>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;

// Sets every face's info to its depth: a breadth-first walk from the infinite face, one level
// deeper each time it crosses a constrained edge (a loop).
void mark_depths(Cdt& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info() = -1;
  std::deque<std::pair<Cdt::Face_handle, int>> frontier{{cdt.infinite_face(), 0}};
  std::deque<std::pair<Cdt::Face_handle, int>> next_level;
  while (!frontier.empty()) {
    while (!frontier.empty()) {
      auto [f, depth] = frontier.front();
      frontier.pop_front();
      if (f->info() != -1) continue;
      f->info() = depth;
      for (int i = 0; i < 3; ++i) {
        const Cdt::Face_handle n = f->neighbor(i);
        if (n->info() != -1) continue;
        (cdt.is_constrained({f, i}) ? next_level : frontier)
            .push_back({n, cdt.is_constrained({f, i}) ? depth + 1 : depth});
      }
    }
    std::swap(frontier, next_level);
  }
}

}  // namespace

std::vector<std::array<std::array<int, 2>, 3>> triangulate_cap(const std::vector<std::vector<Eigen::Vector2d>>& loops) {
  Cdt cdt;
  for (size_t l = 0; l < loops.size(); ++l) {
    const std::vector<Eigen::Vector2d>& loop = loops[l];
    if (loop.size() < 3) continue;
    std::vector<Cdt::Vertex_handle> vs;
    for (size_t k = 0; k < loop.size(); ++k) {
      const Cdt::Vertex_handle v = cdt.insert(Cdt::Point(loop[k].x(), loop[k].y()));
      v->info() = {int(l), int(k)};  // a repeated point is caught by the count below
      vs.push_back(v);
    }
    for (size_t k = 0; k < vs.size(); ++k) {
      const auto a = vs[k], b = vs[(k + 1) % vs.size()];
      if (a != b) cdt.insert_constraint(a, b);
    }
  }
  const size_t given = [&] {
    size_t n = 0;
    for (const auto& l : loops) n += l.size() >= 3 ? l.size() : 0;
    return n;
  }();
  if (cdt.number_of_vertices() != given)
    throw std::invalid_argument("cap: its loops cross or touch (" + std::to_string(cdt.number_of_vertices()) +
                                " points after inserting " + std::to_string(given) + ")");
  mark_depths(cdt);
  std::vector<std::array<std::array<int, 2>, 3>> out;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->info() % 2 == 1) out.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  return out;
}

}  // namespace atlas
