"""Does a mesh stand? The record of `atlas-bench evaluate`, one perturbation sweep, one replayed trial."""
import json
from typing import Optional, Sequence

import numpy as np

from . import _atlas_bench as _core
from ._arguments import default_id, extent_of, mesh_argument, number, options_text, threads_of
from ._place import MeshLike

METRICS = ("static", "trd", "perturbation", "dso")


def _evaluate_options(profile, metrics, dso, up, extent, id, prompt, contacts, platform, dt, T, density, ke, kd,
                      kf, mu, support_tol, dso_engine, trials, seed, phi_max, success_rule, dt_fallback=True) -> str:
    """The keyword arguments checked as `evaluate`'s options are, as the extension's JSON."""
    if metrics is None:
        metrics = ["static", "trd"] + (["dso"] if dso else [])
    else:
        metrics = [metrics] if isinstance(metrics, str) else list(metrics)
        for name in metrics:
            if name not in METRICS:
                raise ValueError(f"metrics: unknown metric {name!r} ({', '.join(METRICS)})")
        if "dso" in metrics and not dso:
            raise ValueError("metrics names dso but dso=False")
    if dt is not None and dt != "auto":
        dt = repr(number("dt", dt, positive=True))
    return options_text(
        profile=profile, metrics=metrics, up=up, extent=extent_of(extent), id=id, prompt=prompt, contacts=contacts,
        platform=platform, dt=dt, T=number("T", T, positive=True),
        density=None if density is None else number("density", density, positive=True),
        ke=None if ke is None else number("ke", ke, positive=True),
        kd=None if kd is None else number("kd", kd, minimum=0),
        kf=None if kf is None else number("kf", kf, minimum=0),
        mu=None if mu is None else number("mu", mu, minimum=0),
        support_tol=number("support_tol", support_tol, minimum=0), dso_engine=dso_engine,
        trials=number("trials", trials, minimum=1, maximum=100000000, integer=True),
        seed=number("seed", seed, minimum=0, integer=True),
        phi_max=None if phi_max is None else [number("phi_max", p, minimum=0) for p in phi_max],
        success_rule=success_rule, dt_fallback=_flag("dt_fallback", dt_fallback))


def _flag(name, value):
    """`value` checked as a bool option."""
    if not isinstance(value, bool):
        raise ValueError(f"{name}: expected True or False, got {value!r}")
    return value


def evaluate(mesh: MeshLike, profile: str = "atlas3d", metrics: Optional[Sequence[str]] = None, *, dso: bool = True,
             up: str = "+z", extent: Optional[float] = None, id: Optional[str] = None, prompt: Optional[str] = None,
             contacts: str = "auto", platform: str = "plane", dt=None, T: float = 2.0,
             density: Optional[float] = None, ke: Optional[float] = None, kd: Optional[float] = None,
             kf: Optional[float] = None, mu: Optional[float] = None, support_tol: float = 0.005,
             dso_engine: str = "mujoco", trials: int = 100, seed: int = 0,
             phi_max: Optional[Sequence[float]] = None, success_rule: str = "upright-end",
             dt_fallback: bool = True, threads: Optional[int] = None) -> dict:
    """The record `atlas-bench evaluate --json` writes for one mesh: the same keys, the same values.

    mesh: a Mesh (placed again, as the command places a file) or the path of a mesh file.
    profile: "atlas3d" (the authors' Warp run), "atlas3d-paper-params" or "exact".
    metrics: any of "static", "trd", "perturbation", "dso"; None: static, trd and dso, as the
        command runs by default (dso=False leaves DSO out, as --no-dso). A metric not run is null.
    up, extent: the file's up axis and the scale (largest side in metres; None keeps the units).
    id: the record's id (default: the file's stem; perturbation draws depend on it). prompt: the text.
    contacts: "auto", "all" or "hull". platform: "plane", "incline:DEG" or "sphere:RADIUS".
    dt: integration step in seconds, "auto" (each body's stable step), or None (the profile's:
        auto for exact, else the authors' 0.001). T: simulated time for TRD, seconds.
    dt_fallback: a run flagged integration_unstable at a fixed step runs again at the body's stable
        step, and the record says so (dt, authors_dt_unstable); False keeps the flag without a
        verdict, as --no-dt-fallback (docs/protocol.md §2.9).
    density (kg/m^3), ke (N/m), kd (N s/m), kf (N s/m), mu: the profile's unless given.
    support_tol: the support polygon's band, a fraction of the mesh height.
    dso_engine: "mujoco" (DSO's protocol in MuJoCo itself) or "native".
    trials, seed, phi_max (rad), success_rule: the perturbation sweep's (docs/protocol.md §3.2).
    threads: threads shared by the metrics and the trials (None: every core, as -j).

    A run that gives no verdict (integration_unstable, scale_error) is a record with its "error"
    and "error_kind", as the command writes it. A mesh or value that cannot be used raises
    ValueError, a file that cannot be read OSError, with the command's message.
    """
    arg = mesh_argument(mesh)
    options = _evaluate_options(profile, metrics, dso, up, extent, default_id(arg) if id is None else str(id), prompt,
                                contacts, platform, dt, T, density, ke, kd, kf, mu, support_tol, dso_engine, trials,
                                seed, phi_max, success_rule, dt_fallback)
    return json.loads(_core.evaluate(arg, options, threads_of(threads)))


def evaluation_parameters(profile: str = "atlas3d", metrics: Optional[Sequence[str]] = None, **options) -> dict:
    """The run parameters `atlas-bench evaluate` writes into its result file's "parameters" for the
    same options as evaluate() takes (no mesh needed): profile constants, dt, T, the rules."""
    defaults = dict(dso=True, up="+z", extent=None, id="mesh", prompt=None, contacts="auto", platform="plane",
                    dt=None, T=2.0, density=None, ke=None, kd=None, kf=None, mu=None, support_tol=0.005,
                    dso_engine="mujoco", trials=100, seed=0, phi_max=None, success_rule="upright-end",
                    dt_fallback=True)
    unknown = set(options) - set(defaults)
    if unknown:
        raise TypeError(f"unexpected options: {', '.join(sorted(unknown))}")
    defaults.update(options)
    return json.loads(_core.evaluate_parameters(_evaluate_options(profile, metrics, **defaults)))


def perturbation_sweep(mesh: MeshLike, phi_max: Optional[Sequence[float]] = None, *, trials: int = 100,
                       seed: int = 0, success_rule: str = "upright-end", profile: str = "atlas3d",
                       platform: str = "plane", contacts: str = "auto", dt=None, up: str = "+z",
                       extent: Optional[float] = None, id: Optional[str] = None,
                       threads: Optional[int] = None) -> dict:
    """Success under random tilts (paper §5, Table 2): the record's "perturbation" part, i.e.
    {phi_max, success_rate, trials, seed, success_rule, ...} with one rate per phi_max (rad;
    default 0, 0.01, ..., 0.12). Draws depend on the mesh id, phi_max, trial and seed."""
    record = evaluate(mesh, profile, ["perturbation"], dso=False, up=up, extent=extent, id=id, contacts=contacts,
                      platform=platform, dt=dt, trials=trials, seed=seed, phi_max=phi_max,
                      success_rule=success_rule, threads=threads)
    if record["error"] is not None:
        raise ValueError(record["error"])
    return record["perturbation"]


def replay(mesh: MeshLike, phi_x: float, phi_y: float, *, T: float = 2.0, profile: str = "atlas3d",
           platform: str = "plane", success_rule: str = "upright-end", up: str = "+z",
           extent: Optional[float] = None) -> dict:
    """One perturbation trial, as `atlas-bench replay` runs it: the body turned by
    R_y(phi_y) R_x(phi_x) (rad), dropped, simulated T seconds. Returns t (s), top_m (the top's
    height, m) and tilt_deg as numpy arrays, one per sample, and initial_top_m, reference_top_m,
    worst_deviation, final_tilt_deg, success, platform, success_rule and contacts."""
    options = options_text(phi_x=number("phi_x", phi_x), phi_y=number("phi_y", phi_y), T=number("T", T, positive=True),
                           profile=profile, platform=platform, success_rule=success_rule, up=up,
                           extent=extent_of(extent))
    out = json.loads(_core.replay(mesh_argument(mesh), options))
    for key in ("t", "top_m", "tilt_deg"):
        out[key] = np.asarray(out[key], dtype=np.float64)
    return out
