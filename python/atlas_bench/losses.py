"""Atlas3D's physical losses with their gradients, as `refine` evaluates them (docs/protocol.md §5).

Each takes V, an (n, 3) array of vertex positions in metres with z up, and F, an (m, 3) array
of vertex indices, and returns (value, dV): the loss as a float and its gradient with respect to
every vertex as an (n, 3) float64 array. The defaults are refine's. For PyTorch training loops,
atlas_bench.torch wraps each as an autograd function.
"""
import json
from typing import Optional, Tuple

import numpy as np

from . import _atlas_bench as _core
from ._arguments import number, threads_of

Loss = Tuple[float, np.ndarray]


def _arrays(V, F):
    V = np.ascontiguousarray(V, dtype=np.float64)
    F = np.asarray(F)
    if V.ndim != 2 or V.shape[1] != 3:
        raise ValueError(f"V must have shape (n, 3), got {V.shape}")
    if F.ndim != 2 or F.shape[1] != 3 or not np.issubdtype(F.dtype, np.integer):
        raise ValueError(f"F must be an integer array of shape (m, 3), got {F.dtype} {F.shape}")
    if F.size and (F.min() < 0 or F.max() >= len(V)):
        raise ValueError(f"F: index {int(F.min() if F.min() < 0 else F.max())} is not a vertex of the {len(V)} in V")
    return V, np.ascontiguousarray(F, dtype=np.int32)


def _origin(centroid_origin):
    return None if centroid_origin is None else np.ascontiguousarray(centroid_origin, dtype=np.float64).reshape(3)


def mass_properties(V, F, *, profile: str = "atlas3d", centroid_origin=None) -> dict:
    """The body's mass properties as the simulation takes them in `profile` (docs/protocol.md §2.2):
    {"mass": kg, "volume": m^3, "com": (3,) m, "inertia": (3, 3) kg m^2 about com, mesh axes}."""
    V, F = _arrays(V, F)
    return _core.mass_properties(V, F, _origin(centroid_origin), profile)


def _held(held_mass_inertia) -> dict:
    if held_mass_inertia is None:
        return {}
    if isinstance(held_mass_inertia, dict):
        mass, inertia = held_mass_inertia["mass"], held_mass_inertia["inertia"]
    else:
        mass, inertia = held_mass_inertia
    inertia = np.asarray(inertia, dtype=np.float64)
    if inertia.shape != (3, 3):
        raise ValueError(f"held_mass_inertia: the inertia must be a (3, 3) array, got shape {inertia.shape}")
    return {"held_mass": number("held_mass_inertia's mass", mass, positive=True),
            "held_inertia": inertia.reshape(9).tolist()}


StandLayout = _core.StandLayout


def stand(V, F, *, T: float = 2.0, dt: float = 1e-3, profile: str = "atlas3d", platform: str = "plane",
          centroid_origin=None, held_mass_inertia=None, threads: Optional[int] = None,
          layout: Optional[StandLayout] = None) -> Loss:
    """L_stand = ||R(T) - R(0)||_F^2 (§5.2): how far the body turns in T seconds of the simulation
    after release at rest, the mesh first dropped so its lowest vertex is on the platform, as
    refine drops each iterate. T is rounded to a whole number of dt (s).

    The gradient flows through every contact of every step and the centre of mass (in profile
    "exact" also through mass and inertia; in "atlas3d" they are constants, as in the authors'
    run), and through the drop: unlike refine, which applies L_stand's gradient at the dropped
    mesh, the lowest vertex also carries minus the sum of the z gradient, so dV is the derivative
    of the value returned (what autograd needs). The contact set of each step is the one the
    forward run found. x and y are as given: on the plane the loss does not depend on them.
    centroid_origin: for an open surface, the point the centre of mass is taken about (default:
    the origin; a closed surface does not depend on it).
    held_mass_inertia: (mass kg, (3, 3) inertia kg m^2) or a mass_properties dict; the body's mass
    and inertia are then these instead of V's, so that the value is a function whose gradient is
    exactly dV in profile "atlas3d" too (as torch.autograd.gradcheck needs; refine does not hold them).
    layout: a StandLayout kept by a training loop and passed on every call for its iterates of one
    mesh: the contact candidates' clustering is then refit from the last call instead of built anew,
    which is most of a call's cost outside the simulation (refine keeps one the same way). The value
    and gradient do not depend on it. One per loop; not to be shared between threads.
    """
    V, F = _arrays(V, F)
    options = json.dumps({"T": number("T", T, positive=True), "dt": number("dt", dt, positive=True),
                          "profile": profile, "platform": platform, **_held(held_mass_inertia)})
    if layout is not None and not isinstance(layout, StandLayout):
        raise TypeError(f"layout must be an atlas_bench.losses.StandLayout or None, got {type(layout).__name__}")
    return _core.stand(V, F, _origin(centroid_origin), options, threads_of(threads), layout)


def stable(V, F, *, azimuths: int = 20, tilts: int = 10, max_tilt: float = 0.1, centroid_origin=None) -> Loss:
    """L_stable (§5.3): the mean over sampled tilts (azimuths x tilts, up to max_tilt rad) of how far
    each tilt lowers the centre of mass below its upright height above the lowest point; zero when
    every sampled tilt raises it (a potential well). A subgradient at the kinks."""
    V, F = _arrays(V, F)
    options = json.dumps({"azimuths": number("azimuths", azimuths, minimum=1, integer=True),
                          "tilts": number("tilts", tilts, minimum=1, integer=True),
                          "max_tilt": number("max_tilt", max_tilt, positive=True)})
    return _core.stable(V, F, _origin(centroid_origin), options)


def normal(V, F) -> Loss:
    """L_normal (§5.4): the mean over face pairs sharing an edge of 1 - n_i . n_j."""
    V, F = _arrays(V, F)
    return _core.normal(V, F)


def b_lap(V, F, *, form: str = "abs_z", bottom_fraction: float = 0.02) -> Loss:
    """L_b-lap (§5.5): the mean over the bottom vertices (z within bottom_fraction of the height
    above the lowest) of |delta_z| ("abs_z", the authors' code) or ||delta|| ("norm", the paper),
    delta the uniform Laplacian. The bottom set is held fixed for the gradient, as the authors' code."""
    V, F = _arrays(V, F)
    options = json.dumps({"form": form, "bottom_fraction": number("bottom_fraction", bottom_fraction, minimum=0,
                                                                  maximum=1)})
    return _core.b_lap(V, F, options)
