// The per-mesh validation report: is the surface closed, manifold, consistently wound, and what
// volume does it bound.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "engine/mesh/mesh.h"

namespace atlas {

/// What is wrong (or right) with a mesh's surface. Vertices at identical positions are welded
/// before topology is read, so a seam of split UVs does not count as a hole.
struct ValidationReport {
  int vertices = 0;
  int faces = 0;
  int welded_vertices = 0;
  bool closed = false;                ///< every edge is shared by exactly two faces
  int boundary_edges = 0;             ///< edges of one face
  int non_manifold_edges = 0;         ///< edges of three or more faces
  int non_manifold_vertices = 0;      ///< vertices where two or more fans of faces meet (a bowtie)
  int inconsistent_edges = 0;         ///< edges two faces traverse in the same direction
  int degenerate_faces = 0;           ///< repeated vertex or (near) zero area
  int components = 0;                 ///< face-connected components
  double signed_volume = 0;           ///< sum of signed tetrahedron volumes (negative: inside out)
  std::vector<std::string> warnings;  ///< one readable sentence per problem found
};

/// Checks the topology and orientation of `mesh`.
ValidationReport validate_mesh(const Mesh& mesh);

/// Why a mesh whose mass came out zero bounds no volume, in words: no faces (a point cloud), flat
/// (every vertex in one plane), faces without area, open with holes that could not be capped, or
/// parts whose volumes cancel.
std::string no_volume_reason(const Mesh& mesh);

/// The report as a JSON object (keys as the struct's fields).
nlohmann::json to_json(const ValidationReport& report);

}  // namespace atlas
