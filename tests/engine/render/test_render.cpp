// The renderer against geometric truth: camera frames from the formulas, a sphere's silhouette
// area, a plane's normal colour and ray distance, texels through UVs, which side view 0 sees,
// and byte-identical output whatever the thread count.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <OpenImageIO/imagebuf.h>
#include <gtest/gtest.h>

#include "engine/image/write_image.h"
#include "engine/mesh/mass_properties.h"
#include "engine/parallel/task_pool.h"
#include "engine/render/fall_strip.h"
#include "engine/render/image_outline.h"
#include "engine/render/orbit_cameras.h"
#include "engine/render/render_view.h"
#include "engine/render/render_views.h"
#include "engine/sim/physics_profile.h"
#include "tests/support/shapes.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = std::numbers::pi;

/// A fresh empty folder under the system's temporary folder.
std::string fresh_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("atlas-render-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The quad x = 0, |y|, |z| <= h facing +x; u runs along +y and v along +z, (0, 0) at (y, z) = (-h, -h).
Mesh quad_facing_x(double h) {
  Mesh m;
  m.V.resize(4, 3);
  m.V << 0, -h, -h, 0, h, -h, 0, h, h, 0, -h, h;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 2, 3;  // counter-clockwise seen from +x
  m.UV.resize(4, 2);
  m.UV << 0, 0, 1, 0, 1, 1, 0, 1;
  m.source = "quad";
  return m;
}

TEST(OrbitCameras, FramesFollowThreestudiosFormulas) {
  OrbitRig rig;  // 120 views, 15 degrees, distance 2, fovy 70
  const Eigen::Vector3d centre(0.1, -0.2, 0.4);
  const std::vector<Camera> cams = orbit_cameras(rig, centre, 512, 512);
  ASSERT_EQ(cams.size(), 120u);
  for (int k : {0, 1, 30, 77, 119}) {
    const double a = 3.0 * k * kPi / 180, e = 15 * kPi / 180;
    const Eigen::Vector3d pos =
        centre + 2.0 * Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    const Eigen::Vector3d f = (centre - pos).normalized();
    const Eigen::Vector3d r = f.cross(Eigen::Vector3d::UnitZ()).normalized();
    const Eigen::Vector3d u = r.cross(f);
    Eigen::Matrix4d want = Eigen::Matrix4d::Identity();
    want.block<3, 1>(0, 0) = r;
    want.block<3, 1>(0, 1) = u;
    want.block<3, 1>(0, 2) = -f;
    want.block<3, 1>(0, 3) = pos;
    EXPECT_NEAR((cams[size_t(k)].c2w - want).norm(), 0, 1e-12) << "view " << k;
    EXPECT_NEAR(cams[size_t(k)].azimuth_deg, 3.0 * k, 1e-12);
    EXPECT_NEAR(cams[size_t(k)].focal, 256 / std::tan(35 * kPi / 180), 1e-9);
    // The centre pixel's ray (between the four middle pixels) looks at the centre.
    EXPECT_NEAR((cams[size_t(k)].ray(256, 256) - f).norm(), 0, 1e-12);
  }
  const nlohmann::json j = cameras_json(cams);
  EXPECT_EQ(j["views"].size(), 120u);
  EXPECT_DOUBLE_EQ(j["views"][30]["c2w"][0][3].get<double>(), cams[30].c2w(0, 3));
  EXPECT_THROW(orbit_camera(0, 90, 2, 70, centre, 64, 64), std::invalid_argument);
}

TEST(Render, SphereSilhouetteCoversTheProjectedDisc) {
  const double r = 0.5, d = 2.0, fovy = 70;
  const Mesh sphere = test::sphere(r, 6);  // 81920 triangles: its silhouette is the sphere's to 1e-4
  const RenderScene scene(sphere, nullptr);
  ShadeSettings shade;
  shade.spp = 16;
  for (int size : {128, 256})
    for (double azimuth : {0.0, 123.0}) {
      const Camera cam = orbit_camera(azimuth, 15, d, fovy, Eigen::Vector3d::Zero(), size, size);
      const Frame f = render_view(scene, cam, shade);
      double covered = 0;
      for (float m : f.mask) covered += m;
      // The silhouette cone's half-angle is asin(r/d); on the image plane it is a circle of
      // radius f tan(asin(r/d)), f = (H/2) / tan(fovy/2).
      const double R = 0.5 * size * std::tan(std::asin(r / d)) / std::tan(0.5 * fovy * kPi / 180);
      EXPECT_NEAR(covered / (kPi * R * R), 1.0, 0.01) << size << " px, azimuth " << azimuth;
    }
}

TEST(Render, OutlineCullingDropsNoHit) {
  // A torus with a box beside it: concave, asymmetric, and much of the image is empty.
  const Mesh m =
      test::merge(test::torus(0.35, 0.1, 48, 24), test::box(0.2, 0.2, 0.5, Eigen::Vector3d(0.6, 0, 0.1)), false);
  const RenderScene scene(m, nullptr);
  ShadeSettings shade;
  shade.spp = 1;
  shade.depth = false;
  const int size = 96;
  for (double azimuth : {0.0, 45.0, 200.0}) {
    const Camera cam = orbit_camera(azimuth, 15, 2.0, 70, Eigen::Vector3d(0.1, 0, 0), size, size);
    const Frame f = render_view(scene, cam, shade);
    const ImageOutline outline(cam, scene.outline());  // as the render culls
    // Every pixel-centre ray, given to Embree without any culling, as the reference.
    std::vector<Eigen::Vector3d> dirs;
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i) dirs.push_back(cam.direction(i + 0.5, j + 0.5));
    std::vector<RayHit> hits(dirs.size());
    scene.bvh().intersect(cam.position(), dirs.data(), int(dirs.size()), hits.data());
    int hit = 0, inside = 0, lost = 0, mismatched = 0;
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i) {
        const size_t px = size_t(j) * size + i;
        const auto [lo, hi] = outline.span(j + 0.5);
        const bool in = i + 0.5 >= lo && i + 0.5 <= hi;
        inside += in;
        if (hits[px].triangle >= 0) {
          ++hit;
          lost += !in;
        }
        mismatched += (hits[px].triangle >= 0) != (f.mask[px] > 0);
      }
    EXPECT_EQ(lost, 0) << "azimuth " << azimuth;
    EXPECT_EQ(mismatched, 0) << "azimuth " << azimuth;  // the render's mask is the unculled one
    EXPECT_GT(hit, size * size / 40) << "azimuth " << azimuth;
    EXPECT_LT(inside, 3 * hit) << "azimuth " << azimuth;  // the outline is tight: most of the empty image is culled
    EXPECT_EQ(f.traced, inside) << "azimuth " << azimuth;
  }
  // A camera with points behind it culls nothing.
  const Camera close = orbit_camera(0, 0, 0.3, 70, Eigen::Vector3d::Zero(), 16, 16);
  const ImageOutline everywhere(close, m.V);
  EXPECT_FALSE(everywhere.misses(0, 0, 16, 16));
  EXPECT_LE(everywhere.span(8).first, -1e300);
}

TEST(Render, PlaneFacingTheCameraHasItsNormalColourAndRayDistance) {
  const Mesh quad = quad_facing_x(3.0);  // fills the view
  const RenderScene scene(quad, nullptr);
  const Camera cam = orbit_camera(0, 0, 2.0, 70, Eigen::Vector3d::Zero(), 64, 48);
  ShadeSettings shade;
  shade.spp = 4;
  const Frame f = render_view(scene, cam, shade);
  for (int j = 0; j < 48; ++j)
    for (int i = 0; i < 64; ++i) {
      const size_t p = size_t(j) * 64 + i;
      ASSERT_EQ(f.mask[p], 1.f);
      EXPECT_NEAR(f.normal[3 * p + 0], 1.0, 1e-6);  // (n + 1) / 2 for n = +x
      EXPECT_NEAR(f.normal[3 * p + 1], 0.5, 1e-6);
      EXPECT_NEAR(f.normal[3 * p + 2], 0.5, 1e-6);
      const Eigen::Vector3d dir = cam.ray(i + 0.5, j + 0.5);
      EXPECT_NEAR(f.depth[p], 2.0 / -dir.x(), 1e-5);  // distance from (2, 0, 0) to x = 0 along dir
    }
  EXPECT_EQ(f.rays, 64LL * 48 * 5);  // 2 x 2 samples and the pixel-centre ray of the depth pass
}

TEST(Render, TextureTexelsAppearWhereTheUvsMapThem) {
  const std::string dir = fresh_dir("texture");
  // 64 x 64 texels, checker squares of 8 texels: red where (x/8 + y/8) is even, blue otherwise.
  Image tex = Image::filled(64, 64, 3, 0.f);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const bool even = ((x / 8) + (y / 8)) % 2 == 0;
      tex.at(x, y, even ? 0 : 2) = 1.f;
    }
  write_image(dir + "/checker.png", tex);
  Mesh quad = quad_facing_x(0.5);
  quad.texture = dir + "/checker.png";
  std::vector<std::string> warnings;
  const RenderScene scene(quad, &warnings);
  EXPECT_TRUE(warnings.empty());
  EXPECT_STREQ(scene.look().albedo_source(), "texture");
  const Camera cam = orbit_camera(0, 0, 2.0, 40, Eigen::Vector3d::Zero(), 96, 96);
  ShadeSettings shade;
  shade.spp = 1;
  shade.ambient = 1.0;  // colour = albedo
  const Frame f = render_view(scene, cam, shade);
  int checked = 0;
  for (int j = 0; j < 96; ++j)
    for (int i = 0; i < 96; ++i) {
      const Eigen::Vector3d dir = cam.ray(i + 0.5, j + 0.5);
      const Eigen::Vector3d hit = Eigen::Vector3d(2, 0, 0) + (2.0 / -dir.x()) * dir;
      const double u = (hit.y() + 0.5), v = (hit.z() + 0.5);
      if (u <= 0 || u >= 1 || v <= 0 || v >= 1) continue;
      // The texel under (u, v): column u*64, row (1 - v)*64 from the top. Away from square edges
      // bilinear filtering returns that square's colour exactly.
      const double tx = u * 64, ty = (1 - v) * 64;
      const double ex = std::abs(tx / 8 - std::round(tx / 8)) * 8, ey = std::abs(ty / 8 - std::round(ty / 8)) * 8;
      if (ex < 1.0 || ey < 1.0) continue;
      const bool even = ((int(tx) / 8) + (int(ty) / 8)) % 2 == 0;
      const size_t p = size_t(j) * 96 + i;
      EXPECT_NEAR(f.rgb[3 * p + 0], even ? 1.0 : 0.0, 1e-5) << i << "," << j;
      EXPECT_NEAR(f.rgb[3 * p + 2], even ? 0.0 : 1.0, 1e-5) << i << "," << j;
      ++checked;
    }
  EXPECT_GT(checked, 1000);
  fs::remove_all(dir);
}

TEST(Render, MissingTextureWarnsAndRendersGrey) {
  Mesh quad = quad_facing_x(0.5);
  quad.texture = "/nonexistent/texture_kd.jpg";
  std::vector<std::string> warnings;
  const RenderScene scene(quad, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("/nonexistent/texture_kd.jpg"), std::string::npos) << warnings[0];
  EXPECT_STREQ(scene.look().albedo_source(), "grey");
  EXPECT_THROW(RenderScene(Mesh{}, nullptr), std::invalid_argument);
}

TEST(Render, ViewZeroSeesThePlusXSide) {
  // A box on the +x side of the origin only: at azimuth 0 the camera is on +x and meets its face
  // at x = 0.6; at 180 it is on -x and meets the face at x = 0.3.
  const Mesh box = test::box(0.3, 0.3, 0.3, Eigen::Vector3d(0.45, 0, 0));
  const RenderScene scene(box, nullptr);
  const std::vector<Camera> cams = orbit_cameras(OrbitRig{120, 0, 2.0, 70}, Eigen::Vector3d::Zero(), 65, 65);
  ShadeSettings shade;
  shade.spp = 1;
  const Frame front = render_view(scene, cams[0], shade), back = render_view(scene, cams[60], shade);
  const size_t centre = 32 * 65 + 32;
  EXPECT_NEAR(front.depth[centre], 2.0 - 0.6, 1e-5);
  EXPECT_NEAR(back.depth[centre], 2.0 + 0.3, 1e-5);
  // The face seen at view 0 is the +x face: its normal colour is (1, 0.5, 0.5).
  EXPECT_NEAR(front.normal[3 * centre], 1.0, 1e-6);
  EXPECT_NEAR(back.normal[3 * centre], 0.0, 1e-6);
}

TEST(Render, FilesAreByteIdenticalAcrossRunsAndThreadCounts) {
  const Mesh torus = test::torus(0.4, 0.15, 48, 24);
  ViewSettings s;
  s.rig.views = 6;
  s.size = 64;
  s.sheet_every = 2;
  const std::string a = fresh_dir("det-a"), b = fresh_dir("det-b");
  set_worker_threads(1);
  const RenderedViews ra = render_views(torus, s, a);
  set_worker_threads(2);
  const RenderedViews rb = render_views(torus, s, b);
  ASSERT_EQ(ra.files, rb.files);
  EXPECT_EQ(ra.files.size(), 6u * 5 + 4 + 1);  // 4 PNG passes and the EXR per view, 4 sheets, cameras.json
  for (const std::string& name : ra.files) EXPECT_EQ(bytes_of(a + "/" + name), bytes_of(b + "/" + name)) << name;
  // The EXR holds metres, inf for background.
  OIIO::ImageBuf exr(a + "/depth_000.exr");
  ASSERT_TRUE(exr.read(0, 0, true, OIIO::TypeDesc::FLOAT));
  float corner = 0, middle = 0;
  exr.getpixel(0, 0, &corner, 1);
  exr.getpixel(32, 32, &middle, 1);
  EXPECT_TRUE(std::isinf(corner));
  EXPECT_GT(middle, 1.0f);
  EXPECT_LT(middle, 2.0f);
  // A sheet holds every 2nd view of the 6: 3 views side by side.
  OIIO::ImageBuf sheet(a + "/sheet_rgb.png");
  ASSERT_TRUE(sheet.read());
  EXPECT_EQ(sheet.spec().width, 3 * 64);
  EXPECT_EQ(sheet.spec().height, 64);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Render, UnwritableFileLeavesNothingBehind) {
  const std::string dir = fresh_dir("unwritable");
  fs::create_directories(dir + "/taken.png");  // a folder where the image should go
  EXPECT_THROW(write_image(dir + "/taken.png", Image::filled(4, 4, 3, 0.5f)), std::runtime_error);
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += e.path().filename() != "taken.png";
  EXPECT_EQ(entries, 0);
  fs::remove_all(dir);
}

TEST(FallStrip, StandingBoxStaysAndTippingSlabFalls) {
  const PhysicsProfile profile = physics_profile("atlas3d");
  FallStripSettings s;
  s.size = 48;
  s.spp = 1;
  auto frames_differ = [&](const Mesh& m) {
    const MassProperties mp = mass_properties(m, profile.mass, profile.density);
    const Image strip = fall_strip(m, mp, profile, ground_plane(), ContactSet::kAuto, SimSettings{}, s, nullptr);
    EXPECT_EQ(strip.width, 5 * 48 + 6 * 2);
    // Frame 0 (t = 0) against frame 4 (t = 2 s): the mean colour difference.
    double diff = 0;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 48; ++x)
        for (int c = 0; c < 3; ++c) diff += std::abs(strip.at(2 + x, 2 + y, c) - strip.at(2 + 4 * 50 + x, 2 + y, c));
    return diff / (48.0 * 48 * 3);
  };
  // A cube on its face stands; a slab on its thin edge, tipped 20 degrees, falls over.
  Mesh cube = test::box(0.4, 0.4, 0.4, Eigen::Vector3d(0, 0, 0.2));
  const double a = 20 * kPi / 180;
  Mesh slab =
      test::rotated(test::box(0.1, 0.4, 0.8), Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix());
  slab.V.col(2).array() -= slab.V.col(2).minCoeff();
  EXPECT_LT(frames_differ(cube), 0.002);
  EXPECT_GT(frames_differ(slab), 0.01);
}

}  // namespace
}  // namespace atlas
