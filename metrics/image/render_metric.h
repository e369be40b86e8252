// Pictures in the run: a few views of each judged mesh (rgb and normal contact sheets) and the
// filmstrip of its TRD run, written into the results store for the report's gallery.
#pragma once

#include "engine/render/fall_strip.h"
#include "engine/render/render_views.h"
#include "metrics/metric.h"

namespace atlas {

/// Renders into <store>/renders/<id>-<digest>/, the digest taken over the mesh (vertices, faces,
/// UVs, colours, texture) and these settings, so rows that judge the same mesh share one folder
/// and a rerun finds it done. The folder is filled under a temporary name and renamed whole.
class RenderMetric : public Metric {
 public:
  /// `views`: the gallery's views (4 at 256 px, rgb and normal, by default); `fall`: also the filmstrip.
  RenderMetric(const ViewSettings& views, bool fall) : views_(views), fall_(fall) {}
  std::string name() const override { return "render"; }
  nlohmann::json parameters() const override;
  std::vector<std::string> keys() const override;
  /// render_dir (relative to the store), render_sheets (pass -> file), render_fall (file or null),
  /// render_albedo and render_warnings. Without a store (MetricInput::files_root empty) the files
  /// keys are null and a warning says why.
  nlohmann::json evaluate(const MetricInput& in) const override;

  /// The gallery's default views: 4 azimuths (0, 90, 180, 270) at 15 degrees and 1.4 m, 256 px,
  /// rgb and normal, 4 spp.
  static ViewSettings gallery_views();

 private:
  ViewSettings views_;
  bool fall_;
};

}  // namespace atlas
