// How far a refined surface moved from its input: symmetric Chamfer and Hausdorff distances
// between two triangle surfaces, point-to-triangle exact on dense surface samples.
#pragma once

#include <cstdint>
#include <memory>

#include "engine/mesh/mesh.h"

namespace atlas {

/// Sampling of the surfaces; every mesh vertex is a sample too.
struct SurfaceDistanceSettings {
  int samples = 20000;     ///< area-weighted random points per surface, besides its vertices
  std::uint64_t seed = 1;  ///< the draws are reproducible on every platform
};

/// Distances between surfaces A and B in metres, and A's bounding-box diagonal to read them as
/// fractions of the object's size.
struct SurfaceDistance {
  double a_to_b_mean = 0, b_to_a_mean = 0;  ///< mean over one surface's samples of the distance to the other surface
  double a_to_b_max = 0, b_to_a_max = 0;    ///< the largest such distance
  double chamfer = 0;                       ///< symmetric Chamfer distance (a_to_b_mean + b_to_a_mean) / 2
  double hausdorff = 0;  ///< max(a_to_b_max, b_to_a_max), over the samples (a lower bound of the exact value)
  double diagonal = 0;   ///< bounding-box diagonal of A
};

/// Surface A prepared once (its triangles, search tree and samples) for distances to many B: the
/// refinement loop measures its iterates against the input this way.
class SurfaceReference {
 public:
  /// Prepares `a`; throws std::invalid_argument when it has no triangle of positive area.
  explicit SurfaceReference(const Mesh& a, const SurfaceDistanceSettings& settings = {});
  ~SurfaceReference();
  SurfaceReference(const SurfaceReference&) = delete;
  SurfaceReference& operator=(const SurfaceReference&) = delete;

  /// surface_distance(a, b) for the prepared a: the same samples, the same result.
  SurfaceDistance distance_to(const Mesh& b) const;

  /// An upper bound of distance_to(b).chamfer that costs no search, for a `b` with a's faces (the
  /// refinement's iterates): each sample is measured to its counterpart on the other surface (the
  /// same vertex, or the same face and barycentric coordinates) instead of to the nearest point.
  /// Infinity when that does not bound it: other faces, a face without area, a vertex on no face.
  double chamfer_bound(const Mesh& b) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The distances between the surfaces of `a` and `b` (#F by 3 triangles each; zero-area triangles
/// are ignored as targets). Distances are to the nearest point of the other surface (Embree BVH).
/// Throws std::invalid_argument when either mesh has no triangle of positive area.
SurfaceDistance surface_distance(const Mesh& a, const Mesh& b, const SurfaceDistanceSettings& settings = {});

}  // namespace atlas
