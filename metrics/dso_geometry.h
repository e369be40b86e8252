// DSO's shape-preservation measures (RuiningLi/dso evaluation/evaluate_geometry.py): F-score and
// Chamfer distance between a generated mesh and its reference after bounding-box normalisation and
// a point-to-point ICP of the generated samples onto the reference's (docs/protocol.md §3.4).
#pragma once

#include <cstdint>

#include "engine/mesh/mesh.h"

namespace atlas {

/// The measure's constants, DSO's defaults.
struct DsoGeometrySettings {
  int samples = 10000;          ///< area-weighted surface samples of each mesh
  double icp_threshold = 0.02;  ///< ICP's correspondence distance, in the normalised frame
  int icp_iterations = 50;      ///< at most this many ICP updates ...
  double icp_tolerance = 1e-6;  ///< ... until fitness and inlier RMSE each change by less than this
  double tau = 0.05;            ///< F-score's distance threshold, in the normalised frame
  std::uint64_t seed = 1;       ///< the sampling draws (generated: seed, reference: seed + 1)
};

/// F-score and Chamfer of one pair, in the frame where each mesh's bounding box is centred at the
/// origin with its largest side 1.
struct DsoGeometry {
  double fscore = 0;     ///< 2 P R / (P + R): P, R the shares of each side's samples within tau of the other's
  double chamfer = 0;    ///< mean of the two mean nearest-sample distances
  double precision = 0;  ///< generated samples within tau of a reference sample
  double recall = 0;     ///< reference samples within tau of a generated sample
  int icp_iterations = 0;  ///< ICP updates taken
};

/// DSO's measure of `generated` against `reference`: each scaled and centred by its bounding box to
/// [-0.5, 0.5]^3 (largest side), `samples` points drawn on each surface, the generated points moved
/// by point-to-point ICP onto the reference points (from identity: correspondences are nearest
/// reference points within icp_threshold, each update the least-squares rigid motion of them, as
/// open3d's registration_icp), then nearest-neighbour distances both ways. Throws
/// std::invalid_argument naming the mesh when either has no triangle of positive area.
DsoGeometry dso_geometry(const Mesh& generated, const Mesh& reference, const DsoGeometrySettings& settings = {});

}  // namespace atlas
