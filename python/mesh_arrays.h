// Meshes and arrays across the Python boundary: a mesh argument (a file's path, or an
// atlas_bench.Mesh's numpy arrays) in, and a mesh as a dict of numpy arrays out.
#pragma once

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "engine/mesh/mesh.h"

namespace atlas::python {

/// V: #V by 3 float64, row-major (numpy's (n, 3)).
using VertexArray = nanobind::ndarray<const double, nanobind::shape<-1, 3>, nanobind::c_contig, nanobind::device::cpu>;
/// F: #F by 3 int32, row-major.
using FaceArray = nanobind::ndarray<const int32_t, nanobind::shape<-1, 3>, nanobind::c_contig, nanobind::device::cpu>;

/// V as an Eigen matrix. Throws std::invalid_argument naming `name` for a coordinate that is not finite.
Eigen::MatrixX3d vertex_matrix(const VertexArray& V, const char* name = "V");

/// F as an Eigen matrix. Throws std::invalid_argument naming the face when an index is not a
/// vertex of the `vertices` given, or when there is no face.
Eigen::MatrixX3i face_matrix(const FaceArray& F, Eigen::Index vertices);

/// A path (str or bytes) as the OS names it: a str is encoded as os.fsencode does, so a name of
/// bytes that are not UTF-8 (held by Python as surrogates) comes back byte for byte.
std::string os_string(nanobind::handle text);

/// OS bytes (a path) as a Python str, decoded as os.fsdecode does.
nanobind::object os_str(const std::string& bytes);

/// A mesh named by a Python argument: a file (read when resolved) or arrays (copied at once).
struct MeshArgument {
  std::string path;          ///< the file (bytes as the OS names it), when the argument was a path
  std::optional<Mesh> mesh;  ///< the arrays, when it was an atlas_bench.Mesh
};

/// Reads a Python mesh argument with the GIL held: a path (str or bytes) or an object
/// with V, F, UV, C, texture, centroid_origin and source (atlas_bench.Mesh). Throws
/// std::invalid_argument for arrays of the wrong shape or type, indices out of range or
/// coordinates that are not finite.
MeshArgument mesh_argument(nanobind::handle object);

/// The mesh of `argument`, as a file gives it (load_mesh) or as its arrays are; without the GIL.
Mesh resolve(const MeshArgument& argument);

/// `mesh` as the dict atlas_bench.Mesh is built from: V (n, 3) float64, F (m, 3) int32, UV
/// (n, 2) or None, C (n, 3) or None, texture, centroid_origin (3,), source. With the GIL.
nanobind::dict mesh_dict(const Mesh& mesh);

/// A new numpy float64 array of M's shape (row-major, as numpy's default) holding its values.
nanobind::object numpy_matrix(const Eigen::MatrixXd& M);

}  // namespace atlas::python
