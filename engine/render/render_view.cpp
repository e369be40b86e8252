#include "engine/render/render_view.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>

#include "engine/parallel/task_pool.h"
#include "engine/render/image_outline.h"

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
    : bvh_(
          [&]() -> const Eigen::MatrixX3d& {
            if (mesh.F.rows() == 0 || mesh.V.rows() == 0)
              throw std::invalid_argument(mesh.source + ": the mesh has no triangles to render");
            return mesh.V;
          }(),
          mesh.F, build),
      look_(mesh, warnings),
      ground_(ground) {
  outline_ = outline_points(mesh.V);
}

Frame render_view(const RenderScene& scene, const Camera& camera, const ShadeSettings& settings) {
  if (settings.spp < 1) throw std::invalid_argument("render: spp must be at least 1");
  const int W = camera.width, H = camera.height;
  const auto grid = sample_grid(settings.spp);
  const int rows = grid.first, cols = grid.second;  // named, not bound: clang 14 lambdas cannot capture bindings
  const bool centre_in_grid = rows % 2 == 1 && cols % 2 == 1;
  const bool extra_centre = settings.depth && !centre_in_grid;
  const int per_pixel = settings.spp + (extra_centre ? 1 : 0);
  Frame out;
  out.width = W;
  out.height = H;
  // Every pixel starts as background (rgb and normal), uncovered and at infinite depth; the
  // rays that meet something overwrite theirs.
  const Eigen::Vector3d bg = settings.background;
  std::vector<float> bg_row(size_t(3) * W);
  for (size_t k = 0; k < bg_row.size(); ++k) bg_row[k] = float(bg(Eigen::Index(k % 3)));
  out.rgb.resize(size_t(3) * W * H);
  for (int j = 0; j < H; ++j) std::copy(bg_row.begin(), bg_row.end(), out.rgb.begin() + std::ptrdiff_t(3) * W * j);
  out.normal = out.rgb;
  out.mask.assign(size_t(W) * H, 0.f);
  out.depth.assign(size_t(W) * H, std::numeric_limits<float>::infinity());
  out.rays = (long long)W * H * per_pixel;
  const Eigen::Vector3d origin = camera.position();
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
  const ImageOutline outline(camera, scene.outline());
  std::vector<long long> traced_in_tile(size_t(tiles_x) * tiles_y, 0);
  // camera.direction(x, y) = d0 + dx x + dy y, without its divisions per ray.
  const Eigen::Vector3d dx = camera.c2w.block<3, 1>(0, 0) / camera.focal,
                        dy = -camera.c2w.block<3, 1>(0, 1) / camera.focal;
  const Eigen::Vector3d d0 = -camera.c2w.block<3, 1>(0, 2) - dx * (0.5 * W) - dy * (0.5 * H);
  // Each pixel's sample points (offsets from its corner): the stratified grid, then the centre
  // when the depth pass needs it and the grid has none.
  std::vector<std::pair<double, double>> offsets;
  for (int q = 0; q < rows; ++q)
    for (int p = 0; p < cols; ++p) offsets.emplace_back((p + 0.5) / cols, (q + 0.5) / rows);
  if (extra_centre) offsets.emplace_back(0.5, 0.5);
  // Per sample row (pixel row j, sample k at j * per_pixel + k): where its rays can meet the mesh.
  std::vector<std::pair<double, double>> spans(size_t(H) * size_t(per_pixel));
  for (int j = 0; j < H; ++j)
    for (int k = 0; k < per_pixel; ++k) spans[size_t(j * per_pixel + k)] = outline.span(j + offsets[size_t(k)].second);
  parallel_for(size_t(tiles_x) * tiles_y, [&](size_t tile) {
    const int x0 = int(tile % tiles_x) * kTile, y0 = int(tile / tiles_x) * kTile;
    const int x1 = std::min(W, x0 + kTile), y1 = std::min(H, y0 + kTile);
    // A tile outside the outline is background, and no ray is generated.
    if (!scene.ground() && outline.misses(x0, y0, x1, y1)) return;
    struct Buffers {
      std::vector<std::pair<int, int>> pixels;
      std::vector<Eigen::Vector3d> traced;
      std::vector<RayHit> traced_hits;
      std::vector<int> traced_index;
      std::vector<const RayHit*> sample_hits;
    };
    thread_local Buffers buffers;
    // The tile's pixels in blocks of 4 x 4, so that at 1 spp a packet of 16 rays is one block.
    std::vector<std::pair<int, int>>& pixels = buffers.pixels;
    pixels.clear();
    for (int by = y0; by < y1; by += 4)
      for (int bx = x0; bx < x1; bx += 4)
        for (int j = by; j < std::min(by + 4, y1); ++j)
          for (int i = bx; i < std::min(bx + 4, x1); ++i) pixels.emplace_back(i, j);
    // Rays outside the outline are background without a traversal; the rest go to Embree
    // in that order (neighbours are coherent). Directions are not normalised: Embree does not
    // need it.
    std::vector<Eigen::Vector3d>& traced = buffers.traced;
    std::vector<RayHit>& traced_hits = buffers.traced_hits;
    std::vector<int>& traced_index = buffers.traced_index;
    traced.clear();
    traced_index.clear();
    int ray = 0;
    for (const auto& [i, j] : pixels)
      for (int k = 0; k < per_pixel; ++k, ++ray) {
        const auto& [ox, oy] = offsets[size_t(k)];
        const auto& [lo, hi] = spans[size_t(j * per_pixel + k)];
        if (i + ox >= lo && i + ox <= hi) {
          traced.push_back(d0 + dx * (i + ox) + dy * (j + oy));
          traced_index.push_back(ray);
        }
      }
    traced_hits.resize(traced.size());
    traced_in_tile[tile] = (long long)traced.size();
    scene.bvh().intersect(origin, traced.data(), int(traced.size()), traced_hits.data());
    for (const RayHit& h : traced_hits)
      if (h.triangle >= 0) scene.look().prefetch(h.triangle);
    // The traced rays are a subsequence of the tile's rays: one cursor walks both.
    std::vector<const RayHit*>& sample_hits = buffers.sample_hits;
    sample_hits.resize(size_t(per_pixel));
    size_t next = 0;
    ray = 0;
    const double inv = 1.0 / settings.spp;
    for (const auto& [i, j] : pixels) {
      bool any = false;
      for (int k = 0; k < per_pixel; ++k, ++ray) {
        const RayHit* h = nullptr;
        if (next < traced_index.size() && traced_index[next] == ray) h = &traced_hits[next++];
        if (h != nullptr && h->triangle < 0) h = nullptr;
        sample_hits[size_t(k)] = h;
        any = any || h != nullptr;
      }
      if (!any && !scene.ground()) continue;  // background, as the frame starts: the common case
      const size_t px = size_t(j) * W + i;
      Eigen::Vector3d rgb = Eigen::Vector3d::Zero(), nrm = Eigen::Vector3d::Zero();
      int covered = 0;
      double centre_t = std::numeric_limits<double>::infinity();
      for (int k = 0; k < per_pixel; ++k) {
        const RayHit* h = sample_hits[size_t(k)];
        const Eigen::Vector3d d =
            (d0 + dx * (i + offsets[size_t(k)].first) + dy * (j + offsets[size_t(k)].second)).normalized();
        double t = h != nullptr ? h->t : std::numeric_limits<double>::infinity();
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
          n = scene.look().normal(h->triangle, h->u, h->v);
          albedo = scene.look().albedo(h->triangle, h->u, h->v);
        }
        if (n.dot(d) > 0) n = -n;  // the side the camera sees
        const double light = settings.ambient + (1 - settings.ambient) * std::max(0.0, -n.dot(d));
        rgb += albedo * light;
        nrm += 0.5 * (n + Eigen::Vector3d::Ones());
        ++covered;
      }
      for (int ch = 0; ch < 3; ++ch) {
        out.rgb[3 * px + ch] = float(std::clamp(rgb(ch) * inv, 0.0, 1.0));
        out.normal[3 * px + ch] = float(std::clamp(nrm(ch) * inv, 0.0, 1.0));
      }
      out.mask[px] = float(covered * inv);
      if (settings.depth) out.depth[px] = float(centre_t);
    }
  });
  for (long long n : traced_in_tile) out.traced += n;
  return out;
}

}  // namespace atlas
