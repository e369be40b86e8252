// Open surfaces (docs/protocol.md §2.3): one body model on every path. The TRD run is the φ = (0, 0) trial step
// for step, at any file offset; the atlas3d centroid is taken about the ground point under the
// file's origin and moves with every placement; profile exact weighs the capped solid.
#include <cmath>
#include <filesystem>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "engine/mesh/boundary_loops.h"
#include "engine/mesh/convention_mass_properties.h"
#include "engine/mesh/load_upright.h"
#include "engine/mesh/place_upright.h"
#include "engine/mesh/save_obj.h"
#include "engine/sim/place_on_platform.h"
#include "engine/sim/placed_body.h"
#include "metrics/perturbation_success.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

/// The box without the faces of its top (z = max): an open-topped box, one boundary loop.
Mesh open_box(double sx, double sy, double sz, int n = 1) {
  const Mesh box = test::box(sx, sy, sz, Eigen::Vector3d::Zero(), n);
  Mesh out = box;
  Eigen::Index kept = 0;
  for (Eigen::Index f = 0; f < box.F.rows(); ++f) {
    bool top = true;
    for (int k = 0; k < 3; ++k) top = top && box.V(box.F(f, k), 2) > 0.5 * sz - 1e-12;
    if (!top) out.F.row(kept++) = box.F.row(f);
  }
  out.F.conservativeResize(kept, 3);
  return out;
}

/// A cup: a cylinder wall of radius r and height h with a bottom disc, open at the top.
Mesh open_cup(double r, double h, int segments) {
  Mesh m;
  m.V.resize(2 * segments + 1, 3);
  for (int i = 0; i < segments; ++i) {
    const double a = 2 * M_PI * i / segments;
    m.V.row(i) << r * std::cos(a), r * std::sin(a), 0;
    m.V.row(segments + i) << r * std::cos(a), r * std::sin(a), h;
  }
  m.V.row(2 * segments) << 0, 0, 0;
  m.F.resize(3 * segments, 3);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    m.F.row(3 * i) << i, j, segments + j;  // wall, outward
    m.F.row(3 * i + 1) << i, segments + j, segments + i;
    m.F.row(3 * i + 2) << 2 * segments, j, i;  // bottom, facing down
  }
  return m;
}

/// `m` written as an OBJ with every vertex moved by `offset`, loaded upright (atlas3d profile).
Mesh loaded_at(const Mesh& m, const Eigen::Vector3d& offset, const std::string& name) {
  Mesh moved = m;
  moved.V.rowwise() += offset.transpose();
  const std::string path = (std::filesystem::temp_directory_path() / (name + ".obj")).string();
  save_obj(moved, path);
  Mesh up = load_upright(path, "+z", MassConvention::kAtlas3d);
  std::filesystem::remove(path);
  return up;
}

TEST(BoundaryLoops, AnOpenBoxHasOneLoopAndAClosedOneNone) {
  EXPECT_TRUE(boundary_loops(test::box(1, 1, 1).F).empty());
  const auto loops = boundary_loops(open_box(1, 1, 1, 3).F);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 12u);  // 3 edges per side of the top rim
  EXPECT_EQ(boundary_loops(open_cup(0.3, 0.5, 24).F).size(), 1u);
}

TEST(OpenMeshes, TheTrdRunIsTheZeroTiltTrialStepForStep) {
  const PhysicsProfile p = physics_profile("atlas3d");
  const Mesh shapes[] = {open_box(0.6, 0.4, 0.8, 2), open_cup(0.25, 0.6, 32)};
  const Eigen::Vector3d offsets[] = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.7, -0.4, 2.5)};
  int s = 0;
  for (const Mesh& shape : shapes) {
    for (const Eigen::Vector3d& offset : offsets) {
      const Mesh up = loaded_at(shape, offset, "open_" + std::to_string(s++));
      const PlacedBody body(up, mass_properties(up, p.mass, p.density), p, ground_plane());
      const BodyRun trd = body.record(0, 0, SimSettings{});
      PerturbationSettings st;
      st.early_exit = false;
      st.record_samples = true;
      const TrialResult trial = run_trial(body, 0, 0, st);
      ASSERT_EQ(trial.samples.size() + 1, trd.trajectory.states.size());
      for (size_t k = 0; k < trial.samples.size(); ++k) {
        const SimState<double>& x = trd.trajectory.states[k + 1];
        ASSERT_EQ(body.top_height(x), trial.samples[k].height) << "shape " << s << ", sample " << k;
      }
      StepObserver nothing;
      bool fell_back = false;
      const LoopEnd end = body.run(body.start(0, 0), SimSettings{}, nothing, &fell_back);
      EXPECT_EQ(trd.trajectory.states.back().q.coeffs(), end.state.q.coeffs());
      EXPECT_EQ(trd.trajectory.states.back().x_com, end.state.x_com);
    }
  }
}

TEST(OpenMeshes, TheCentroidIsTakenAboutTheGroundPointUnderTheFileOrigin) {
  const Mesh box = open_box(0.6, 0.4, 0.8, 2);
  for (const Eigen::Vector3d offset : {Eigen::Vector3d(0.3, -0.2, 0.0), Eigen::Vector3d(-1.0, 0.5, 4.0)}) {
    Mesh file = box;
    file.V.rowwise() += offset.transpose();
    const Mesh up = loaded_at(box, offset, "open_origin");
    const Eigen::Vector3d t = (up.V.row(0) - file.V.row(0)).transpose();  // the placement load_upright applied
    const Eigen::Vector3d about(0, 0, file.V.col(2).minCoeff());
    const Eigen::Vector3d expected = signed_volume_centroid(file.V, file.F, about) + t;
    EXPECT_LT((mass_properties(up, MassConvention::kAtlas3d, 1000).com - expected).norm(), 1e-12);
    EXPECT_LT((up.centroid_origin - (about + t)).norm(), 1e-12);
  }
  // A height offset changes nothing: the point is on the ground under the origin.
  const Mesh a = loaded_at(box, Eigen::Vector3d(0.3, -0.2, 0.0), "open_z0");
  const Mesh b = loaded_at(box, Eigen::Vector3d(0.3, -0.2, 5.0), "open_z5");
  EXPECT_LT((a.V - b.V).cwiseAbs().maxCoeff(), 1e-12);
  // A sideways offset moves the open box's centre of mass relative to it (Atlas3D's formula).
  const Mesh c = loaded_at(box, Eigen::Vector3d(0.0, 0.0, 0.0), "open_c");
  EXPECT_GT((a.V - c.V).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(OpenMeshes, EveryPlacementCarriesTheSameBody) {
  const Mesh up = loaded_at(open_cup(0.25, 0.6, 32), Eigen::Vector3d(0.2, 0.1, 0), "open_cup");
  const MassProperties mp = mass_properties(up, MassConvention::kAtlas3d, 1000);
  Mesh moved = up;  // carried away (vertices and the centroid's point together) and placed back
  moved.V.rowwise() += Eigen::RowVector3d(0.5, -0.3, 0.2);
  moved.centroid_origin += Eigen::Vector3d(0.5, -0.3, 0.2);
  const Eigen::Vector3d t = place_upright(moved, Eigen::Vector3d(0.5, -0.3, 0.2) + mp.com);
  EXPECT_LT((mass_properties(moved, MassConvention::kAtlas3d, 1000).com - mp.com).norm(), 1e-12) << t.transpose();
  const Platform incline = parse_platform("incline:10");
  const Mesh on = place_on_platform(up, mp.com, incline);
  const Eigen::Matrix3d R = platform_alignment(incline).toRotationMatrix();
  // place_on_platform maps v to R (v - com) + c; the centre of mass must land on c.
  const Eigen::Vector3d c = on.V.row(0).transpose() - R * (up.V.row(0).transpose() - mp.com);
  const MassProperties mp_on = mass_properties(on, MassConvention::kAtlas3d, 1000);
  EXPECT_LT((mp_on.com - c).norm(), 1e-12);
  EXPECT_NEAR(mp_on.mass, mp.mass, 1e-12 * mp.mass);
}

TEST(ExactProfile, AnOpenToppedBoxIsWeighedAsTheBox) {
  for (int n : {1, 3}) {
    const MassProperties mp = mass_properties(open_box(1, 1, 1, n), MassConvention::kExact, 1000);
    EXPECT_EQ(mp.capped_loops, 1);
    EXPECT_NEAR(mp.mass, 1000, 1e-9);
    EXPECT_LT(mp.com.norm(), 1e-12);
    EXPECT_LT((mp.inertia - Eigen::Matrix3d::Identity() * (1000.0 / 6.0)).cwiseAbs().maxCoeff(), 1e-9);
  }
  const MassProperties closed = mass_properties(test::box(1, 1, 1), MassConvention::kExact, 1000);
  EXPECT_EQ(closed.capped_loops, 0);
  // The cup is the capped cylinder: pi r^2 h.
  const MassProperties cup = mass_properties(open_cup(0.25, 0.6, 64), MassConvention::kExact, 1000);
  const double polygon_area = 0.5 * 64 * 0.25 * 0.25 * std::sin(2 * M_PI / 64);
  EXPECT_NEAR(cup.mass, 1000 * polygon_area * 0.6, 1e-9);
  EXPECT_NEAR(cup.com.z(), 0.3, 1e-12);
}

}  // namespace
}  // namespace atlas
