"""atlas-bench from Python: does a generated 3D model stand, and how much does Atlas3D's
physics-aware refinement help?

The benchmark's work items with numpy arrays in and plain Python out, the same keys and values as
the command line's result files (docs/python.md):

    import atlas_bench
    mesh = atlas_bench.load_mesh("bunny.obj", up="+y", extent=1.0)
    record = atlas_bench.evaluate(mesh)
    print(record["trd"], record["standable_static"])

The Atlas3D losses with their gradients are in atlas_bench.losses (numpy) and atlas_bench.torch
(PyTorch autograd functions, `pip install .[torch]`).
"""
import glob as _glob
import json as _json
import os as _os

# OpenImageIO lives in a module of its own that the engine loads when it first writes or reads an
# image (engine/image/oiio_module.cpp); the installed package carries it beside the extension.
_here = _os.path.dirname(_os.path.abspath(__file__))
_oiio = sorted(_glob.glob(_os.path.join(_here, "*atlas_oiio*.so")))
if _oiio and not _os.environ.get("ATLAS_OIIO_MODULE"):
    _os.environ["ATLAS_OIIO_MODULE"] = _oiio[0]

from . import _atlas_bench as _core  # noqa: E402
from ._mesh import Mesh  # noqa: E402
from ._place import load_mesh, place  # noqa: E402
from ._evaluate import evaluate, evaluation_parameters, perturbation_sweep, replay  # noqa: E402
from ._refine import fidelity, refine  # noqa: E402
from ._render import render  # noqa: E402
from ._store import Store, run  # noqa: E402
from . import losses  # noqa: E402

__version__ = "0.1.0"


def provenance() -> dict:
    """What every result file records of the tool: version, commit, build and host."""
    return _json.loads(_core.provenance())


__all__ = ["Mesh", "load_mesh", "place", "evaluate", "evaluation_parameters", "perturbation_sweep", "replay",
           "refine", "fidelity", "render", "Store", "run", "losses", "provenance"]
