#include "engine/render/image_outline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "engine/parallel/task_pool.h"

namespace atlas {
namespace {

constexpr double kMargin = 0.01;  // pixels
constexpr size_t kChunk = 8192;   // points per task

/// Direction k: angle 2 pi k / kDirections in the image plane.
const Eigen::Vector2d& direction(int k) {
  static const std::array<Eigen::Vector2d, ImageOutline::kDirections> u = [] {
    std::array<Eigen::Vector2d, ImageOutline::kDirections> d;
    for (int i = 0; i < ImageOutline::kDirections; ++i) {
      const double a = 2 * std::numbers::pi * i / ImageOutline::kDirections;
      d[size_t(i)] = {std::cos(a), std::sin(a)};
    }
    return d;
  }();
  return u[size_t(k)];
}

}  // namespace

Eigen::MatrixX3d outline_points(const Eigen::MatrixX3d& V, int cells) {
  if (V.rows() == 0) return V;
  const Eigen::Vector3d lo = V.colwise().minCoeff().transpose(), hi = V.colwise().maxCoeff().transpose();
  const double side = (hi - lo).maxCoeff() / cells;
  if (!(side > 0)) return V.topRows(1);  // every row is the same point
  Eigen::Vector3i n;
  for (int a = 0; a < 3; ++a) n(a) = std::max(1, int(std::ceil((hi(a) - lo(a)) / side)));
  const auto cell_of = [&](int a, double x) { return std::clamp(int(std::floor((x - lo(a)) / side)), 0, n(a) - 1); };
  // Corners of the grid (n + 1 per axis) that belong to a cell holding a vertex.
  std::vector<char> used(size_t(n.x() + 1) * size_t(n.y() + 1) * size_t(n.z() + 1), 0);
  const auto corner = [&](int i, int j, int k) {
    return (size_t(k) * size_t(n.y() + 1) + size_t(j)) * size_t(n.x() + 1) + size_t(i);
  };
  for (Eigen::Index v = 0; v < V.rows(); ++v) {
    const int i = cell_of(0, V(v, 0)), j = cell_of(1, V(v, 1)), k = cell_of(2, V(v, 2));
    for (int c = 0; c < 8; ++c) used[corner(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1))] = 1;
  }
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k <= n.z(); ++k)
    for (int j = 0; j <= n.y(); ++j)
      for (int i = 0; i <= n.x(); ++i)
        if (used[corner(i, j, k)]) points.push_back(lo + side * Eigen::Vector3d(i, j, k));
  Eigen::MatrixX3d P(Eigen::Index(points.size()), 3);
  for (size_t r = 0; r < points.size(); ++r) P.row(Eigen::Index(r)) = points[r].transpose();
  return P;
}

ImageOutline::ImageOutline(const Camera& camera, const Eigen::MatrixX3d& V) {
  const Eigen::Vector3d o = camera.position();
  const Eigen::Vector3d right = camera.c2w.block<3, 1>(0, 0), up = camera.c2w.block<3, 1>(0, 1),
                        back = camera.c2w.block<3, 1>(0, 2);
  std::array<Eigen::Vector2d, kDirections> u;
  for (int k = 0; k < kDirections; ++k) u[size_t(k)] = direction(k);  // local: the inner loop's constants
  // Each chunk's farthest reach per direction, then the largest over chunks (the same for any
  // number of threads: a maximum does not depend on the order).
  const size_t n = size_t(V.rows()), chunks = (n + kChunk - 1) / kChunk;
  std::vector<std::array<double, kDirections>> part(chunks);
  std::vector<char> behind(chunks, 0);
  parallel_for(chunks, [&](size_t c) {
    std::array<double, kDirections>& r = part[c];
    r.fill(-std::numeric_limits<double>::infinity());
    for (size_t i = c * kChunk; i < std::min(n, (c + 1) * kChunk); ++i) {
      const Eigen::Vector3d p = V.row(Eigen::Index(i)).transpose() - o;
      const double z = -back.dot(p);  // depth in front of the camera
      if (!(z > 1e-9 * (1 + p.norm()))) {
        behind[c] = 1;
        return;
      }
      const double x = 0.5 * camera.width + camera.focal * right.dot(p) / z;
      const double y = 0.5 * camera.height - camera.focal * up.dot(p) / z;
      for (size_t k = 0; k < kDirections; ++k) r[k] = std::max(r[k], u[k].x() * x + u[k].y() * y);
    }
  });
  if (n == 0 || std::find(behind.begin(), behind.end(), 1) != behind.end()) {
    everywhere_ = true;
    return;
  }
  for (size_t k = 0; k < kDirections; ++k) {
    reach_[k] = -std::numeric_limits<double>::infinity();
    for (const auto& r : part) reach_[k] = std::max(reach_[k], r[k]);
    reach_[k] += kMargin * (std::abs(u[k].x()) + std::abs(u[k].y()));  // the reach of a square of half-side kMargin
  }
}

std::pair<double, double> ImageOutline::span(double y) const {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (everywhere_) return {-inf, inf};
  double lo = -inf, hi = inf;
  for (int k = 0; k < kDirections; ++k) {
    const Eigen::Vector2d& u = direction(k);
    const double room = reach_[size_t(k)] - u.y() * y;  // u.x x <= room
    if (std::abs(u.x()) < 1e-12) {
      if (room < 0) return {inf, -inf};
    } else if (u.x() > 0) {
      hi = std::min(hi, room / u.x());
    } else {
      lo = std::max(lo, room / u.x());
    }
  }
  return {lo, hi};
}

bool ImageOutline::misses(double x0, double y0, double x1, double y1) const {
  if (everywhere_) return false;
  for (int k = 0; k < kDirections; ++k) {  // the rectangle's least reach along u_k beyond the outline's
    const Eigen::Vector2d& u = direction(k);
    if (u.x() * (u.x() > 0 ? x0 : x1) + u.y() * (u.y() > 0 ? y0 : y1) > reach_[size_t(k)]) return true;
  }
  return false;
}

}  // namespace atlas
