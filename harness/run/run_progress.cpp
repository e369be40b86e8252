#include "harness/run/run_progress.h"

#include <unistd.h>

#include <cstdio>

#include "engine/parallel/task_pool.h"

namespace atlas {

std::string duration_text(double s) {
  char b[32];
  if (s < 60)
    std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 3600)
    std::snprintf(b, sizeof b, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else
    std::snprintf(b, sizeof b, "%dh%02dm", static_cast<int>(s) / 3600, static_cast<int>(s) / 60 % 60);
  return b;
}

RunProgress::RunProgress(bool quiet) : quiet_(quiet), tty_(::isatty(2) != 0), t0_(std::chrono::steady_clock::now()) {}

void RunProgress::operator()(const RowEvent& e) {
  if (quiet_) return;
  const std::string row = e.row->source_label + "/" + e.row->method + "/" + e.row->entry->id;
  if (e.kind == RowEvent::Kind::kComputed || e.kind == RowEvent::Kind::kFailed) computed_ += 1;
  if (e.kind == RowEvent::Kind::kFailed) ++failed_;
  if (e.kind == RowEvent::Kind::kCached) ++cached_;
  if (e.kind == RowEvent::Kind::kStarted) current_ = row;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  const size_t left = e.total - e.finished;
  const std::string eta =
      computed_ > 0 ? duration_text(elapsed / static_cast<double>(computed_) * static_cast<double>(left)) : "?";
  if (tty_) {
    std::fprintf(stderr, "\r\033[K[%zu/%zu] %s  cached %zu, failed %zu, ETA %s", e.finished, e.total, current_.c_str(),
                 cached_, failed_, eta.c_str());
    if (e.kind == RowEvent::Kind::kFailed)
      std::fprintf(stderr, "\r\033[KFAILED %s: %s\n", row.c_str(), e.error.c_str());
    if (e.finished == e.total && e.kind != RowEvent::Kind::kStarted) std::fprintf(stderr, "\n");
    return;
  }
  if (e.kind == RowEvent::Kind::kStarted) return;
  const char* what = e.kind == RowEvent::Kind::kCached ? "cached" : e.kind == RowEvent::Kind::kFailed ? "FAILED" : "ok";
  std::fprintf(stderr, "[%zu/%zu] %-40s %s", e.finished, e.total, row.c_str(), what);
  if (e.kind != RowEvent::Kind::kCached) std::fprintf(stderr, " (%.1f s, ETA %s)", e.seconds, eta.c_str());
  if (e.kind == RowEvent::Kind::kFailed) std::fprintf(stderr, ": %s", e.error.c_str());
  std::fprintf(stderr, "\n");
}

std::string summary_text(const Suite& suite, const RunOptions& o, const RunSummary& s, const std::string& out) {
  char b[512];
  std::string text;
  std::snprintf(b, sizeof b, "run %s: %zu rows", suite.name.c_str(), s.rows);
  text += b;
  if (o.shard.n > 1) {
    std::snprintf(b, sizeof b, ", shard %d/%d took %zu", o.shard.k, o.shard.n, s.taken);
    text += b;
  }
  std::snprintf(b, sizeof b, ": %zu computed, %zu cached, %zu failed in %s on %d threads; store ", s.computed, s.cached,
                s.failed, duration_text(s.seconds).c_str(), worker_threads());
  text += b + out + "\n";
  if (!s.stage_seconds.empty()) {
    text += "time by stage (summed over rows):";
    for (const auto& [stage, t] : s.stage_seconds) {
      std::snprintf(b, sizeof b, " %s %.1f s", stage.c_str(), t);
      text += b;
    }
    text += "\n";
  }
  return text;
}

}  // namespace atlas
