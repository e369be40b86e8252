// L_normal, Atlas3D's normal-consistency loss (docs/protocol.md §5.4), over the face pairs that share an edge,
// with its gradient with respect to every vertex.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "methods/atlas3d/loss_value.h"

namespace atlas {

/// Two faces that share an edge, with the four vertices the pair's term depends on.
struct FacePair {
  std::array<int, 2> faces{};     ///< face indices (f, g), f < g
  std::array<int, 4> vertices{};  ///< (p, q, r, s): f is (p, q, r) in its own winding; (p, q) is
                                  ///< the shared edge; s is g's vertex off that edge
  bool opposed = true;            ///< g runs (q, p, s), crossing the shared edge the other way as a
                                  ///< consistently wound surface does; false when g runs (p, q, s)
};

/// The adjacent face pairs of a triangle mesh: depends on F only, so a refinement loop that moves
/// vertices builds it once. A non-manifold edge with k faces gives all k (k - 1) / 2 pairs; two
/// faces sharing more than one edge are one pair; faces with a repeated vertex index are left out.
struct FaceAdjacency {
  std::vector<FacePair> pairs;
  int min_vertices = 0;  ///< 1 + the largest vertex index in F: the fewest rows a V can have
  /// Per face up to the largest paired one: its corners in its own winding as its pairs name
  /// them, or {-1, -1, -1} for a face in no pair.
  std::vector<std::array<int, 3>> corners;
};

/// Builds the face pairs of F (#F by 3 vertex indices), sorted by (f, g).
FaceAdjacency face_adjacency(const Eigen::MatrixX3i& F);

/// L_normal = mean over adjacent face pairs (i, j) of (1 - n_i . n_j), n the unit normals of the
/// faces in their own winding.
///   V  #V by 3 vertex positions, adjacency  face_adjacency(F)
/// Returns the value and dL/dV (#V by 3). A pair with a zero-area face counts as 1 - 0 and passes
/// no gradient (its normal is undefined); a mesh without pairs gives 0. Throws
/// std::invalid_argument when V has fewer rows than the adjacency's vertex indices need.
LossValue L_normal(const Eigen::MatrixX3d& V, const FaceAdjacency& adjacency);

/// L_normal with the face pairs built from F (#F by 3) on the spot.
LossValue L_normal(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

}  // namespace atlas
