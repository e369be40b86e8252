"""The package's keyword arguments checked as the command line's options are (CLI11's validators
there), and meshes and paths made ready for the extension."""
import json
import os
from pathlib import Path

from ._mesh import Mesh


def mesh_argument(mesh):
    """A Mesh as it is, a path (str, bytes or os.PathLike) as the bytes the OS names it by."""
    if isinstance(mesh, Mesh):
        return mesh
    if isinstance(mesh, (str, bytes, os.PathLike)):
        return os.fsencode(mesh)
    raise TypeError(f"expected a Mesh or a path to a mesh file, got {type(mesh).__name__}")


def default_id(mesh) -> str:
    """The record's id, as `evaluate` names a file's record: the file's stem ("mesh" for arrays)."""
    source = mesh.source if isinstance(mesh, Mesh) else os.fsdecode(mesh)
    if not source or source.startswith("("):
        return "mesh"
    # A name that is no UTF-8 (its bytes kept as surrogates) reads as the records write it: U+FFFD.
    return os.fsencode(Path(source).stem).decode("utf-8", "replace")


def number(name, value, *, minimum=None, positive=False, maximum=None, integer=False):
    """`value` as a float (or int), or ValueError naming the argument when it is out of range."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or (integer and not float(value).is_integer()):
        raise ValueError(f"{name}: expected {'an integer' if integer else 'a number'}, got {value!r}")
    v = int(value) if integer else float(value)
    if v != v or v in (float("inf"), float("-inf")):
        raise ValueError(f"{name}: expected a finite number, got {value!r}")
    if positive and not v > 0:
        raise ValueError(f"{name}: must be positive, got {value!r}")
    if minimum is not None and v < minimum:
        raise ValueError(f"{name}: must be at least {minimum}, got {value!r}")
    if maximum is not None and v > maximum:
        raise ValueError(f"{name}: must be at most {maximum}, got {value!r}")
    return v


def threads_of(threads) -> int:
    """The pool size of a call: None is every core (0), as the commands' -j."""
    return 0 if threads is None else number("threads", threads, minimum=1, maximum=4096, integer=True)


def extent_of(extent) -> float:
    """None or 0 keeps the file's units."""
    return 0.0 if extent is None else number("extent", extent, minimum=0)


def options_text(**options) -> str:
    """The options as the JSON object the extension reads (None values left out)."""
    return json.dumps({k: v for k, v in options.items() if v is not None})
