#include "methods/cut_plane/cut_plane_method.h"

#include <chrono>
#include <cstdio>

#include "engine/io/number_text.h"
#include "engine/mesh/plane_cut.h"
#include "engine/sim/physics_profile.h"
#include "methods/config_reader.h"
#include "methods/config_writer.h"
#include "metrics/placed_verdict.h"

namespace atlas {
namespace {

/// Every key of the config, once (ConfigReader reads them, ConfigWriter writes them back).
template <class Fields>
void cut_plane_fields(Fields& f, CutPlaneConfig& c) {
  f.text("profile", c.profile);
  f.boolean("dt_fallback", c.dt_fallback);
  f.number("max_height_fraction", c.max_height_fraction, 1e-6, 0.5);
  f.integer("steps", c.steps, 1, 10000);
  f.number("trd_below", c.trd_below, 0, 2);
  f.number("support_tolerance", c.support_tolerance, 0, 0.5);
}

}  // namespace

CutPlaneConfig cut_plane_config(const MethodConfig& config) {
  CutPlaneConfig c;
  ConfigReader r(config.values, config.source, "");
  cut_plane_fields(r, c);
  r.finish();
  physics_profile(c.profile);  // an unknown profile is an error here, not at the first cut
  return c;
}

nlohmann::json CutPlaneMethod::resolved_config(const MethodConfig& config) const {
  CutPlaneConfig c = cut_plane_config(config);
  ConfigWriter w;
  cut_plane_fields(w, c);
  return w.json();
}

Mesh CutPlaneMethod::refine_impl(const Mesh& upright, const MethodConfig& config, RefineLog& L) const {
  const auto start = std::chrono::steady_clock::now();  // each cut's record carries its time
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const CutPlaneConfig c = cut_plane_config(config);
  PhysicsProfile profile = physics_profile(c.profile);
  profile.stable_step_fallback = c.dt_fallback;
  const double zmin = upright.V.col(2).minCoeff(), height = upright.V.col(2).maxCoeff() - zmin;
  auto finish = [&](const std::string& why) { L.stop_reason = why; };
  const PlacedVerdict as_given = placed_verdict(upright, profile, c.support_tolerance);
  if (as_given.stands) {
    L.changes = {{"cut", false}};
    finish("already stands (TRD " + fixed_text(as_given.trd, 4) + "): not cut");
    return upright;
  }
  double best_margin = as_given.margin_rad, best_h = 0;
  for (int k = 1; k <= c.steps; ++k) {
    const double h = double(k) / c.steps * c.max_height_fraction * height;
    IterationRecord it;
    it.iteration = k;
    PlacedVerdict cand;
    PlaneCut cut;
    try {
      cut = cut_below_plane(upright, zmin + h);
      cand = placed_verdict(cut.mesh, profile, c.support_tolerance);
    } catch (const std::exception& e) {
      cand.error = e.what();
      cand.margin_rad = -1e9;
    }
    it.terms = {{"h", h, h},
                {"margin_rad", cand.margin_rad, cand.margin_rad},
                {"cap_area", cut.cap_area, cut.cap_area},
                {"trd", cand.trd, cand.trd}};
    it.total = cand.trd;
    it.stand_evaluated = cand.trd >= 0;
    it.seconds = elapsed();
    L.iterations.push_back(it);
    if (L.on_iteration) L.on_iteration(it);
    if (cand.margin_rad > best_margin) best_margin = cand.margin_rad, best_h = h;
    if (cand.stands && cand.trd < c.trd_below) {
      L.changes = {{"cut", true},
                   {"h", h},
                   {"h_fraction_of_height", h / height},
                   {"plane_z", cut.z},
                   {"cap_area", cut.cap_area},
                   {"cap_loops", cut.cap_loops},
                   {"cap_triangles", cut.cap_triangles},
                   {"vertices_removed", int(upright.V.rows()) - cut.kept_vertices},
                   {"vertices_appended", cut.new_vertices},
                   {"vertex_order", "the kept vertices in their input order, then the new ones on the cut"},
                   {"notes", cut.notes}};
      finish("stands: cut at h = " + fixed_text(h, 4) + " m (" + fixed_text(100 * h / height, 1) +
             " % of the height), cap " + fixed_text(cut.cap_area * 1e4, 1) + " cm^2, TRD " + fixed_text(cand.trd, 4) +
             ", margin " + fixed_text(cand.margin_rad, 3) + " rad");
      return cut.mesh;
    }
  }
  L.changes = {{"cut", false}};
  if (best_margin <= 0)
    finish("not fixable: the centre of mass projects outside every cap up to " +
           fixed_text(100 * c.max_height_fraction, 0) + " % of the height (best margin " + fixed_text(best_margin, 3) +
           " rad at h = " + fixed_text(best_h, 4) + " m)");
  else
    finish("not fixable: caps that hold the centre of mass up to " + fixed_text(100 * c.max_height_fraction, 0) +
           " % of the height still move in simulation (TRD at or above " + fixed_text(c.trd_below, 3) + ")");
  return upright;
}

}  // namespace atlas
