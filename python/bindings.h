// The parts of the _atlas_bench extension, each adding its functions to the module.
#pragma once

#include <nanobind/nanobind.h>

namespace atlas::python {

/// place and the mesh check: load_mesh and Mesh(V, F) in Python.
void bind_mesh(nanobind::module_& m);
/// evaluate (the record of `atlas-bench evaluate`) and replay.
void bind_evaluate(nanobind::module_& m);
/// The Atlas3D losses with their gradients: stand, stable, normal, b_lap.
void bind_losses(nanobind::module_& m);
/// refine and fidelity (what refining cost the shape).
void bind_refine(nanobind::module_& m);
/// render: threestudio's test views as arrays.
void bind_render(nanobind::module_& m);
/// The results store: read (validated as the reports read it) and run.
void bind_store(nanobind::module_& m);

}  // namespace atlas::python
