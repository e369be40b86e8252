// The Atlas3D losses as refine evaluates them (docs/protocol.md §5), each a value and its gradient
// with respect to every vertex: stand (through the simulation), stable, normal and b_lap.
#include <cmath>
#include <nanobind/stl/string.h>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/mesh/convention_mass_properties.h"
#include "engine/mesh/load_upright.h"
#include "engine/sim/platform.h"
#include "methods/atlas3d/l_b_lap.h"
#include "methods/atlas3d/l_normal.h"
#include "methods/atlas3d/l_stable.h"
#include "methods/atlas3d/l_stand.h"
#include "python/bindings.h"
#include "python/engine_call.h"
#include "python/json_arguments.h"
#include "python/mesh_arrays.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace atlas::python {
namespace {

/// The mesh of (V, F) with the point its atlas3d centroid is taken about: `origin` (a file's
/// origin; None: (0, 0, 0)) for an open surface, the vertex mean for a closed one, on the ground.
Mesh loss_mesh(const VertexArray& V, const FaceArray& F, nb::handle origin) {
  Mesh mesh;
  mesh.V = vertex_matrix(V);
  mesh.F = face_matrix(F, mesh.V.rows());
  mesh.source = "V";
  if (!origin.is_none()) {
    nb::ndarray<const double, nb::shape<3>, nb::c_contig, nb::device::cpu> o;
    if (!nb::try_cast(origin, o)) throw std::invalid_argument("centroid_origin must be a float64 array of shape (3,)");
    mesh.centroid_origin = {o(0), o(1), o(2)};
  }
  mesh.centroid_origin = atlas3d_centroid_point(mesh);
  return mesh;
}

/// The mass and inertia L_stand holds (options held_mass, kg, and held_inertia, 9 numbers in
/// kg m^2, row-major), or none.
std::optional<MassProperties> held_mass_inertia(const Options& o) {
  const double mass = o.get("held_mass", 0.0);
  if (mass == 0.0) return std::nullopt;
  const std::vector<double> inertia = o.get("held_inertia", std::vector<double>{});
  if (!(mass > 0) || inertia.size() != 9)
    throw std::invalid_argument("held_mass_inertia: expected (mass > 0, 3 x 3 inertia)");
  MassProperties held;
  held.mass = mass;
  held.inertia = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(inertia.data());
  return held;
}

nb::tuple value_and_gradient(const LossValue& lv) { return nb::make_tuple(lv.value, numpy_matrix(lv.gradient)); }

/// What a training loop keeps between L_stand calls on its iterates of one mesh: the contact
/// candidates' clustering, refit from call to call instead of cut anew (l_stand.h).
struct StandLayout {
  CandidateLayout layout;
};

}  // namespace

void bind_losses(nb::module_& m) {
  nb::class_<StandLayout>(m, "StandLayout",
                          "The contact candidates' clustering L_stand keeps from call to call on the iterates of one "
                          "mesh (one per training loop; not to be shared between threads). The loss does not depend "
                          "on it, only its cost: a call with it refits the clustering instead of building it.")
      .def(nb::init<>())
      .def_prop_ro(
          "points", [](const StandLayout& l) { return l.layout.clusters.order.size(); },
          "how many vertices the kept clustering holds (0 before the first call)");
  m.def(
      "stand",
      [](const VertexArray& V, const FaceArray& F, nb::handle origin, const std::string& options, int threads,
         nb::handle layout) {
        const Options o(options);
        StandLayout* kept = nullptr;
        if (!layout.is_none() && !nb::try_cast(layout, kept))
          throw std::invalid_argument("layout must be an atlas_bench.losses.StandLayout or None");
        Mesh mesh = loss_mesh(V, F, origin);
        LossValue lv;
        {
          EngineCall call(threads);
          StandSettings st;
          st.dt = o.get("dt", st.dt);
          if (!(st.dt > 0)) throw std::invalid_argument("dt must be positive");
          st.T = std::max(1.0, std::round(o.get("T", st.T) / st.dt)) * st.dt;  // as refine rounds it
          st.profile = physics_profile(o.get("profile", std::string("atlas3d")));
          st.platform = parse_platform(o.get("platform", std::string("plane")));
          st.held_mass_inertia = held_mass_inertia(o);
          // Dropped onto the ground as refine drops each iterate: the lowest vertex on z = 0.
          Eigen::Index lowest = 0;
          const double z = mesh.V.col(2).minCoeff(&lowest);
          mesh.V.col(2).array() -= z;
          mesh.centroid_origin.z() -= z;
          lv = L_stand(mesh, st, kept != nullptr ? &kept->layout : nullptr);
          // The drop moves every vertex with the lowest one: the value's derivative there also
          // carries minus the whole z gradient (refine applies L_stand's gradient without it).
          lv.gradient(lowest, 2) -= lv.gradient.col(2).sum();
        }
        return value_and_gradient(lv);
      },
      "V"_a, "F"_a, "centroid_origin"_a.none(), "options"_a, "threads"_a, "layout"_a.none(),
      "L_stand after T seconds of the simulation, the mesh dropped onto its platform, and dL/dV.");
  m.def(
      "mass_properties",
      [](const VertexArray& V, const FaceArray& F, nb::handle origin, const std::string& profile_name) {
        const Mesh mesh = loss_mesh(V, F, origin);
        const PhysicsProfile profile = physics_profile(profile_name);
        const MassProperties mp = mass_properties(mesh, profile.mass, profile.density);
        nb::dict out;
        out["mass"] = mp.mass;
        out["volume"] = mp.volume;
        out["com"] = numpy_matrix(Eigen::MatrixX3d(mp.com.transpose())).attr("reshape")(3);
        out["inertia"] = numpy_matrix(Eigen::MatrixX3d(mp.inertia));
        return out;
      },
      "V"_a, "F"_a, "centroid_origin"_a.none(), "profile"_a,
      "The body's mass, volume, centre of mass and inertia about it in a profile's convention.");
  m.def(
      "stable",
      [](const VertexArray& V, const FaceArray& F, nb::handle origin, const std::string& options) {
        const Options o(options);
        const Mesh mesh = loss_mesh(V, F, origin);
        StableSettings st;
        st.azimuths = o.get("azimuths", st.azimuths);
        st.tilts = o.get("tilts", st.tilts);
        st.max_tilt = o.get("max_tilt", st.max_tilt);
        if (st.azimuths < 1 || st.tilts < 1 || !(st.max_tilt > 0))
          throw std::invalid_argument("azimuths and tilts must be at least 1 and max_tilt positive");
        LossValue lv;
        {
          EngineCall call(1);
          lv = L_stable(mesh.V, mesh.F, st, mesh.centroid_origin);
        }
        return value_and_gradient(lv);
      },
      "V"_a, "F"_a, "centroid_origin"_a.none(), "options"_a, "L_stable and dL/dV.");
  m.def(
      "normal",
      [](const VertexArray& V, const FaceArray& F) {
        const Eigen::MatrixX3d X = vertex_matrix(V);
        const Eigen::MatrixX3i T = face_matrix(F, X.rows());
        LossValue lv;
        {
          EngineCall call(1);
          lv = L_normal(X, T);
        }
        return value_and_gradient(lv);
      },
      "V"_a, "F"_a, "L_normal and dL/dV.");
  m.def(
      "b_lap",
      [](const VertexArray& V, const FaceArray& F, const std::string& options) {
        const Options o(options);
        const Eigen::MatrixX3d X = vertex_matrix(V);
        const Eigen::MatrixX3i T = face_matrix(F, X.rows());
        BLapSettings st;
        const std::string form = o.get("form", std::string("abs_z"));
        if (form != "abs_z" && form != "norm")
          throw std::invalid_argument("form '" + form + "': expected abs_z or norm");
        st.form = form == "norm" ? BLapForm::norm : BLapForm::abs_z;
        st.bottom_fraction = o.get("bottom_fraction", st.bottom_fraction);
        if (!(st.bottom_fraction >= 0 && st.bottom_fraction <= 1))
          throw std::invalid_argument("bottom_fraction must be within [0, 1]");
        LossValue lv;
        {
          EngineCall call(1);
          lv = L_b_lap(X, T, st);
        }
        return value_and_gradient(lv);
      },
      "V"_a, "F"_a, "options"_a, "L_b-lap and dL/dV.");
}

}  // namespace atlas::python
