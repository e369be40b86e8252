// The results store: read back and checked as the reports read it, and `run` into it.
#include <cstdio>
#include <nanobind/stl/string.h>
#include <string>
#include <vector>

#include "engine/io/read_json.h"
#include "harness/run/benchmark_run.h"
#include "harness/run/manifest.h"
#include "harness/run/run_progress.h"
#include "harness/run/run_request.h"
#include "harness/run/suite.h"
#include "python/bindings.h"
#include "python/engine_call.h"
#include "python/json_arguments.h"
#include "python/mesh_arrays.h"
#include "reports/store_rows.h"
#include "reports/tally.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace atlas::python {
namespace {

/// A row's event as the progress callback sees it.
nb::dict event_dict(const RowEvent& e) {
  static const char* const kinds[] = {"started", "computed", "cached", "failed"};
  nb::dict d;
  d["kind"] = kinds[static_cast<int>(e.kind)];
  d["source"] = e.row->source_label;
  d["method"] = e.row->method;
  d["id"] = e.row->entry->id;
  d["finished"] = e.finished;
  d["total"] = e.total;
  d["seconds"] = e.seconds;
  d["error"] = os_str(e.error);
  return d;
}

/// The store at `root` as JSON: {run, elo, rows}, each row its whole item record (a store folder)
/// or the fields a summary file keeps.
nlohmann::json store_json(const std::string& root) {
  const StoreView view = read_store(root);
  nlohmann::json rows = nlohmann::json::array();
  for (const ReportRow& r : view.rows)
    rows.push_back(r.record.empty() ? row_record(r) : read_json_object(root + "/" + r.record, "item record"));
  return {{"run", view.run}, {"elo", view.elo}, {"rows", rows}};
}

}  // namespace

void bind_store(nb::module_& m) {
  m.def(
      "read_store",
      [](nb::handle root) {
        const std::string path = os_string(root);
        nlohmann::json doc;
        {
          EngineCall call(1);
          doc = store_json(path);
        }
        return json_bytes(doc);
      },
      "root"_a,
      "The store's run.json, Elo board and item records, as JSON, after the report's checks (every item against "
      "the record schema and run.json's configuration).");
  m.def(
      "run",
      [](nb::handle suite_path, nb::handle out_dir, const std::string& options, int threads, nb::object progress) {
        const Options o(options);
        const std::string suite_file = os_string(suite_path), out = os_string(out_dir);
        const std::string corpus = o.get("corpus_dir", std::string());
        RunRequest r;
        r.methods = o.get("methods", r.methods);
        r.metrics = o.get("metrics", r.metrics);
        r.configs = o.get("config_files", r.configs);
        r.metric_params = o.get("metric_params", r.metric_params);
        r.dso_engine = o.get("dso_engine", r.dso_engine);
        r.success_rule = o.get("success_rule", r.success_rule);
        r.profile = o.get("profile", r.profile);
        r.platform = o.get("platform", r.platform);
        r.contacts = o.get("contacts", r.contacts);
        r.shard = o.get("shard", r.shard);
        r.force = o.get("force", r.force);
        r.any_profile = o.get("any_profile", r.any_profile);
        const nlohmann::json inline_configs = o.raw("configs");
        const bool print = progress.is_none() ? false : nb::isinstance<nb::bool_>(progress) && nb::cast<bool>(progress);
        const bool call_back = !progress.is_none() && !nb::isinstance<nb::bool_>(progress);
        RunSummary s;
        {
          EngineCall call(threads);
          const Suite suite = load_suite(suite_file, corpus.empty() ? default_corpus_dir() : corpus);
          if (!suite.tally.empty()) check_trials_file(suite.tally, suite.path + ": \"tally\"");
          RunOptions ro = run_options(r, suite);
          if (inline_configs.is_object())
            for (const auto& [method, values] : inline_configs.items())
              ro.configs[method] = MethodConfig{values, "configs[\"" + method + "\"]"};
          RunProgress lines(!print);
          s = run_benchmark(suite, out, ro, [&](const RowEvent& e) {
            check_interrupt();
            lines(e);
            if (!call_back) return;
            nb::gil_scoped_acquire gil;
            progress(event_dict(e));
          });
          if (print) std::fputs(summary_text(suite, ro, s, out).c_str(), stderr);
        }
        nlohmann::json stages = nlohmann::json::object();
        for (const auto& [stage, t] : s.stage_seconds) stages[stage] = t;
        return json_bytes({{"rows", s.rows},
                           {"taken", s.taken},
                           {"computed", s.computed},
                           {"cached", s.cached},
                           {"failed", s.failed},
                           {"seconds", s.seconds},
                           {"stage_seconds", stages},
                           {"store", out}});
      },
      "suite"_a, "out"_a, "options"_a, "threads"_a, "progress"_a.none(),
      "Runs the suite into the store `out` as `atlas-bench run` does; the run's totals as JSON. progress: True "
      "(the command's lines on stderr), False, or a callable given each row's event.");
}

}  // namespace atlas::python
