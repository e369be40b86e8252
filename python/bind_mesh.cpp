// place and the mesh check (atlas_bench.load_mesh, atlas_bench.place, atlas_bench.Mesh).
#include <nanobind/stl/string.h>
#include <stdexcept>
#include <string>

#include "engine/mesh/load_upright.h"
#include "engine/sim/physics_profile.h"
#include "python/bindings.h"
#include "python/engine_call.h"
#include "python/mesh_arrays.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace atlas::python {

void bind_mesh(nb::module_& m) {
  m.def(
      "place",
      [](nb::handle mesh, const std::string& up, double extent, const std::string& profile, const std::string& frame) {
        if (frame != "upright" && frame != "atlas3d")
          throw std::invalid_argument("frame '" + frame + "': expected upright or atlas3d");
        const MeshArgument arg = mesh_argument(mesh);
        Mesh placed;
        {
          EngineCall call(1);
          const PhysicsProfile p = physics_profile(profile);
          placed = resolve(arg);
          make_upright(placed, up, p.mass, extent);
          if (frame == "atlas3d") to_atlas3d_frame(placed);
        }
        return mesh_dict(placed);
      },
      "mesh"_a, "up"_a, "extent"_a, "profile"_a, "frame"_a,
      "The mesh z-up and placed upright, as `atlas-bench place` writes it: a dict of its arrays.");
  m.def(
      "check_mesh", [](const VertexArray& V, const FaceArray& F) { face_matrix(F, vertex_matrix(V).rows()); }, "V"_a,
      "F"_a, "Raises ValueError unless V is finite and every index of F is a vertex of V.");
}

}  // namespace atlas::python
