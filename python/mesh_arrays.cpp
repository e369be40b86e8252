#include "python/mesh_arrays.h"

#include <cmath>
#include <nanobind/stl/string.h>
#include <stdexcept>
#include <vector>

#include "engine/mesh/load_mesh.h"

namespace nb = nanobind;

namespace atlas::python {
namespace {

/// A numpy array that owns `values`, of the given shape.
template <class T>
nb::object owned_array(std::vector<T>&& values, std::initializer_list<size_t> shape) {
  auto* data = new std::vector<T>(std::move(values));
  nb::capsule owner(data, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::cast(nb::ndarray<nb::numpy, T>(data->data(), shape, owner));
}

/// The row-major values of a column-major matrix.
template <class Matrix>
std::vector<typename Matrix::Scalar> row_major(const Matrix& M) {
  std::vector<typename Matrix::Scalar> out(size_t(M.rows() * M.cols()));
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (Eigen::Index j = 0; j < M.cols(); ++j) out[size_t(i * M.cols() + j)] = M(i, j);
  return out;
}

/// An optional float64 array attribute of `object` with `cols` columns and `rows` rows.
Eigen::MatrixXd optional_rows(nb::handle object, const char* name, Eigen::Index rows, int cols) {
  nb::object value = object.attr(name);
  if (value.is_none()) return Eigen::MatrixXd(0, cols);
  using Array = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
  Array a;
  if (!nb::try_cast(value, a) || a.shape(1) != size_t(cols) || a.shape(0) != size_t(rows))
    throw std::invalid_argument(std::string(name) + " must be a float64 array of shape (" + std::to_string(rows) +
                                ", " + std::to_string(cols) + ") or None");
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) M(i, j) = a.data()[i * cols + j];
  return M;
}

}  // namespace

Eigen::MatrixX3d vertex_matrix(const VertexArray& V, const char* name) {
  Eigen::MatrixX3d M(Eigen::Index(V.shape(0)), 3);
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (int j = 0; j < 3; ++j) {
      const double x = V.data()[i * 3 + j];
      if (!std::isfinite(x))
        throw std::invalid_argument(std::string(name) + ": vertex " + std::to_string(i) + ", coordinate " +
                                    std::to_string(j) + " is not a finite number");
      M(i, j) = x;
    }
  return M;
}

Eigen::MatrixX3i face_matrix(const FaceArray& F, Eigen::Index vertices) {
  if (F.shape(0) == 0) throw std::invalid_argument("F: no faces");
  Eigen::MatrixX3i M(Eigen::Index(F.shape(0)), 3);
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    for (int j = 0; j < 3; ++j) {
      const int32_t k = F.data()[i * 3 + j];
      if (k < 0 || k >= vertices)
        throw std::invalid_argument("F: face " + std::to_string(i) + " refers to vertex " + std::to_string(k) +
                                    " but " + std::to_string(vertices) + " are defined");
      M(i, j) = k;
    }
  return M;
}

std::string os_string(nb::handle text) {
  if (nb::isinstance<nb::bytes>(text)) {
    const nb::bytes b = nb::borrow<nb::bytes>(text);
    return std::string(b.c_str(), b.size());
  }
  if (!nb::isinstance<nb::str>(text)) throw std::invalid_argument("expected a path (str or bytes)");
  const nb::bytes b = nb::steal<nb::bytes>(PyUnicode_EncodeFSDefault(text.ptr()));
  if (!b.is_valid()) throw nb::python_error();
  return std::string(b.c_str(), b.size());
}

nb::object os_str(const std::string& bytes) {
  PyObject* s = PyUnicode_DecodeFSDefaultAndSize(bytes.data(), Py_ssize_t(bytes.size()));
  if (s == nullptr) throw nb::python_error();
  return nb::steal(s);
}

MeshArgument mesh_argument(nb::handle object) {
  MeshArgument out;
  if (nb::isinstance<nb::bytes>(object) || nb::isinstance<nb::str>(object)) {
    out.path = os_string(object);
    return out;
  }
  VertexArray V;
  FaceArray F;
  if (!nb::try_cast(object.attr("V"), V)) throw std::invalid_argument("V must be a float64 array of shape (n, 3)");
  if (!nb::try_cast(object.attr("F"), F)) throw std::invalid_argument("F must be an int32 array of shape (m, 3)");
  Mesh m;
  m.V = vertex_matrix(V);
  m.F = face_matrix(F, m.V.rows());
  m.UV = optional_rows(object, "UV", m.V.rows(), 2);
  m.C = optional_rows(object, "C", m.V.rows(), 3);
  nb::object texture = object.attr("texture");
  if (!texture.is_none()) m.texture = os_string(texture);
  m.source = os_string(object.attr("source"));
  nb::ndarray<const double, nb::shape<3>, nb::c_contig, nb::device::cpu> origin;
  if (!nb::try_cast(object.attr("centroid_origin"), origin))
    throw std::invalid_argument("centroid_origin must be a float64 array of shape (3,)");
  m.centroid_origin = {origin(0), origin(1), origin(2)};
  if (!m.centroid_origin.allFinite()) throw std::invalid_argument("centroid_origin is not finite");
  out.mesh = std::move(m);
  return out;
}

Mesh resolve(const MeshArgument& a) { return a.mesh ? *a.mesh : load_mesh(a.path); }

nb::object numpy_matrix(const Eigen::MatrixXd& M) {
  return owned_array(row_major(M), {size_t(M.rows()), size_t(M.cols())});
}

nb::dict mesh_dict(const Mesh& m) {
  nb::dict d;
  d["V"] = owned_array(row_major(m.V), {size_t(m.V.rows()), 3});
  d["F"] = owned_array(row_major(m.F), {size_t(m.F.rows()), 3});
  d["UV"] = m.UV.rows() > 0 ? owned_array(row_major(m.UV), {size_t(m.UV.rows()), 2}) : nb::none();
  d["C"] = m.C.rows() > 0 ? owned_array(row_major(m.C), {size_t(m.C.rows()), 3}) : nb::none();
  d["texture"] = m.texture.empty() ? nb::none() : os_str(m.texture);
  d["centroid_origin"] =
      owned_array(std::vector<double>{m.centroid_origin.x(), m.centroid_origin.y(), m.centroid_origin.z()}, {3});
  d["source"] = os_str(m.source);
  return d;
}

}  // namespace atlas::python
