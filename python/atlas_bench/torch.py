"""Atlas3D's physical losses as PyTorch autograd functions, for a generator's training loop.

    from atlas_bench.torch import StandLoss
    loss = loss + lambda_stand * StandLoss(mesh.v_pos, mesh.t_pos_idx)

Each function takes V, an (n, 3) float tensor of vertex positions (metres, z up; any device, float32
or float64) and F, an (m, 3) integer tensor of faces, with the keyword options of the matching
function in atlas_bench.losses, and returns a 0-dimensional tensor of V's dtype and device whose
backward gives dL/dV. The losses run in float64 on the CPU (the simulator's precision); only V
and the gradient cross to and from the device. Needs torch (pip install .[torch]).
"""
try:
    import torch
except ImportError as e:  # an extra: the rest of the package works without it
    raise ImportError("atlas_bench.torch needs PyTorch: pip install .[torch] (or pip install torch)") from e

from . import losses as _losses


class _AtlasLoss(torch.autograd.Function):
    """One of atlas_bench.losses as an autograd function: the value forward, its gradient back."""

    @staticmethod
    def forward(ctx, V, F, loss, options):
        value, grad = loss(V.detach().to("cpu", torch.float64).numpy(), F.detach().to("cpu").numpy(), **options)
        ctx.save_for_backward(torch.from_numpy(grad).to(device=V.device, dtype=V.dtype))
        return torch.tensor(value, dtype=V.dtype, device=V.device)

    @staticmethod
    def backward(ctx, grad_output):
        (grad,) = ctx.saved_tensors
        return grad_output * grad, None, None, None


def _check(V, F):
    if not isinstance(V, torch.Tensor) or not isinstance(F, torch.Tensor):
        raise TypeError("V and F must be torch tensors")
    if not V.is_floating_point():
        raise TypeError(f"V must be a floating-point tensor, got {V.dtype}")


def StandLoss(V: torch.Tensor, F: torch.Tensor, **options) -> torch.Tensor:  # noqa: N802 (a loss, named as one)
    """L_stand (atlas_bench.losses.stand: T, dt, profile, platform, centroid_origin, held_mass_inertia,
    threads, layout). A training loop passes the same atlas_bench.losses.StandLayout() as layout on
    every step, so that each call refits the contact candidates' clustering instead of building it."""
    _check(V, F)
    return _AtlasLoss.apply(V, F, _losses.stand, options)


def StableLoss(V: torch.Tensor, F: torch.Tensor, **options) -> torch.Tensor:  # noqa: N802
    """L_stable (atlas_bench.losses.stable: azimuths, tilts, max_tilt, centroid_origin)."""
    _check(V, F)
    return _AtlasLoss.apply(V, F, _losses.stable, options)


def NormalLoss(V: torch.Tensor, F: torch.Tensor) -> torch.Tensor:  # noqa: N802
    """L_normal (atlas_bench.losses.normal)."""
    _check(V, F)
    return _AtlasLoss.apply(V, F, _losses.normal, {})


def BLapLoss(V: torch.Tensor, F: torch.Tensor, **options) -> torch.Tensor:  # noqa: N802
    """L_b-lap (atlas_bench.losses.b_lap: form, bottom_fraction)."""
    _check(V, F)
    return _AtlasLoss.apply(V, F, _losses.b_lap, options)


__all__ = ["StandLoss", "StableLoss", "NormalLoss", "BLapLoss"]
