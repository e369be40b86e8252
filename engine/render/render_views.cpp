#include "engine/render/render_views.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "engine/image/contact_sheet.h"
#include "engine/image/write_image.h"
#include "engine/io/json_text.h"
#include "engine/io/write_atomic.h"
#include "engine/parallel/task_pool.h"

namespace atlas {
namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// A colour pass with the mask as alpha.
Image rgba(const std::vector<float>& colour, const Frame& f) {
  Image im = Image::filled(f.width, f.height, 4, 0.f);
  for (size_t p = 0; p < f.mask.size(); ++p) {
    for (int c = 0; c < 3; ++c) im.pixels[4 * p + c] = colour[3 * p + c];
    im.pixels[4 * p + 3] = f.mask[p];
  }
  return im;
}

/// Depth for the eye: 1 at the nearest surface point, 0.1 at the farthest, 0 for background.
Image depth_picture(const Frame& f) {
  float near = std::numeric_limits<float>::infinity(), far = 0;
  for (float d : f.depth)
    if (std::isfinite(d)) near = std::min(near, d), far = std::max(far, d);
  Image im = Image::filled(f.width, f.height, 1, 0.f);
  const float span = far > near ? far - near : 1.f;
  for (size_t p = 0; p < f.depth.size(); ++p)
    if (std::isfinite(f.depth[p])) im.pixels[p] = 1.f - 0.9f * (f.depth[p] - near) / span;
  return im;
}

std::string numbered(const std::string& stem, int view, const char* ext) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_%03d.%s", stem.c_str(), view, ext);
  return name;
}

}  // namespace

std::vector<std::string> parse_passes(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string p; std::getline(in, p, ',');) {
    if (p.empty()) continue;
    if (p != "rgb" && p != "normal" && p != "depth" && p != "mask")
      throw std::invalid_argument("unknown pass '" + p + "' (known: rgb, normal, depth, mask)");
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  }
  if (out.empty()) throw std::invalid_argument("no pass to render (known: rgb, normal, depth, mask)");
  return out;
}

std::vector<Camera> view_cameras(const Mesh& mesh, const ViewSettings& s) {
  if (s.size < 1) throw std::invalid_argument("render: the size must be at least 1 pixel");
  const Eigen::Vector3d centre =
      s.centre_at_origin
          ? Eigen::Vector3d::Zero()
          : Eigen::Vector3d(0.5 * (mesh.V.colwise().minCoeff() + mesh.V.colwise().maxCoeff()).transpose());
  return orbit_cameras(s.rig, centre, s.size, s.size);
}

RenderedViews render_views(const Mesh& mesh, const ViewSettings& s, const std::string& dir) {
  if (s.sheet_every < 1) throw std::invalid_argument("render: sheet_every must be at least 1");
  RenderedViews out;
  auto t0 = std::chrono::steady_clock::now();
  const RenderScene scene(mesh, &out.warnings);
  out.bvh_seconds = since(t0);
  out.albedo_source = scene.look().albedo_source();
  const std::vector<Camera> cameras = view_cameras(mesh, s);
  auto has = [&](const char* pass) { return std::find(s.passes.begin(), s.passes.end(), pass) != s.passes.end(); };
  ShadeSettings shade = s.shade;
  shade.depth = has("depth");
  // Views are independent: each renders (its tiles split further over the pool) and encodes its
  // own files; the contact sheets are put together after, in view order.
  const std::vector<size_t> sheet_views = [&] {
    std::vector<size_t> v;
    for (size_t k = 0; k < cameras.size(); k += size_t(s.sheet_every)) v.push_back(k);
    return v;
  }();
  std::map<std::string, std::vector<Image>> sheet;  // pass -> the views of its contact sheet
  for (const std::string& pass : s.passes) sheet[pass].resize(sheet_views.size());
  struct ViewCost {
    double trace = 0, encode = 0;
    long long rays = 0;
  };
  std::vector<ViewCost> cost(cameras.size());
  std::vector<std::vector<std::string>> names(cameras.size());
  parallel_for(cameras.size(), [&](size_t k) {
    auto t = std::chrono::steady_clock::now();
    const Frame f = render_view(scene, cameras[k], shade);
    cost[k].trace = since(t);
    cost[k].rays = f.rays;
    t = std::chrono::steady_clock::now();
    const auto slot = std::find(sheet_views.begin(), sheet_views.end(), k);
    for (const std::string& pass : s.passes) {
      Image im;
      PixelFormat format = PixelFormat::kUint8;
      if (pass == "rgb") im = rgba(f.rgb, f);
      if (pass == "normal") im = rgba(f.normal, f);
      if (pass == "mask") im = {f.width, f.height, 1, f.mask};
      if (pass == "depth") {
        im = depth_picture(f);
        format = PixelFormat::kUint16;
        names[k].push_back(numbered("depth", int(k), "exr"));
        write_image(dir + "/" + names[k].back(), {f.width, f.height, 1, f.depth}, PixelFormat::kFloat);
      }
      names[k].push_back(numbered(pass, int(k), "png"));
      write_image(dir + "/" + names[k].back(), im, format);
      if (slot != sheet_views.end()) sheet[pass][size_t(slot - sheet_views.begin())] = std::move(im);
    }
    cost[k].encode = since(t);
  });
  for (size_t k = 0; k < cameras.size(); ++k) {
    out.trace_seconds += cost[k].trace;
    out.encode_seconds += cost[k].encode;
    out.rays += cost[k].rays;
    out.files.insert(out.files.end(), names[k].begin(), names[k].end());
  }
  auto put = [&](const std::string& name, const Image& im, PixelFormat format) {
    const auto t = std::chrono::steady_clock::now();
    write_image(dir + "/" + name, im, format);
    out.encode_seconds += since(t);
    out.files.push_back(name);
  };
  for (const std::string& pass : s.passes) {
    const std::vector<Image>& views = sheet[pass];
    put("sheet_" + pass + ".png",
        contact_sheet(views, std::min<int>(int(views.size()), 6), 0, pass == "depth" ? 0.f : 1.f),
        pass == "depth" ? PixelFormat::kUint16 : PixelFormat::kUint8);
  }
  write_file_atomic(dir + "/cameras.json", json_text(cameras_json(cameras)) + "\n");
  out.files.push_back("cameras.json");
  return out;
}

std::vector<std::string> view_images(const std::string& dir) {
  if (!std::filesystem::is_directory(dir)) throw std::invalid_argument(dir + ": not a folder");
  std::vector<std::string> rgb, any;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string name = e.path().filename().string();
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext != ".png" && ext != ".jpg" && ext != ".jpeg") continue;
    any.push_back(e.path().string());
    if (name.rfind("rgb_", 0) == 0 && ext == ".png") rgb.push_back(e.path().string());
  }
  std::vector<std::string>& out = rgb.empty() ? any : rgb;
  std::sort(out.begin(), out.end());
  if (out.empty()) throw std::invalid_argument(dir + ": no .png or .jpg file in it");
  return out;
}

}  // namespace atlas
