// A picture of the physics: the TRD run's body at a few moments, side by side, from one fixed
// camera, standing on its platform.
#pragma once

#include <string>
#include <vector>

#include "engine/image/image.h"
#include "engine/mesh/mass_properties.h"
#include "engine/mesh/mesh.h"
#include "engine/sim/build_sim_model.h"
#include "engine/sim/physics_profile.h"
#include "engine/sim/platform.h"
#include "engine/sim/simulate.h"

namespace atlas {

/// The moments and the camera.
struct FallStripSettings {
  std::vector<double> times{0, 0.25, 0.5, 1, 2};  ///< seconds; multiples of 0.01 s
  int size = 256;                                 ///< each frame is size x size pixels
  double azimuth_deg = -90;                       ///< the camera's side: -90 looks from -y, so +x runs to the right
  double elevation_deg = 15;
  double fovy_deg = 40;
  int spp = 4;
};

/// The frames of the run of the upright `mesh` (mass properties `mp`) on `platform` under
/// `profile` with the TRD run's step `sim` (T and sample step are the strip's own): the body's
/// pose from the simulator at each time, the platform drawn as a checkerboard. One camera frames
/// the space the body can fall into (its height around its start). Throws IntegrationUnstable when
/// the run diverges, std::invalid_argument for a time that is negative or off the 0.01 s grid.
Image fall_strip(const Mesh& mesh, const MassProperties& mp, const PhysicsProfile& profile, const Platform& platform,
                 ContactSet contacts, const SimSettings& sim, const FallStripSettings& settings,
                 std::vector<std::string>* warnings);

}  // namespace atlas
