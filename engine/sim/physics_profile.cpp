#include "engine/sim/physics_profile.h"

#include <stdexcept>

namespace atlas {

PhysicsProfile physics_profile(const std::string& name) {
  PhysicsProfile p;
  p.name = name;
  if (name == "atlas3d") {
    // Warp 1.0.2 ModelBuilder shape defaults, which is what touched Atlas3D's rigid body.
    return p;
  }
  if (name == "atlas3d-paper-params") {
    // The values the paper's appendix lists (Atlas3D's soft_contact_* settings).
    p.material = ContactMaterial{1e3, 2.0, 1e3, 0.5};
    return p;
  }
  if (name == "exact") {
    p.mass = MassConvention::kExact;
    return p;
  }
  throw std::invalid_argument("unknown physics profile '" + name + "' (known: atlas3d, atlas3d-paper-params, exact)");
}

std::vector<std::string> physics_profile_names() { return {"atlas3d", "atlas3d-paper-params", "exact"}; }

double default_step(const PhysicsProfile& profile) { return profile.mass == MassConvention::kExact ? 0.0 : 1e-3; }

}  // namespace atlas
