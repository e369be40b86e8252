"""threestudio's test views of a mesh as numpy images, traced with Embree."""
import json
from typing import Optional, Sequence, Union

from . import _atlas_bench as _core
from ._arguments import extent_of, mesh_argument, number, options_text, threads_of
from ._place import MeshLike

PASSES = ("rgb", "normal", "depth", "mask")
BACKGROUNDS = {"white": (1.0, 1.0, 1.0), "black": (0.0, 0.0, 0.0)}


def render(mesh: MeshLike, *, views: int = 120, size: int = 512, passes: Sequence[str] = PASSES,
           elevation: float = 15.0, distance: float = 2.0, fovy: float = 70.0, center: str = "bbox",
           up: str = "+z", extent: Optional[float] = None,
           background: Union[str, Sequence[float]] = "white", spp: int = 4, profile: str = "atlas3d",
           threads: Optional[int] = None) -> dict:
    """The views `atlas-bench render` draws, as arrays: the same numbers as its files.

    views: azimuths 0, 360/views, ... degrees at `elevation` degrees, `distance` metres from the
        centre, vertical field of view `fovy` degrees (threestudio's test cameras; OpenGL convention).
    size: image side in pixels. spp: samples per pixel on a stratified grid (deterministic).
    passes: any of "rgb", "normal", "depth", "mask".
    center: "bbox" (placed upright, looking at its bounding-box centre) or "origin" (the
        coordinates kept, turned z-up, looking at the origin: a threestudio export as it is).
    background: "white", "black" or (r, g, b) in [0, 1].

    Returns a dict with, per pass asked for:
        rgb: (views, size, size, 3) uint8, shaded colour over the background (rgb_<k>.png's colour);
        normal: (views, size, size, 3) uint8, (n + 1) / 2 of the world normal (normal_<k>.png's);
        depth: (views, size, size) float32, metres along the pixel-centre ray, inf for background;
        mask: (views, size, size) float32, the share of each pixel's samples on the surface;
    and cameras (cameras.json's list: azimuth, elevation, c2w, intrinsics), warnings (e.g. a
    texture that could not be read) and albedo_source ("texture", "vertex colours" or "grey").
    """
    passes = [passes] if isinstance(passes, str) else list(passes)
    for p in passes:
        if p not in PASSES:
            raise ValueError(f"passes: unknown pass {p!r} ({', '.join(PASSES)})")
    if isinstance(background, str):
        if background not in BACKGROUNDS:
            raise ValueError(f"background {background!r}: expected white, black or (r, g, b) in [0, 1]")
        background = BACKGROUNDS[background]
    background = [number("background", c, minimum=0, maximum=1) for c in background]
    options = options_text(
        views=number("views", views, minimum=1, maximum=3600, integer=True),
        size=number("size", size, minimum=1, maximum=8192, integer=True), passes=",".join(passes),
        elevation=number("elevation", elevation), distance=number("distance", distance, positive=True),
        fovy=number("fovy", fovy, minimum=0.001, maximum=179.9), center=center, up=up, extent=extent_of(extent),
        background=background, spp=number("spp", spp, minimum=1, maximum=256, integer=True), profile=profile)
    out = _core.render(mesh_argument(mesh), options, threads_of(threads))
    out["cameras"] = json.loads(out["cameras"])
    return out
