#include "python/engine_call.h"

#include "engine/parallel/task_pool.h"

namespace atlas::python {
namespace {

std::mutex& engine_lock() {
  static std::mutex lock;
  return lock;
}

}  // namespace

EngineCall::EngineCall(int threads) : lock_(engine_lock()) { set_worker_threads(threads); }

void check_interrupt() {
  nanobind::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) throw nanobind::python_error();
}

}  // namespace atlas::python
