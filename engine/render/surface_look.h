// What a mesh looks like to the renderer: smooth vertex normals, and an albedo from its texture
// (an OBJ material's map_Kd through its UVs, filtered bilinearly by OpenImageIO), else its vertex
// colours, else a neutral grey.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/mesh/mesh.h"

namespace atlas {

/// The grey of a surface with neither texture nor vertex colours.
inline constexpr double kNeutralAlbedo = 0.7;

/// Normals and albedo of one mesh, for lookups at (triangle, barycentric u, v).
class SurfaceLook {
 public:
  /// Prepares `mesh` (V, F, UV, C and texture are read; the mesh need not outlive this). A texture
  /// that is missing or unreadable adds a warning naming the file to *warnings and falls back to
  /// the vertex colours or grey.
  SurfaceLook(const Mesh& mesh, std::vector<std::string>* warnings);
  ~SurfaceLook();
  SurfaceLook(SurfaceLook&&) noexcept;
  SurfaceLook& operator=(SurfaceLook&&) noexcept;

  /// "texture", "vertex colours" or "grey".
  const char* albedo_source() const;

  /// The albedo (RGB in [0, 1], the texture's values as stored) at barycentric (u, v) of triangle `face`.
  Eigen::Vector3d albedo(int face, double u, double v) const;

  /// The unit shading normal at barycentric (u, v) of triangle `face`: its corners' normals (the
  /// area-weighted normals of the faces around each corner's position that turn less than 60
  /// degrees from this face, over every copy of the position so UV seams do not show)
  /// interpolated; the face's own normal where they cancel.
  Eigen::Vector3d normal(int face, double u, double v) const;

  /// Asks the processor to fetch what normal() and albedo() of `face` will read (a hint that
  /// changes no result: hits in an image are scattered over the mesh).
  void prefetch(int face) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace atlas
