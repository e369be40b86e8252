"""Making a mesh stand: a refinement method with the command's log, and what it cost the shape."""
import json
import os
from typing import Callable, Optional, Tuple, Union

from . import _atlas_bench as _core
from ._arguments import extent_of, mesh_argument, threads_of
from ._mesh import Mesh
from ._place import MeshLike

METHODS = ("baseline", "atlas3d", "cut-plane", "make-it-stand")


def refine(mesh: MeshLike, method: str = "atlas3d", config: Union[None, dict, str, "os.PathLike[str]"] = None, *,
           profile: str = "atlas3d", up: str = "+z", extent: Optional[float] = None, threads: Optional[int] = None,
           progress: Optional[Callable[[dict], None]] = None) -> Tuple[Mesh, dict]:
    """Refines a mesh as `atlas-bench refine` does; returns (refined Mesh, log).

    mesh: a Mesh or a mesh file's path; it is placed upright first (up, extent as load_mesh).
    method: "baseline" (unchanged), "atlas3d" (Atlas3D's physical losses with a fidelity term),
        "cut-plane" or "make-it-stand" (docs/methods.md).
    config: the method's config as a dict, or the path of its JSON file; every key optional,
        unknown keys are errors (ValueError naming the key), checked before any work.
    profile: the physics of the placement and of the before/after measures.
    threads: threads of the refinement (None: every core).
    progress: called with each iteration's {iteration, attempt, total, terms, stand_evaluated, T,
        seconds}. Ctrl-C stops the refinement between iterations (KeyboardInterrupt).

    The refined mesh is in the upright frame, vertex order, faces and UVs kept (cut-plane appends
    vertices). The log holds the same keys as the command's .log.json: method, config, iterations,
    stop_reason, timings, attempts, metrics {before, after, chamfer..., hausdorff..., volume...}.
    """
    if method not in METHODS:
        raise ValueError(f"method {method!r}: expected one of {', '.join(METHODS)}")
    config_path = config_json = None
    if isinstance(config, dict):
        config_json = json.dumps(config)
    elif config is not None:
        config_path = os.fsencode(config)
    options = json.dumps({"profile": profile, "up": up, "extent": extent_of(extent)})
    out, log = _core.refine(mesh_argument(mesh), method, config_path, config_json, options, threads_of(threads),
                            progress)
    return Mesh._from_core(out), json.loads(log)


def fidelity(before: MeshLike, after: MeshLike, profile: str = "atlas3d") -> dict:
    """What changing `before` into `after` cost the shape, as refine's log measures it: the
    symmetric Chamfer and Hausdorff distances between the surfaces (also as fractions of the
    bounding-box diagonal of `before`), the volume change in percent, and whether vertex order,
    faces and UVs were kept. Both are measured as given (place them alike first)."""
    return json.loads(_core.fidelity(mesh_argument(before), mesh_argument(after), profile))
