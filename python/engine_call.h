// Entering the engine from Python: the GIL released for the C++ work, one call into the engine at
// a time (the task pool's size is a process setting), and the pool set to the call's threads.
#pragma once

#include <mutex>
#include <nanobind/nanobind.h>

namespace atlas::python {

/// For the scope of a C++ call: releases the GIL, then takes the engine's lock and sets the
/// process's task pool to `threads` (0: one per core, as the commands' -j). The GIL is released
/// first, so a call waiting for the engine never holds it from a callback of the call inside.
class EngineCall {
 public:
  explicit EngineCall(int threads);

 private:
  nanobind::gil_scoped_release release_;
  std::unique_lock<std::mutex> lock_;
};

/// Raises KeyboardInterrupt (as a nanobind::python_error) when Ctrl-C was pressed since the last
/// check; called from inside a C++ call, between iterations or rows, with the GIL released.
void check_interrupt();

}  // namespace atlas::python
