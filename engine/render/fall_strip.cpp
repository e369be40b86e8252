#include "engine/render/fall_strip.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Geometry>

#include "engine/image/contact_sheet.h"
#include "engine/render/orbit_cameras.h"
#include "engine/render/render_view.h"
#include "engine/sim/placed_body.h"

namespace atlas {

Image fall_strip(const Mesh& mesh, const MassProperties& mp, const PhysicsProfile& profile, const Platform& platform,
                 ContactSet contacts, const SimSettings& sim, const FallStripSettings& s,
                 std::vector<std::string>* warnings) {
  constexpr double kStripSample = 0.01;
  if (s.times.empty()) throw std::invalid_argument("fall strip: no times");
  std::vector<int> samples;
  for (double t : s.times) {
    const double k = std::round(t / kStripSample);
    if (t < 0 || std::abs(k * kStripSample - t) > 1e-9)
      throw std::invalid_argument("fall strip: time " + std::to_string(t) + " s is not a multiple of 0.01 s");
    samples.push_back(int(k));
  }
  const PlacedBody body(mesh, mp, profile, platform, contacts);
  SimSettings run = sim;
  run.sample_dt = kStripSample;
  run.T = kStripSample * *std::max_element(samples.begin(), samples.end());
  if (run.T == 0) run.T = kStripSample;
  run = body.resolved(run);
  const BodyRun recorded = body.record(0, 0, run);

  // One camera for every frame: it sees a sphere around the start that holds the body lying down.
  const Eigen::Vector3d lo = mesh.V.colwise().minCoeff(), hi = mesh.V.colwise().maxCoeff();
  const double reach = 0.8 * std::max((hi - lo).norm(), 1e-6);
  const Eigen::Vector3d centre(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), 0.35 * (hi.z() - lo.z()));
  const double distance = reach / std::sin(0.5 * s.fovy_deg * std::numbers::pi / 180);
  const Camera camera = orbit_camera(s.azimuth_deg, s.elevation_deg, distance, s.fovy_deg, centre, s.size, s.size);
  Ground ground;
  ground.sphere = platform.kind == Platform::Kind::kSphere;
  ground.point = platform.point;
  ground.normal = platform.normal;
  ground.radius = platform.radius;
  ground.checker = std::max(hi.z() - lo.z(), 1e-6) / 4;
  ground.extent = 2.5 * reach;
  ShadeSettings shade;
  shade.spp = s.spp;
  shade.depth = false;

  std::vector<Image> frames;
  for (int k : samples) {
    const SimState<double>& state =
        recorded.trajectory.states.at(size_t(std::min<size_t>(size_t(k), recorded.trajectory.states.size() - 1)));
    Mesh posed = mesh;
    const Eigen::Matrix3d R = state.q.toRotationMatrix();
    posed.V = ((mesh.V.rowwise() - mp.com.transpose()) * R.transpose()).rowwise() + state.x_com.transpose();
    const RenderScene scene(posed, frames.empty() ? warnings : nullptr, ground, BvhBuild::kQuick);
    const Frame f = render_view(scene, camera, shade);
    frames.push_back({f.width, f.height, 3, f.rgb});
  }
  return contact_sheet(frames, int(frames.size()), 2, 1.f);
}

}  // namespace atlas
