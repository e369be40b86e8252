#include "harness/run/benchmark_run.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "engine/io/json_text.h"
#include "engine/io/sha256.h"
#include "engine/io/text_excerpt.h"
#include "engine/io/write_atomic.h"
#include "engine/mesh/load_upright.h"
#include "engine/mesh/place_upright.h"
#include "engine/mesh/save_mesh.h"
#include "engine/parallel/task_pool.h"
#include "engine/sim/physics_profile.h"
#include "engine/sim/standing.h"
#include "engine/sim/step_loop.h"
#include "harness/run/method_registry.h"
#include "harness/run/metric_registry.h"
#include "harness/run/provenance.h"
#include "harness/run/refine_cost.h"
#include "harness/run/results_store.h"
#include "harness/run/shared_records.h"
#include "harness/run/store_claim.h"

namespace atlas {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// What every row of the run shares, checked before any row starts.
struct RunPlan {
  std::map<std::string, std::unique_ptr<Method>> methods;
  std::map<std::string, MethodConfig> configs;
  std::map<std::string, nlohmann::json> resolved_configs;
  MetricList metrics;  // in metric_names() order
  nlohmann::json metric_parameters = nlohmann::json::object();
};

RunPlan plan_of(const RunOptions& o) {
  if (o.methods.empty()) throw std::invalid_argument("no methods to run (known: baseline, atlas3d)");
  if (o.metrics.empty()) throw std::invalid_argument("no metrics to compute");
  RunPlan plan;
  for (const std::string& name : o.methods) {
    if (plan.methods.count(name)) throw std::invalid_argument("method '" + name + "' is named twice");
    plan.methods[name] = make_method(name);
    const auto it = o.configs.find(name);
    plan.configs[name] = it != o.configs.end() ? it->second : MethodConfig{};
    plan.resolved_configs[name] = plan.methods[name]->resolved_config(plan.configs[name]);
  }
  for (const auto& [name, config] : o.configs)
    if (!plan.methods.count(name))
      throw std::invalid_argument("--config " + name + "=" + config.source + ": '" + name +
                                  "' is not a method of this run");
  if (!o.metric_params.is_object())
    throw std::invalid_argument(o.params_source + ": metric parameters must be an object {metric: {parameter: value}}");
  const std::vector<std::string> known = metric_names();
  for (const auto& [name, params] : o.metric_params.items())
    if (std::find(known.begin(), known.end(), name) == known.end())
      throw std::invalid_argument(o.params_source + ": '" + name + "' is not a metric");
  for (const std::string& name : o.metrics)
    if (std::find(known.begin(), known.end(), name) == known.end()) make_metric(name);  // throws, listing the known
  for (const std::string& name : known) {
    if (std::find(o.metrics.begin(), o.metrics.end(), name) == o.metrics.end()) continue;
    nlohmann::json params = o.metric_params.contains(name) ? o.metric_params[name] : nlohmann::json::object();
    // Profile exact takes each body's stable step unless told otherwise; atlas3d keeps the
    // authors' 1 ms, which is what reproduces their run.
    if (default_step(o.physics.profile) == 0 && (name == "trd" || name == "perturbation") &&
        params.is_object() && !params.contains("dt"))
      params["dt"] = "auto";
    plan.metrics.push_back(make_metric(name, params, o.params_source));
    plan.metric_parameters[name] = plan.metrics.back()->parameters();
  }
  return plan;
}

nlohmann::json run_document(const Suite& suite, size_t rows, const RunOptions& o, const RunPlan& plan) {
  nlohmann::json methods = nlohmann::json::object();
  for (const auto& [name, config] : plan.resolved_configs) methods[name] = config;
  nlohmann::json metric_names_used = nlohmann::json::array();
  for (const auto& m : plan.metrics) metric_names_used.push_back(m->name());
  nlohmann::json kinds = nlohmann::json::object();  // the entries' kinds, for the report's counts per kind
  for (const SuiteEntry& e : suite.entries)
    if (!e.kind.empty()) kinds[e.id] = e.kind;
  nlohmann::json doc = provenance("run");
  doc.update(
      {{"suite",
        {{"name", suite.name}, {"path", suite.path}, {"sha256", suite.sha256}, {"entries", suite.entries.size()}}},
       {"rows", rows},
       {"kinds", kinds},
       {"row_order", "entries in suite order, each entry's sources by label, methods in the order given"},
       {"methods", methods},
       {"method_order", o.methods},
       {"metrics", metric_names_used},
       {"metric_parameters", plan.metric_parameters},
       {"physics", to_json(o.physics)},
       {"standing",
        {{"trd_below", kStandingTrd},
         {"static", "standable in the 0.5 % support band"},
         {"rule", "a mesh stands as placed when it is statically standable and its TRD is below trd_below "
                  "(docs/protocol.md 3.8): the methods' early exits and the report's fallers"}}},
       {"reference_engines",
        {{"warp",
          {{"version", "1.0.2"},
           {"role",
            "the atlas3d profile reproduces warp.sim's semi-implicit Euler as the Atlas3D authors ran "
            "it; the warp_parity test checks it against Warp 1.0.2 itself"}}},
         {"mujoco",
          {{"version", "as installed by scripts/setup_reference.sh (the mujoco_dso_parity report names it)"},
           {"role",
            "the dso metric is a native approximation of DSO's MuJoCo protocol; its agreement is "
            "measured by the mujoco_dso_parity test"}}}}},
       {"layout",
        {{"items", "items/<source>/<method>/<id>.json"},
         {"refined_meshes", "meshes/<source>/<method>/<id>.obj and <id>.log.json"}}}});
  return doc;
}

// The store's copy of the suite's "tally" CSV (the report's real-world trials).
constexpr char kTallyName[] = "tally.csv";

// The bytes of the suite's tally file; throws std::invalid_argument naming the suite and the file.
std::string tally_bytes(const Suite& suite) {
  std::error_code ec;
  std::ifstream in(suite.tally, std::ios::binary);
  if (!in || !fs::is_regular_file(suite.tally, ec))
    throw std::invalid_argument(suite.path + ": \"tally\": cannot open " + suite.tally);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// The key of a row: what its result depends on. An unchanged key means an unchanged result.
std::string row_key(const BenchmarkRow& row, const RunOptions& o, const RunPlan& plan, const std::string& mesh_sha256) {
  const nlohmann::json what = {{"mesh_sha256", mesh_sha256},
                               {"up", row.source->up},
                               {"extent", row.source->extent},
                               {"id", row.entry->id},
                               {"method", row.method},
                               {"config", plan.resolved_configs.at(row.method)},
                               {"metrics", plan.metric_parameters},
                               {"physics", to_json(o.physics)},
                               {"tool", provenance("run")}};
  return sha256_hex(json_text(what, -1));
}

// The hashes of the configuration a row is computed under, from run.json's parts: `report` recomputes
// them from run.json and refuses an item whose hashes differ.
nlohmann::json row_config_sha256(const BenchmarkRow& row, const nlohmann::json& run_doc) {
  return {{"suite", run_doc.at("suite").at("sha256")},
          {"metric_parameters", json_sha256(run_doc.at("metric_parameters"))},
          {"physics", json_sha256(run_doc.at("physics"))},
          {"method", json_sha256(run_doc.at("methods").at(row.method))}};
}

// The fields every record of a row starts with: who it is, and the configuration it was computed under.
nlohmann::json row_header(const BenchmarkRow& row, const std::string& key, const RunOptions& o,
                          const nlohmann::json& run_doc) {
  nlohmann::json r = provenance("run");
  r.update({{"id", row.entry->id},
            {"prompt", row.entry->prompt},
            {"source", row.source_label},
            {"method", row.method},
            {"profile", o.physics.profile.name},
            {"key", key},
            {"refined_mesh", nullptr},
            {"refine", nullptr},
            {"refine_cost", nullptr}});
  r["config_sha256"] = row_config_sha256(row, run_doc);
  return r;
}

// The record of one row, computed. Never throws: a failure is the record's "error".
nlohmann::json compute_row(const BenchmarkRow& row, const std::string& key, const RunOptions& o, const RunPlan& plan,
                           const ResultsStore& store, SharedRecords& shared, const nlohmann::json& run_doc) {
  const auto t0 = Clock::now();
  nlohmann::json r = row_header(row, key, o, run_doc);
  r["mesh"] = row.source != nullptr ? nlohmann::json(row.source->path) : nlohmann::json(nullptr);
  r["up"] = row.source != nullptr ? nlohmann::json(row.source->up) : nlohmann::json(nullptr);
  r["normalize_extent"] =
      row.source != nullptr && row.source->extent > 0 ? nlohmann::json(row.source->extent) : nlohmann::json(nullptr);
  null_record_keys(plan.metrics, r);
  r["error"] = nullptr;
  r["error_kind"] = nullptr;
  std::map<std::string, double> stages;
  if (row.source == nullptr) {
    r["error"] = row.entry->error;
    r["error_kind"] = "error";
  } else {
    const std::string& path = row.source->path;
    try {
      auto t = Clock::now();
      const Mesh input = load_upright(path, row.source->up, o.physics.profile.mass, row.source->extent);
      stages["load"] = since(t);
      Mesh placed = input;
      if (row.method != "baseline") {
        t = Clock::now();
        RefineLog log;
        const Method& method = *plan.methods.at(row.method);
        Mesh refined = method.refine(input, plan.configs.at(row.method), &log);
        stages["refine"] = since(t);
        const std::string mesh_name = ResultsStore::mesh_name(row.source_label, row.method, row.entry->id, ".obj");
        const std::string log_name = ResultsStore::mesh_name(row.source_label, row.method, row.entry->id, ".log.json");
        save_mesh(refined, store.path_of(mesh_name));
        nlohmann::json log_doc = to_json(log);
        log_doc["config"] = plan.resolved_configs.at(row.method);
        log_doc.update(provenance("run"));
        log_doc.update({{"mesh", path}, {"id", row.entry->id}, {"source", row.source_label}});
        store.write(log_name, log_doc);
        r["refined_mesh"] = mesh_name;
        r["refine"] = {{"log", log_name},
                       {"stop_reason", log.stop_reason},
                       {"iterations", log.iterations.size()},
                       {"attempts", log.attempts.size()},
                       {"returned_attempt", log.returned_attempt},
                       {"seconds", log.seconds},
                       {"dt", log.changes.contains("stable_step_fallback") ? log.changes["stable_step_fallback"]["dt"]
                                                                          : nlohmann::json(nullptr)},
                       {kAuthorsDtUnstable, log.changes.contains("stable_step_fallback")}};
        t = Clock::now();
        r["refine_cost"] = refine_cost(input, refined, o.physics.profile);
        stages["refine_cost"] = since(t);
        // The metrics judge the refined mesh placed upright again (its lowest vertex may have moved).
        if (refined.V != input.V)
          place_upright(refined, mass_properties(refined, o.physics.profile.mass, o.physics.profile.density).com);
        placed = std::move(refined);
      }
      shared.fill(row.entry->id, placed, o.physics, plan.metrics, r, &stages, store.root(), row.entry->prompt);
      // The row needed the stable-step fallback when its refinement's L_stand did, too.
      if (r["refine"].is_object() && r["refine"][kAuthorsDtUnstable].get<bool>() && r[kAuthorsDtUnstable].is_boolean())
        r[kAuthorsDtUnstable] = true;
    } catch (const std::exception& e) {
      std::string message = e.what();
      if (message.find(path) == std::string::npos) message = path + ": " + message;
      r["error"] = message;
      r["error_kind"] = error_kind_of(e);
    }
  }
  r["stage_seconds"] = stages;
  r["seconds"] = since(t0);
  return r;
}

}  // namespace

RunSummary run_benchmark(const Suite& suite, const std::string& store_dir, const RunOptions& o,
                         const std::function<void(const RowEvent&)>& on_row) {
  const auto t0 = Clock::now();
  const RunPlan plan = plan_of(o);
  const std::vector<BenchmarkRow> all = benchmark_rows(suite, o.methods);
  const std::vector<BenchmarkRow> rows = shard_rows(all, o.shard);
  const ResultsStore store(store_dir);
  RunSummary summary;
  summary.rows = all.size();
  summary.taken = rows.size();
  summary.stale_temporaries_removed = store.remove_stale_temporaries();
  nlohmann::json run_doc = run_document(suite, all.size(), o, plan);
  run_doc["tally"] = nullptr;
  const std::string trials = suite.tally.empty() ? "" : tally_bytes(suite);
  if (!suite.tally.empty())
    run_doc["tally"] = {{"file", kTallyName}, {"source", suite.tally}, {"sha256", sha256_hex(trials)}};
  // Held until the last row is written: another configuration cannot take the store meanwhile.
  const StoreClaim claim = claim_store(store.root(), run_doc, o.force);
  if (!suite.tally.empty()) {
    // The suite's real-world trials, copied so the report reads them from the store alone.
    write_file_atomic(store.path_of(kTallyName), trials);
  } else {
    std::error_code ec;
    fs::remove(store.path_of(kTallyName), ec);  // an earlier run's trials are not this suite's
  }

  std::mutex lock;
  size_t finished = 0;
  SharedRecords shared;
  auto report = [&](const BenchmarkRow& row, RowEvent::Kind kind, double seconds, const std::string& error) {
    std::lock_guard<std::mutex> guard(lock);
    if (kind != RowEvent::Kind::kStarted) ++finished;
    if (kind == RowEvent::Kind::kComputed) ++summary.computed;
    if (kind == RowEvent::Kind::kCached) ++summary.cached;
    if (kind == RowEvent::Kind::kFailed) ++summary.failed;
    if (on_row) on_row(RowEvent{&row, kind, finished, rows.size(), seconds, error});
  };
  // Likely-long rows start first (refinements before the baseline, larger files first), so the
  // longest ones do not begin last and leave the other threads idle. Order changes no result.
  std::vector<size_t> order(rows.size());
  std::vector<std::pair<int, uintmax_t>> cost(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    order[i] = i;
    std::error_code ec;
    const uintmax_t bytes = rows[i].source != nullptr ? fs::file_size(rows[i].source->path, ec) : 0;
    cost[i] = {rows[i].method == "baseline" ? 1 : 0, ec ? 0 : bytes};
  }
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return cost[a].first != cost[b].first ? cost[a].first < cost[b].first : cost[a].second > cost[b].second;
  });
  parallel_for(rows.size(), [&](size_t k) {
    const BenchmarkRow& row = rows[order[k]];
    const std::string name = ResultsStore::item_name(row.source_label, row.method, row.entry->id);
    std::string key;
    if (row.source != nullptr) {
      try {
        key = row_key(row, o, plan, sha256_file(row.source->path));
      } catch (const std::runtime_error&) {
        key.clear();  // an unreadable mesh: computed, and failing, every time
      }
    }
    if (!o.force && !key.empty()) {
      const std::optional<nlohmann::json> old = store.read(name);
      if (old && old->value("key", "") == key && old->contains("error") && (*old)["error"].is_null()) {
        report(row, RowEvent::Kind::kCached, 0, "");
        return;
      }
    }
    report(row, RowEvent::Kind::kStarted, 0, "");
    nlohmann::json record;
    try {
      record = compute_row(row, key, o, plan, store, shared, run_doc);
    } catch (const std::exception& e) {  // compute_row records its failures; this is the last guard
      record = row_header(row, key, o, run_doc);
      null_record_keys(plan.metrics, record);
      record.update({{"error", std::string(e.what())},
                     {"error_kind", "error"},
                     {"stage_seconds", nlohmann::json::object()},
                     {"seconds", 0.0}});
    }
    std::string error = record["error"].is_null() ? "" : valid_utf8(record["error"].get<std::string>());
    try {
      store.write(name, record);
    } catch (const std::exception& e) {
      error = e.what();
    }
    {
      std::lock_guard<std::mutex> guard(lock);
      for (const auto& [stage, s] : record["stage_seconds"].items()) summary.stage_seconds[stage] += s.get<double>();
    }
    report(row, error.empty() ? RowEvent::Kind::kComputed : RowEvent::Kind::kFailed, record["seconds"], error);
  });
  summary.seconds = since(t0);
  return summary;
}

}  // namespace atlas
