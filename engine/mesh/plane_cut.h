// Cutting a mesh with a horizontal plane: what lies above it is kept, and the cut is closed by a
// flat, triangulated cap (holes included) facing down.
#pragma once

#include <string>
#include <vector>

#include "engine/mesh/mesh.h"

namespace atlas {

/// The mesh above the plane and what the cut did.
struct PlaneCut {
  Mesh mesh;              ///< the vertices above the plane in their order, then the new ones on it
  double z = 0;           ///< the plane used (moved up by up to 1e-6 of the height when a vertex lay on it)
  int kept_vertices = 0;  ///< input vertices above the plane
  int new_vertices = 0;   ///< appended on the cut edges
  int cap_loops = 0;      ///< closed loops the cap fills (outer boundaries and holes)
  int cap_triangles = 0;
  double cap_area = 0;             ///< m^2
  std::vector<std::string> notes;  ///< loops that did not close (an open or non-manifold surface)
};

/// Cuts `mesh` (z up) with the plane z = `z`: triangles above are kept, those crossing it are
/// clipped, those below dropped; new vertices on cut edges take the UVs and colours interpolated
/// along the edge (UV-seam copies of a vertex give one cut point per copy and share the cap). The
/// closed loops of cut edges are filled by a constrained Delaunay triangulation (CGAL), wound to
/// face -z. Throws std::invalid_argument when nothing lies above the plane.
PlaneCut cut_below_plane(const Mesh& mesh, double z);

}  // namespace atlas
