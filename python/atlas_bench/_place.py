"""Reading a mesh file, and placing a mesh upright, as the harness sees every mesh."""
from typing import Optional, Union
import os

from . import _atlas_bench as _core
from ._arguments import extent_of, mesh_argument
from ._mesh import Mesh

MeshLike = Union[Mesh, str, bytes, "os.PathLike[str]"]


def place(mesh: MeshLike, up: str = "+z", extent: Optional[float] = None, *, profile: str = "atlas3d",
          frame: str = "upright") -> Mesh:
    """The mesh z-up and placed upright, as `atlas-bench place` writes it.

    mesh: a Mesh, or the path of a mesh file (OBJ with its MTL, PLY, OFF, STL, glTF/GLB).
    up: the file's up axis, "+x" "-x" "+y" "-y" "+z" "-z", optionally leaning after it ("+y@x:8").
    extent: scale so the largest bounding-box side is this many metres (None: keep the units).
    profile: whose centre of mass is put over the origin ("atlas3d", "atlas3d-paper-params", "exact").
    frame: "upright" (lowest vertex on z = 0, centre of mass over the origin) or "atlas3d" (moved
        sideways so the point the atlas3d centroid is taken about is the origin).

    Raises ValueError for a mesh that cannot be used and OSError for a file that cannot be read,
    with the command line's message.
    """
    return Mesh._from_core(_core.place(mesh_argument(mesh), up, extent_of(extent), profile, frame))


def load_mesh(path: Union[str, bytes, "os.PathLike[str]"], up: str = "+z", extent: Optional[float] = None, *,
              profile: str = "atlas3d", frame: str = "upright") -> Mesh:
    """Reads a mesh file and places it as every metric sees it: place(path, ...)."""
    if isinstance(path, Mesh):
        raise TypeError("load_mesh reads a file; use place() for a Mesh")
    return place(path, up, extent, profile=profile, frame=frame)
