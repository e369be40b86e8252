#include "render/render_view.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "parallel/task_pool.h"

namespace atlas {
namespace {

constexpr int kTile = 16;  // pixels per tile side: one batch of coherent rays

/// The stratified grid of spp samples: rows x columns with rows the largest divisor <= sqrt(spp).
std::pair<int, int> sample_grid(int spp) {
  int rows = int(std::sqrt(double(spp)));
  while (spp % rows != 0) --rows;
  return {rows, spp / rows};
}

/// The ground's first hit along o + t d (t > 0), or inf; its normal in *n.
double hit_ground(const Ground& g, const Eigen::Vector3d& o, const Eigen::Vector3d& d, Eigen::Vector3d* n) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (!g.sphere) {
    const double den = g.normal.dot(d);
    if (den >= 0) return inf;  // seen from below or edge-on: not drawn
    const double t = -g.normal.dot(o - g.point) / den;
    *n = g.normal;
    return t > 0 && (o + t * d - g.point).norm() <= g.extent ? t : inf;
  }
  const Eigen::Vector3d& c = g.point;
  const Eigen::Vector3d oc = o - c;
  const double b = oc.dot(d), disc = b * b - (oc.squaredNorm() - g.radius * g.radius);
  if (disc < 0) return inf;
  const double t = -b - std::sqrt(disc);
  if (t <= 0) return inf;
  *n = (o + t * d - c).normalized();
  return t;
}

/// A grey checkerboard over the ground's x and y.
double ground_albedo(const Ground& g, const Eigen::Vector3d& p) {
  const long cell = long(std::floor(p.x() / g.checker)) + long(std::floor(p.y() / g.checker));
  return (cell & 1) ? 0.62 : 0.82;
}

}  // namespace

RenderScene::RenderScene(const Mesh& mesh, std::vector<std::string>* warnings, std::optional<Ground> ground,
                         BvhBuild build)
    : bvh_([&]() -> const Eigen::MatrixX3d& {
             if (mesh.F.rows() == 0 || mesh.V.rows() == 0)
               throw std::invalid_argument(mesh.source + ": the mesh has no triangles to render");
             return mesh.V;
           }(),
           mesh.F, build),
      look_(mesh, warnings),
      ground_(ground) {
  const Eigen::Vector3d lo = mesh.V.colwise().minCoeff(), hi = mesh.V.colwise().maxCoeff();
  bound_centre_ = 0.5 * (lo + hi);
  bound_radius_ = 0.5 * (hi - lo).norm() * (1 + 1e-9) + 1e-12;  // every vertex is inside
}

Frame render_view(const RenderScene& scene, const Camera& camera, const ShadeSettings& settings) {
  if (settings.spp < 1) throw std::invalid_argument("render: spp must be at least 1");
  const int W = camera.width, H = camera.height;
  const auto [rows, cols] = sample_grid(settings.spp);
  const bool centre_in_grid = rows % 2 == 1 && cols % 2 == 1;
  const bool extra_centre = settings.depth && !centre_in_grid;
  const int per_pixel = settings.spp + (extra_centre ? 1 : 0);
  Frame out;
  out.width = W;
  out.height = H;
  out.rgb.assign(size_t(3) * W * H, 0.f);
  out.normal.assign(size_t(3) * W * H, 0.f);
  out.mask.assign(size_t(W) * H, 0.f);
  out.depth.assign(size_t(W) * H, std::numeric_limits<float>::infinity());
  out.rays = (long long)W * H * per_pixel;
  const Eigen::Vector3d origin = camera.position();
  const Eigen::Vector3d bg = settings.background;
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
  // The bounding sphere as the camera sees it: direction to its centre and angular radius.
  const Eigen::Vector3d to_bound_vec = scene.bound_centre() - origin;
  const double to_bound = to_bound_vec.norm();
  const Eigen::Vector3d to_centre = to_bound > 0 ? Eigen::Vector3d(to_bound_vec / to_bound) : Eigen::Vector3d::UnitZ();
  const double alpha = to_bound > scene.bound_radius() ? std::asin(scene.bound_radius() / to_bound) : 0.0;
  std::vector<long long> traced_in_tile(size_t(tiles_x) * tiles_y, 0);
  // Each pixel's sample points (offsets from its corner): the stratified grid, then the centre
  // when the depth pass needs it and the grid has none.
  std::vector<std::pair<double, double>> offsets;
  for (int q = 0; q < rows; ++q)
    for (int p = 0; p < cols; ++p) offsets.emplace_back((p + 0.5) / cols, (q + 0.5) / rows);
  if (extra_centre) offsets.emplace_back(0.5, 0.5);
  parallel_for(size_t(tiles_x) * tiles_y, [&](size_t tile) {
    const int x0 = int(tile % tiles_x) * kTile, y0 = int(tile / tiles_x) * kTile;
    const int x1 = std::min(W, x0 + kTile), y1 = std::min(H, y0 + kTile);
    // A tile whose rays all pass outside the mesh's bounding sphere is background: no ray is
    // generated. Its rays lie within angle beta of its centre ray; the sphere is seen within
    // alpha of the direction to its centre.
    if (!scene.ground() && to_bound > scene.bound_radius()) {
      const Eigen::Vector3d mid = camera.ray(0.5 * (x0 + x1), 0.5 * (y0 + y1));
      double beta = 0;
      for (const Eigen::Vector3d& corner : {camera.ray(x0, y0), camera.ray(x1, y0), camera.ray(x0, y1), camera.ray(x1, y1)})
        beta = std::max(beta, std::acos(std::clamp(corner.dot(mid), -1.0, 1.0)));
      const double theta = std::acos(std::clamp(mid.dot(to_centre), -1.0, 1.0));
      if (theta > alpha + beta + 1e-9) {
        for (int j = y0; j < y1; ++j)
          for (int i = x0; i < x1; ++i) {
            const size_t px = size_t(j) * W + i;
            for (int c = 0; c < 3; ++c) out.rgb[3 * px + c] = out.normal[3 * px + c] = float(bg(c));
          }
        return;
      }
    }
    // Directions without the normalisation Embree does not need.
    struct Buffers {
      std::vector<Eigen::Vector3d> dirs, traced;
      std::vector<RayHit> hits, traced_hits;
      std::vector<int> traced_index;
    };
    thread_local Buffers buffers;
    std::vector<Eigen::Vector3d>& dirs = buffers.dirs;
    std::vector<RayHit>& hits = buffers.hits;
    dirs.clear();
    for (int j = y0; j < y1; ++j)
      for (int i = x0; i < x1; ++i)
        for (const auto& [ox, oy] : offsets) dirs.push_back(camera.direction(i + ox, j + oy));
    // Rays that miss the mesh's bounding sphere are background without a traversal; the rest go
    // to Embree in image order (neighbours are coherent).
    std::vector<Eigen::Vector3d>& traced = buffers.traced;
    std::vector<RayHit>& traced_hits = buffers.traced_hits;
    std::vector<int>& traced_index = buffers.traced_index;
    traced.clear();
    traced_index.clear();
    hits.assign(dirs.size(), RayHit{});
    const Eigen::Vector3d oc = origin - scene.bound_centre();
    const double c = oc.squaredNorm() - scene.bound_radius() * scene.bound_radius();
    for (size_t k = 0; k < dirs.size(); ++k) {
      const double b = oc.dot(dirs[k]);
      if (c > 0 && (b > 0 || b * b < c * dirs[k].squaredNorm())) continue;  // outside the sphere, not heading into it
      traced.push_back(dirs[k]);
      traced_index.push_back(int(k));
    }
    traced_hits.resize(traced.size());
    traced_in_tile[tile] = (long long)traced.size();
    scene.bvh().intersect(origin, traced.data(), int(traced.size()), traced_hits.data());
    for (size_t k = 0; k < traced.size(); ++k) hits[size_t(traced_index[k])] = traced_hits[k];
    size_t r = 0;
    for (int j = y0; j < y1; ++j)
      for (int i = x0; i < x1; ++i) {
        Eigen::Vector3d rgb = Eigen::Vector3d::Zero(), nrm = Eigen::Vector3d::Zero();
        int covered = 0;
        double centre_t = std::numeric_limits<double>::infinity();
        for (int k = 0; k < per_pixel; ++k, ++r) {
          if (hits[r].triangle < 0 && !scene.ground()) {  // background: the common case, kept cheap
            if (k < settings.spp) {
              rgb += bg;
              nrm += bg;
            }
            continue;  // a missed centre ray leaves depth at inf
          }
          const Eigen::Vector3d d = dirs[r].normalized();
          double t = hits[r].triangle >= 0 ? hits[r].t : std::numeric_limits<double>::infinity();
          Eigen::Vector3d n, albedo;
          bool on_ground = false;
          if (scene.ground()) {
            Eigen::Vector3d gn;
            const double tg = hit_ground(*scene.ground(), origin, d, &gn);
            if (tg < t) {
              t = tg;
              n = gn;
              albedo = Eigen::Vector3d::Constant(ground_albedo(*scene.ground(), origin + tg * d));
              on_ground = true;
            }
          }
          const bool is_centre = extra_centre ? k == settings.spp : (centre_in_grid && k == (rows / 2) * cols + cols / 2);
          if (is_centre) centre_t = t;
          if (k >= settings.spp) continue;  // the extra centre ray serves the depth pass only
          if (!std::isfinite(t)) {
            rgb += bg;
            nrm += bg;
            continue;
          }
          if (!on_ground) {
            n = scene.look().normal(hits[r].triangle, hits[r].u, hits[r].v);
            albedo = scene.look().albedo(hits[r].triangle, hits[r].u, hits[r].v);
          }
          if (n.dot(d) > 0) n = -n;  // the side the camera sees
          const double light = settings.ambient + (1 - settings.ambient) * std::max(0.0, -n.dot(d));
          rgb += albedo * light;
          nrm += 0.5 * (n + Eigen::Vector3d::Ones());
          ++covered;
        }
        const size_t px = size_t(j) * W + i;
        const double inv = 1.0 / settings.spp;
        for (int c = 0; c < 3; ++c) {
          out.rgb[3 * px + c] = float(std::clamp(rgb(c) * inv, 0.0, 1.0));
          out.normal[3 * px + c] = float(std::clamp(nrm(c) * inv, 0.0, 1.0));
        }
        out.mask[px] = float(covered * inv);
        if (settings.depth) out.depth[px] = float(centre_t);
      }
  });
  for (long long n : traced_in_tile) out.traced += n;
  return out;
}

}  // namespace atlas
