#include "engine/render/surface_look.h"

#include <array>
#include <filesystem>
#include <map>
#include <optional>

#include <Eigen/Geometry>

#include "engine/image/oiio_library.h"

namespace atlas {

struct SurfaceLook::Impl {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> V, C;  // row by row: a face's corners are read together
  std::vector<Eigen::Vector3d> N;                                  // 3 per face: its corners' normals
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> F;
  Eigen::MatrixX2d UV;
  std::unique_ptr<OiioTexture> texture;  // read whole into memory, so lookups are const and thread-safe
};

namespace {

/// The cosine of the crease angle: faces meeting at a sharper angle keep their own normals.
constexpr double kCreaseCos = 0.5;  // 60 degrees

/// Per-corner normals (3 rows per face): at each corner, the area-weighted normals of the faces
/// around that position (every copy of it, so UV seams do not show) that turn less than the
/// crease angle from this face. Smooth surfaces shade smooth; a box keeps flat faces.
std::vector<Eigen::Vector3d> corner_normals(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  std::map<std::array<double, 3>, int> position_of;
  std::vector<int> group(size_t(V.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    group[size_t(i)] =
        position_of.emplace(std::array<double, 3>{V(i, 0), V(i, 1), V(i, 2)}, int(position_of.size())).first->second;
  Eigen::MatrixX3d face_n(F.rows(), 3);  // twice the area times the unit normal
  std::vector<std::vector<int>> faces_at(position_of.size());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    face_n.row(f) = (b - a).cross(c - a).transpose();
    for (int k = 0; k < 3; ++k) faces_at[size_t(group[size_t(F(f, k))])].push_back(int(f));
  }
  std::vector<Eigen::Vector3d> N(size_t(3 * F.rows()), Eigen::Vector3d::Zero());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::RowVector3d own = face_n.row(f);
    const double own_len = own.norm();
    for (int k = 0; k < 3; ++k) {
      Eigen::RowVector3d sum = Eigen::RowVector3d::Zero();
      for (int g : faces_at[size_t(group[size_t(F(f, k))])]) {
        const Eigen::RowVector3d n = face_n.row(g);
        const double len = n.norm();
        if (len > 0 && own_len > 0 && n.dot(own) > kCreaseCos * len * own_len) sum += n;
      }
      if (sum.norm() > 0) N[size_t(3 * f + k)] = sum.normalized().transpose();
    }
  }
  return N;
}

}  // namespace

SurfaceLook::SurfaceLook(const Mesh& mesh, std::vector<std::string>* warnings) : impl_(std::make_unique<Impl>()) {
  impl_->V = mesh.V;
  impl_->F = mesh.F;
  impl_->N = corner_normals(mesh.V, mesh.F);
  if (mesh.C.rows() == mesh.V.rows()) impl_->C = mesh.C;
  if (!mesh.texture.empty()) {
    auto warn = [&](const std::string& why) {
      if (warnings != nullptr) warnings->push_back("texture " + mesh.texture + ": " + why + "; rendering without it");
    };
    if (mesh.UV.rows() != mesh.V.rows()) {
      warn("the mesh has no texture coordinates");
    } else if (!std::filesystem::is_regular_file(mesh.texture)) {
      warn("no such file");
    } else {
      try {
        impl_->texture = std::make_unique<OiioTexture>(mesh.texture);
      } catch (const std::runtime_error& e) {
        warn(std::string("cannot be read (") + e.what() + ")");
      }
      if (impl_->texture) {
        impl_->UV = mesh.UV;
      }
    }
  }
}

SurfaceLook::~SurfaceLook() = default;
SurfaceLook::SurfaceLook(SurfaceLook&&) noexcept = default;
SurfaceLook& SurfaceLook::operator=(SurfaceLook&&) noexcept = default;

const char* SurfaceLook::albedo_source() const {
  return impl_->texture ? "texture" : impl_->C.rows() > 0 ? "vertex colours" : "grey";
}

Eigen::Vector3d SurfaceLook::albedo(int face, double u, double v) const {
  const Impl& m = *impl_;
  if (!m.texture && m.C.rows() == 0) return Eigen::Vector3d::Constant(kNeutralAlbedo);
  const Eigen::Vector3i t = m.F.row(face);
  const double w = 1 - u - v;
  if (m.texture) {
    const Eigen::Vector2d uv = w * m.UV.row(t(0)) + u * m.UV.row(t(1)) + v * m.UV.row(t(2));
    float px[4] = {0, 0, 0, 0};
    // OBJ's v runs up from the image's bottom row; NDC t runs down from its top.
    m.texture->sample(float(uv.x()), float(1 - uv.y()), px);
    if (m.texture->channels() < 3) return Eigen::Vector3d::Constant(px[0]);
    return Eigen::Vector3d(px[0], px[1], px[2]).cwiseMax(0.0).cwiseMin(1.0);
  }
  if (m.C.rows() > 0) return w * m.C.row(t(0)) + u * m.C.row(t(1)) + v * m.C.row(t(2));
  return Eigen::Vector3d::Constant(kNeutralAlbedo);
}

void SurfaceLook::prefetch(int face) const {
  const Eigen::Vector3d* corner = &impl_->N[size_t(3 * face)];
  __builtin_prefetch(corner);
  __builtin_prefetch(corner + 2);
}

Eigen::Vector3d SurfaceLook::normal(int face, double u, double v) const {
  const Impl& m = *impl_;
  const Eigen::Vector3d* corner = &m.N[size_t(3 * face)];
  const Eigen::Vector3d n = (1 - u - v) * corner[0] + u * corner[1] + v * corner[2];
  if (n.squaredNorm() > 1e-24) return n.normalized();
  const Eigen::Vector3i t = m.F.row(face);
  const Eigen::Vector3d a = m.V.row(t(0)), b = m.V.row(t(1)), c = m.V.row(t(2));
  const Eigen::Vector3d g = (b - a).cross(c - a);
  return g.norm() > 0 ? Eigen::Vector3d(g.normalized()) : Eigen::Vector3d::UnitZ();
}

}  // namespace atlas
