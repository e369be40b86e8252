// The point clusters behind contact culling and the hull-band test: every ball holds its points,
// a refit layout stays valid for moved points, and the hull-band test's answer does not depend on
// the layout it culls with.
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "engine/mesh/convex_hull.h"
#include "engine/mesh/point_clusters.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

/// A sphere's vertices and, inside, a seeded cloud of points at radii up to 0.95.
Eigen::MatrixX3d sphere_and_cloud(int inner, unsigned seed) {
  const Mesh s = test::sphere(1.0, 4);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixX3d P(s.V.rows() + inner, 3);
  P.topRows(s.V.rows()) = s.V;
  for (int i = 0; i < inner;) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    if (p.norm() > 0.95) continue;
    P.row(s.V.rows() + i++) = p.transpose();
  }
  return P;
}

/// Every point of each ball's range lies in that ball.
void expect_balls_hold_points(const Eigen::MatrixX3d& P, const ClusterHierarchy& h) {
  for (const std::vector<PointCluster>* level : {&h.coarse, &h.fine})
    for (const PointCluster& c : *level)
      for (int i = c.begin; i < c.end; ++i)
        ASSERT_LE((P.row(h.order[static_cast<size_t>(i)]).transpose() - c.center).norm(), c.radius);
}

/// The points within `band` of the hull's surface, facet by facet without culling.
std::vector<int> brute_near_hull(const Eigen::MatrixX3d& P, const ConvexHull& hull, double band) {
  std::vector<int> out;
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const Eigen::VectorXd plane = hull.normals * P.row(i).transpose() + hull.offsets;
    if (plane.maxCoeff() + band >= 0) out.push_back(static_cast<int>(i));
  }
  return out;
}

TEST(PointClusters, ARefitLayoutHoldsMovedPointsAndEqualsABuildForUnmovedOnes) {
  const Eigen::MatrixX3d P = sphere_and_cloud(3000, 7);
  std::vector<int> ids(static_cast<size_t>(P.rows()));
  for (size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<int>(i);
  const ClusterHierarchy built = cluster_hierarchy(P, ids, 256, 32);
  expect_balls_hold_points(P, built);
  // Refit on the same positions: the same balls, bit for bit.
  ClusterHierarchy same = built;
  refit_clusters(P, same);
  ASSERT_EQ(same.fine.size(), built.fine.size());
  for (size_t c = 0; c < built.fine.size(); ++c) {
    EXPECT_EQ(same.fine[c].center, built.fine[c].center);
    EXPECT_EQ(same.fine[c].radius, built.fine[c].radius);
  }
  for (size_t c = 0; c < built.coarse.size(); ++c) {
    EXPECT_EQ(same.coarse[c].center, built.coarse[c].center);
    EXPECT_EQ(same.coarse[c].radius, built.coarse[c].radius);
  }
  // Moved points: the old layout no longer holds them; refit, it does, in the same order.
  Eigen::MatrixX3d moved = P;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (Eigen::Index i = 0; i < moved.rows(); ++i)
    for (int k = 0; k < 3; ++k) moved(i, k) += u(rng);
  int outside = 0;
  for (const PointCluster& c : built.fine)
    for (int i = c.begin; i < c.end; ++i)
      outside += (moved.row(built.order[static_cast<size_t>(i)]).transpose() - c.center).norm() > c.radius;
  EXPECT_GT(outside, 0);
  ClusterHierarchy refit = built;
  refit_clusters(moved, refit);
  EXPECT_EQ(refit.order, built.order);
  expect_balls_hold_points(moved, refit);
}

TEST(PointClusters, TheHullBandAnswerDoesNotDependOnTheLayout) {
  const Eigen::MatrixX3d P = sphere_and_cloud(5000, 11);
  const ConvexHull hull = convex_hull(P);
  const double band = 0.08;
  const std::vector<int> expected = brute_near_hull(P, hull, band);
  ASSERT_GT(expected.size(), 2562u);             // the sphere's vertices and some of the cloud
  ASSERT_LT(expected.size(), size_t(P.rows()));  // not all of it
  EXPECT_EQ(points_near_hull(P, hull, band), expected);
  // A layout built for other positions of the same points, reused: the same answer.
  Eigen::MatrixX3d earlier = P;
  earlier.col(0) *= 1.3;
  earlier.col(2).array() += 0.2;
  ClusterHierarchy layout;
  points_near_hull(earlier, convex_hull(earlier), band, &layout);
  ASSERT_EQ(layout.order.size(), size_t(P.rows()));
  const std::vector<PointCluster> before = layout.fine;
  const std::vector<int> order = layout.order;
  EXPECT_EQ(points_near_hull(P, hull, band, &layout), expected);
  EXPECT_EQ(layout.order, order);                                 // kept: refit, not rebuilt ...
  EXPECT_NE(layout.fine.front().center, before.front().center);   // ... to P's positions
  EXPECT_NE(cluster_hierarchy(P, order, 1024, 32).order, order);  // (a rebuild would reorder)
  // A layout of another point set is replaced by one of P's.
  ClusterHierarchy other;
  points_near_hull(P.topRows(100), convex_hull(P.topRows(100)), band, &other);
  EXPECT_EQ(points_near_hull(P, hull, band, &other), expected);
  EXPECT_EQ(other.order.size(), size_t(P.rows()));
}

}  // namespace
}  // namespace atlas
