// A triangle surface in an Embree BVH: exact closest-point queries (surface distances, answered in
// double precision: the float BVH only culls) and ray casts (the renderer, Embree's own float
// answer: a few parts in 10^8 of the distance); one process-wide Embree device. Every Embree call of the project is in
// this file's .cpp, so a move to Embree 4 (whose rtcIntersect1 takes other arguments) is one edit.
#pragma once

#include <memory>

#include <Eigen/Core>

namespace atlas {

/// The nearest point of a surface to a query point.
struct ClosestPoint {
  double distance = 0;    ///< Euclidean distance in the surface's units
  Eigen::Vector3d point;  ///< the nearest point on the surface
  int triangle = -1;      ///< index of its triangle in the rows given to the scene
};

/// Where a ray first meets a surface.
struct RayHit {
  double t = 0;         ///< distance from the origin to the hit (whatever the direction's length)
  int triangle = -1;    ///< the row of T it hit; -1: it missed
  double u = 0, v = 0;  ///< barycentric weights of the triangle's second and third corners
};

/// What the BVH is built for: a quick build (a few thousand point queries) or quick traversal
/// (millions of rays).
enum class BvhBuild { kQuick, kForRays };

/// The triangles T (#T by 3 indices into V) of V, prepared for queries. V and T are copied.
class EmbreeScene {
 public:
  /// Builds the BVH; throws std::invalid_argument when T is empty or indexes outside V.
  EmbreeScene(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& T, BvhBuild build = BvhBuild::kQuick);
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  /// The point of the surface nearest to q; the same minimum a search over every triangle finds.
  /// Safe to call from several threads at once.
  ClosestPoint closest(const Eigen::Vector3d& q) const;

  /// The same, given that some point of the surface lies within `bound` of q (a tighter bound
  /// only makes the search faster; the answer is the same).
  ClosestPoint closest(const Eigen::Vector3d& q, double bound) const;

  /// The first hits of rays from `origin` along `directions` (n of them, any length): Embree's
  /// 16-ray packets for coherent rays (neighbours in the array should be neighbours in the image;
  /// best a 4 x 4 block of pixels per 16). Safe to call from several threads at once.
  void intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d* directions, int n, RayHit* hits) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The point of triangle (a, b, c) nearest to p (Voronoi regions of vertices, edges and face).
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c);

}  // namespace atlas
