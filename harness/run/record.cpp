#include "harness/run/record.h"

#include <chrono>
#include <string>

#include "engine/mesh/convention_mass_properties.h"
#include "engine/mesh/validate_mesh.h"
#include "engine/sim/step_loop.h"

namespace atlas {
namespace {

nlohmann::json vec_json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json mat_json(const Eigen::Matrix3d& m) {
  return {vec_json(m.row(0).transpose()), vec_json(m.row(1).transpose()), vec_json(m.row(2).transpose())};
}

const char* contact_set_name(ContactSet c) {
  return c == ContactSet::kAll ? "all" : c == ContactSet::kHull ? "hull" : "auto";
}

std::string platform_placement(const Platform& p) {
  if (p.kind == Platform::Kind::kSphere)
    return "sphere centre (0, 0, -R), top at the origin; the upright model's centre of mass above it, lowest point "
           "touching; contacts from every vertex (the convex-hull shortcut is exact only on planes)";
  return "plane through the origin with normal " + std::to_string(p.normal.x()) + " " + std::to_string(p.normal.y()) +
         " " + std::to_string(p.normal.z()) + "; the upright model turned with it, lowest point touching";
}

}  // namespace

void null_record_keys(const MetricList& metrics, nlohmann::json& record) {
  for (const char* key :
       {"mass", "volume", "mass_volume", "com", "inertia", "capped_loops", "validation", kAuthorsDtUnstable})
    record[key] = nullptr;
  for (const auto& m : metrics)
    for (const std::string& key : m->keys()) record[key] = nullptr;
}

void fill_record(const std::string& id, const Mesh& upright, const Physics& physics, const MetricList& metrics,
                 nlohmann::json& record, std::map<std::string, double>* seconds, const std::string& files_root,
                 const std::string& prompt) {
  record["validation"] = to_json(validate_mesh(upright));
  const MassProperties mp = mass_properties(upright, physics.profile.mass, physics.profile.density);
  record["mass"] = mp.mass;
  record["volume"] = enclosed_volume(upright);
  record["mass_volume"] = mp.volume;  // mass / density as the profile's convention counts it
  record["com"] = vec_json(mp.com);
  record["inertia"] = mat_json(mp.inertia);
  record["capped_loops"] = mp.capped_loops;
  const MetricInput in{id, upright, mp, physics.profile, physics.platform, physics.contacts, files_root, prompt};
  record[kAuthorsDtUnstable] = false;
  for (const auto& m : metrics) {
    const auto t0 = std::chrono::steady_clock::now();
    try {
      nlohmann::json part = m->evaluate(in);
      // One record key for every metric's fallback: true when any simulated run needed it.
      const auto fell_back = part.find(kAuthorsDtUnstable);
      if (fell_back != part.end()) {
        if (fell_back->is_boolean() && fell_back->get<bool>()) record[kAuthorsDtUnstable] = true;
        part.erase(fell_back);
      }
      record.update(part);
    } catch (const IntegrationUnstable& e) {
      // No verdict from this metric; the others still report (the DSO protocol runs its own frame).
      for (const std::string& key : m->keys()) record[key] = nullptr;
      if (!record.contains("error") || record["error"].is_null()) {
        const std::string what = e.what();
        record["error"] = what.find(upright.source) == std::string::npos ? upright.source + ": " + what : what;
        record["error_kind"] = "integration_unstable";
      }
    } catch (...) {
      // The record becomes an error record: no metric field may read as a measurement (a static
      // verdict computed before the failure would say "stands" for a body without mass).
      for (const auto& other : metrics)
        for (const std::string& key : other->keys()) record[key] = nullptr;
      throw;
    }
    if (seconds != nullptr)
      (*seconds)[m->name()] += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
}

nlohmann::json to_json(const Physics& physics) {
  const PhysicsProfile& p = physics.profile;
  return {{"profile", p.name},
          {"mass_properties", p.mass == MassConvention::kExact ? "exact" : "atlas3d"},
          {"density", p.density},
          {"gravity", p.gravity},
          {"contact",
           {{"ke", p.material.ke},
            {"kd", p.material.kd},
            {"kf", p.material.kf},
            {"mu", p.material.mu},
            {"thickness", p.thickness}}},
          {"angular_damping", p.angular_damping},
          {"stable_step_fallback", p.stable_step_fallback},
          {"contacts", contact_set_name(physics.contacts)},
          {"platform", physics.platform.name},
          {"platform_placement", platform_placement(physics.platform)}};
}

}  // namespace atlas
