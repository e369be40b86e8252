#include "engine/query/embree_scene.h"

#include <xmmintrin.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <embree3/rtcore.h>

namespace atlas {
namespace {

/// Vertices and triangles stored row by row: a triangle's corners are read together.
using RowsX3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using RowsX3i = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// The process's Embree device. Builds run on the calling thread ("threads=1"), so the task pool
/// stays the only scheduler and results do not depend on Embree's threads.
RTCDevice device() {
  static RTCDevice d = [] {
    RTCDevice made = rtcNewDevice("threads=1,set_affinity=0");
    if (!made)
      throw std::runtime_error("Embree: rtcNewDevice failed (error " + std::to_string(rtcGetDeviceError(nullptr)) +
                               ")");
    return made;
  }();
  return d;
}

/// What a point query carries through Embree's callback.
struct Search {
  const RowsX3d* V;
  const RowsX3i* T;
  Eigen::Vector3d q;
  double margin;  ///< added to the culling radius: the float BVH may be off by this much
  ClosestPoint best;
};

bool visit(RTCPointQueryFunctionArguments* args) {
  Search& s = *static_cast<Search*>(args->userPtr);
  const RowsX3d& V = *s.V;
  const Eigen::Vector3i t = s.T->row(args->primID);
  const Eigen::Vector3d p = closest_on_triangle(s.q, V.row(t(0)), V.row(t(1)), V.row(t(2)));
  const double d = (p - s.q).norm();
  // Ties keep the lower triangle index, whatever order the BVH visits them in.
  if (d < s.best.distance || (d == s.best.distance && int(args->primID) < s.best.triangle)) {
    s.best = {d, p, int(args->primID)};
    args->query->radius = float(d + s.margin);
    return true;
  }
  return false;
}

}  // namespace

struct EmbreeScene::Impl {
  RowsX3d V;
  RowsX3i T;
  RTCScene scene = nullptr;
  double margin = 0;
};

EmbreeScene::EmbreeScene(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& T, BvhBuild build)
    : impl_(std::make_unique<Impl>()) {
  if (T.rows() == 0) throw std::invalid_argument("EmbreeScene: no triangles");
  if (T.minCoeff() < 0 || T.maxCoeff() >= V.rows())
    throw std::invalid_argument("EmbreeScene: a triangle indexes outside V");
  impl_->V = V;
  impl_->T = T;
  RTCGeometry g = rtcNewGeometry(device(), RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), V.rows()));
  auto* ib = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), T.rows()));
  double scale = 0;
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int k = 0; k < 3; ++k) {
      vb[3 * i + k] = float(V(i, k));
      scale = std::max(scale, std::abs(V(i, k)));
    }
  for (Eigen::Index f = 0; f < T.rows(); ++f)
    for (int k = 0; k < 3; ++k) ib[3 * f + k] = unsigned(T(f, k));
  rtcCommitGeometry(g);
  impl_->scene = rtcNewScene(device());
  rtcAttachGeometry(impl_->scene, g);
  rtcReleaseGeometry(g);
  rtcSetSceneBuildQuality(impl_->scene, build == BvhBuild::kForRays ? RTC_BUILD_QUALITY_MEDIUM : RTC_BUILD_QUALITY_LOW);
  rtcCommitScene(impl_->scene);
  // float rounding of the vertices moves a triangle's bounds by about 2^-24 of the coordinates'
  // size; a margin well above that keeps every triangle nearer than the best one in the search.
  impl_->margin = 1e-5 * (scale > 0 ? scale : 1.0);
}

EmbreeScene::~EmbreeScene() {
  if (impl_ && impl_->scene) rtcReleaseScene(impl_->scene);
}

ClosestPoint EmbreeScene::closest(const Eigen::Vector3d& q) const {
  return closest(q, std::numeric_limits<double>::infinity());
}

ClosestPoint EmbreeScene::closest(const Eigen::Vector3d& q, double bound) const {
  Search s{&impl_->V, &impl_->T, q, impl_->margin, {std::numeric_limits<double>::infinity(), q, -1}};
  RTCPointQuery query;
  query.x = float(q.x());
  query.y = float(q.y());
  query.z = float(q.z());
  query.time = 0;
  query.radius = std::isfinite(bound) ? float(bound + impl_->margin) : std::numeric_limits<float>::infinity();
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(impl_->scene, &query, &context, visit, &s);
  return s.best;
}

void EmbreeScene::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d* directions, int n,
                            RayHit* hits) const {
  // Packets of 16 neighbouring rays (Embree's AVX-512 packet traversal, emulated where the CPU has
  // none), the last one partly masked.
  constexpr int kPacket = 16;
  // Embree wants denormals flushed to zero while it traverses; every other computation here and
  // in the caller keeps the mode it had.
  const unsigned saved_csr = _mm_getcsr();
  const unsigned flush_csr = saved_csr | 0x8040;  // flush to zero (bit 15), denormals are zero (bit 6)
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const float ox = float(origin.x()), oy = float(origin.y()), oz = float(origin.z());
  alignas(64) int valid[kPacket];
  alignas(64) RTCRayHit16 r;
  for (int i = 0; i < kPacket; ++i) {  // what Embree leaves as it is, set once
    r.ray.org_x[i] = ox;
    r.ray.org_y[i] = oy;
    r.ray.org_z[i] = oz;
    r.ray.tnear[i] = 0;
    r.ray.time[i] = 0;
    r.ray.mask[i] = 0xFFFFFFFFu;
    r.ray.id[i] = unsigned(i);
    r.ray.flags[i] = 0;
  }
  for (int start = 0; start < n; start += kPacket) {
    const int m = std::min(kPacket, n - start);
    for (int i = 0; i < kPacket; ++i) {
      const bool on = i < m;
      valid[i] = on ? -1 : 0;
      const Eigen::Vector3d& d = directions[start + (on ? i : 0)];
      r.ray.dir_x[i] = float(d.x());
      r.ray.dir_y[i] = float(d.y());
      r.ray.dir_z[i] = float(d.z());
      r.ray.tfar[i] = std::numeric_limits<float>::infinity();
      r.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
      r.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    _mm_setcsr(flush_csr);
    rtcIntersect16(valid, impl_->scene, &context, &r);
    _mm_setcsr(saved_csr);
    for (int i = 0; i < m; ++i) {
      RayHit& h = hits[start + i];
      h = RayHit{};
      if (r.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
      h.triangle = int(r.hit.primID[i]);
      h.t = double(r.ray.tfar[i]) * directions[start + i].norm();  // Embree's t is in units of the direction's length
      h.u = r.hit.u[i];
      h.v = r.hit.v[i];
    }
  }
}

Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;  // vertex a's region
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;  // vertex b's region
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;  // edge ab
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;  // vertex c's region
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;  // edge ac
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);  // edge bc
  const double denom = 1.0 / (va + vb + vc);  // inside the face
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace atlas
