// Closed-form test solids as triangle meshes (outward winding unless a function says otherwise).
#pragma once

#include "engine/mesh/mesh.h"

namespace atlas::test {

/// The one triangle (0, 0, 0), (1, 0, 0), (0, 1, 0), wound to face +z.
Mesh unit_triangle();

/// Axis-aligned box of size sx × sy × sz centred at `c`, each face split into n × n quads.
Mesh box(double sx, double sy, double sz, const Eigen::Vector3d& c = Eigen::Vector3d::Zero(), int n = 1);

/// Geodesic sphere of radius r: an icosahedron subdivided `levels` times, projected to the sphere.
Mesh sphere(double r, int levels);

/// Torus about the z axis, tube radius r around a circle of radius R; nu × nv quads.
Mesh torus(double R, double r, int nu, int nv);

/// Cone with its apex at the origin pointing down (-z) and base disc of radius r at z = h.
Mesh cone(double r, double h, int segments);

/// Closed cylinder of radius r from z = 0 to z = h about the z axis; the top is moved by
/// shear * h in x (a leaning prism when shear != 0). Side split into `stacks` rings of quads.
Mesh cylinder(double r, double h, int segments, double shear = 0, int stacks = 1);

/// Concatenates b into a (a's vertex indices first); flips b's winding if `invert_b`.
Mesh merge(const Mesh& a, const Mesh& b, bool invert_b);

/// The rotation by `a` radians about the x axis.
Eigen::Matrix3d about_x(double a);

/// `m` moved so its lowest vertex is on z = 0.
Mesh on_ground(Mesh m);

/// A copy rotated by R about the origin.
Mesh rotated(const Mesh& m, const Eigen::Matrix3d& R);

}  // namespace atlas::test
