#include "tests/support/shapes.h"

#include <cmath>
#include <map>
#include <vector>

namespace atlas::test {

Mesh unit_triangle() {
  Mesh m;
  m.V.resize(3, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  m.F.resize(1, 3);
  m.F << 0, 1, 2;
  return m;
}
namespace {

Mesh from_lists(const std::vector<Eigen::Vector3d>& v, const std::vector<Eigen::Vector3i>& f) {
  Mesh m;
  m.source = "test-shape";
  m.V.resize(static_cast<Eigen::Index>(v.size()), 3);
  m.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) m.V.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  for (size_t i = 0; i < f.size(); ++i) m.F.row(static_cast<Eigen::Index>(i)) = f[i].transpose();
  return m;
}

}  // namespace

Mesh box(double sx, double sy, double sz, const Eigen::Vector3d& c, int n) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  std::map<std::tuple<long, long, long>, int> index;  // shared grid points across faces
  auto vertex = [&](int i, int j, int k) {
    const auto key = std::make_tuple(long(i), long(j), long(k));
    auto it = index.find(key);
    if (it != index.end()) return it->second;
    v.emplace_back(c.x() + sx * (double(i) / n - 0.5), c.y() + sy * (double(j) / n - 0.5),
                   c.z() + sz * (double(k) / n - 0.5));
    index[key] = static_cast<int>(v.size()) - 1;
    return index[key];
  };
  // For each axis and side, a grid of quads; winding chosen so normals point outwards.
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      for (int a = 0; a < n; ++a) {
        for (int b = 0; b < n; ++b) {
          auto at = [&](int da, int db) {
            int g[3];
            g[axis] = side * n;
            g[(axis + 1) % 3] = a + da;
            g[(axis + 2) % 3] = b + db;
            return vertex(g[0], g[1], g[2]);
          };
          const int p00 = at(0, 0), p10 = at(1, 0), p11 = at(1, 1), p01 = at(0, 1);
          if (side == 1) {
            f.emplace_back(p00, p10, p11);
            f.emplace_back(p00, p11, p01);
          } else {
            f.emplace_back(p00, p11, p10);
            f.emplace_back(p00, p01, p11);
          }
        }
      }
    }
  }
  return from_lists(v, f);
}

Mesh sphere(double r, int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> f = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                    {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& p : v) p.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[static_cast<size_t>(a)] + v[static_cast<size_t>(b)]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> g;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      g.emplace_back(tri[0], a, c);
      g.emplace_back(tri[1], b, a);
      g.emplace_back(tri[2], c, b);
      g.emplace_back(a, b, c);
    }
    f = g;
  }
  for (auto& p : v) p *= r;
  return from_lists(v, f);
}

Mesh torus(double R, double r, int nu, int nv) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i < nu; ++i) {
    const double u = 2 * M_PI * i / nu;
    for (int j = 0; j < nv; ++j) {
      const double w = 2 * M_PI * j / nv;
      v.emplace_back((R + r * std::cos(w)) * std::cos(u), (R + r * std::cos(w)) * std::sin(u), r * std::sin(w));
    }
  }
  auto id = [&](int i, int j) { return ((i % nu) * nv) + (j % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      f.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      f.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return from_lists(v, f);
}

Mesh cone(double r, double h, int segments) {
  std::vector<Eigen::Vector3d> v = {{0, 0, 0}, {0, 0, h}};  // apex, base centre
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * M_PI * i / segments;
    v.emplace_back(r * std::cos(a), r * std::sin(a), h);
  }
  for (int i = 0; i < segments; ++i) {
    const int p = 2 + i, q = 2 + (i + 1) % segments;
    f.emplace_back(0, q, p);  // side, seen from outside (below)
    f.emplace_back(1, p, q);  // base, facing +z
  }
  return from_lists(v, f);
}

Mesh cylinder(double r, double h, int segments, double shear, int stacks) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  for (int ring = 0; ring <= stacks; ++ring) {
    const double z = h * ring / stacks;
    for (int i = 0; i < segments; ++i) {
      const double a = 2 * M_PI * i / segments;
      v.emplace_back(r * std::cos(a) + shear * z, r * std::sin(a), z);
    }
  }
  const int bottom = int(v.size()), top = bottom + 1;
  v.emplace_back(0, 0, 0);
  v.emplace_back(shear * h, 0, h);
  for (int ring = 0; ring < stacks; ++ring)
    for (int i = 0; i < segments; ++i) {
      const int a = ring * segments + i, b = ring * segments + (i + 1) % segments;
      f.emplace_back(a, b, b + segments);
      f.emplace_back(a, b + segments, a + segments);
    }
  for (int i = 0; i < segments; ++i) {
    f.emplace_back(bottom, (i + 1) % segments, i);
    f.emplace_back(top, stacks * segments + i, stacks * segments + (i + 1) % segments);
  }
  return from_lists(v, f);
}

Mesh merge(const Mesh& a, const Mesh& b, bool invert_b) {
  Mesh m;
  m.source = a.source;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, b.V;
  Eigen::MatrixX3i fb = b.F.array() + static_cast<int>(a.V.rows());
  if (invert_b) fb.col(1).swap(fb.col(2));
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, fb;
  return m;
}

Eigen::Matrix3d about_x(double a) {
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
  return R;
}

Mesh on_ground(Mesh m) {
  m.V.col(2).array() -= m.V.col(2).minCoeff();
  return m;
}

Mesh rotated(const Mesh& m, const Eigen::Matrix3d& R) {
  Mesh out = m;
  out.V = (m.V * R.transpose()).eval();
  return out;
}

}  // namespace atlas::test
