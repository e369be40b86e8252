"""The losses through PyTorch: torch.autograd.gradcheck passes in float64 for every one; float32
gradients agree with float64 to 1e-4 relative; the numpy values are refine's own (the CLI's
refine log at iteration 0); and bad arrays raise, never crash."""
import numpy as np
import pytest
import torch

import atlas_bench
from atlas_bench.torch import BLapLoss, NormalLoss, StableLoss, StandLoss
from shapes import lumpy_body

V0, F0 = lumpy_body()
# In profile atlas3d mass and inertia are constants of the gradient (the authors' run, refine):
# held at V0's, the value is the function that gradient differentiates. Profile exact
# differentiates through them as well.
HELD = atlas_bench.losses.mass_properties(V0, F0)
LOSSES = {
    "stand": (lambda V, F: StandLoss(V, F, T=0.3, held_mass_inertia=HELD)),
    "stand_exact": (lambda V, F: StandLoss(V, F, T=0.3, profile="exact")),
    "stable": (lambda V, F: StableLoss(V, F, max_tilt=0.4)),
    "normal": (lambda V, F: NormalLoss(V, F)),
    "b_lap": (lambda V, F: BLapLoss(V, F, bottom_fraction=0.15)),
}


@pytest.mark.parametrize("name", list(LOSSES))
def test_gradcheck_float64(name):
    V = torch.tensor(V0, dtype=torch.float64, requires_grad=True)
    F = torch.tensor(F0, dtype=torch.int64)
    loss = LOSSES[name]
    value = loss(V, F)
    assert value.dtype == torch.float64 and value.ndim == 0 and value.item() > 0, f"{name} is {value.item()}"
    assert torch.autograd.gradcheck(lambda X: loss(X, F), (V,), eps=1e-6, atol=1e-6, rtol=1e-4)


@pytest.mark.parametrize("name", list(LOSSES))
def test_float32_agrees_with_float64(name):
    loss = LOSSES[name]
    grads = {}
    for dtype in (torch.float32, torch.float64):
        V = torch.tensor(V0, dtype=dtype, requires_grad=True)
        loss(V, torch.tensor(F0)).backward()
        assert V.grad.dtype == dtype
        grads[dtype] = V.grad.double()
    g32, g64 = grads[torch.float32], grads[torch.float64]
    assert torch.linalg.norm(g32 - g64) <= 1e-4 * torch.linalg.norm(g64)


def test_numpy_losses_return_values_and_gradients():
    for name, f in [("stand", atlas_bench.losses.stand), ("stable", atlas_bench.losses.stable),
                    ("normal", atlas_bench.losses.normal), ("b_lap", atlas_bench.losses.b_lap)]:
        value, grad = f(V0, F0)
        assert isinstance(value, float) and grad.shape == V0.shape and grad.dtype == np.float64, name


def test_stand_does_not_depend_on_where_the_mesh_floats():
    """Dropped onto the plane first: lifting or sliding the mesh changes neither value nor gradient."""
    a = atlas_bench.losses.stand(V0, F0, T=0.5)
    b = atlas_bench.losses.stand(V0 + [0.3, -0.2, 1.5], F0, T=0.5)
    assert b[0] == pytest.approx(a[0], rel=1e-9)
    np.testing.assert_allclose(b[1], a[1], rtol=1e-6, atol=1e-9 * np.abs(a[1]).max())
    assert abs(a[1][:, 2].sum()) < 1e-9 * np.abs(a[1]).sum()  # no push up or down as a whole


def test_a_kept_layout_changes_no_bit_of_stand():
    """A training loop's StandLayout, passed on every call for moved iterates of one mesh, gives
    the value and gradient of a call without it, bit for bit; a wrong object is refused."""
    layout = atlas_bench.losses.StandLayout()
    assert layout.points == 0
    rng = np.random.default_rng(4)
    for step in range(3):
        V = V0 + 1e-3 * step * rng.standard_normal(V0.shape)
        kept = atlas_bench.losses.stand(V, F0, T=0.3, layout=layout)
        fresh = atlas_bench.losses.stand(V, F0, T=0.3)
        assert kept[0] == fresh[0]
        assert np.array_equal(kept[1], fresh[1])
        assert layout.points == len(V0)
    V = torch.tensor(V0, dtype=torch.float64, requires_grad=True)
    StandLoss(V, torch.tensor(F0), T=0.3, layout=layout).backward()
    assert torch.equal(V.grad, torch.from_numpy(atlas_bench.losses.stand(V0, F0, T=0.3)[1]))
    with pytest.raises(TypeError, match="StandLayout"):
        atlas_bench.losses.stand(V0, F0, layout={})


def test_a_flat_bottomed_box_stands_still():
    """A box resting on its face does not turn: L_stand is zero to rounding, as is L_stable."""
    V = np.array([[x, y, z] for x in (-0.2, 0.2) for y in (-0.1, 0.1) for z in (0, 0.3)])
    F = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                  [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    assert atlas_bench.losses.stand(V, F)[0] < 1e-10
    assert atlas_bench.losses.stable(V, F)[0] == 0.0


@pytest.mark.parametrize("V,F,message", [
    (np.zeros((4, 2)), [[0, 1, 2]], r"V must have shape \(n, 3\)"),
    (np.eye(3), [[0, 1, 5]], "index 5 is not a vertex"),
    (np.array([[0, 0, np.inf], [1, 0, 0], [0, 1, 0]]), [[0, 1, 2]], "not a finite number"),
])
def test_bad_arrays_raise(V, F, message):
    with pytest.raises(ValueError, match=message):
        atlas_bench.losses.stand(V, F)
    with pytest.raises(ValueError, match=message):
        atlas_bench.losses.normal(V, F)
    with pytest.raises(ValueError, match="T: must be positive"):
        atlas_bench.losses.stand(V0, F0, T=0)


def test_values_are_refines_own(tmp_path):
    """The losses of a placed shape equal those refine logs at its first iteration (L_stand at T_min)."""
    import json
    from conftest import SHAPES, cli
    config = tmp_path / "one.json"
    config.write_text(json.dumps({"iterations": 1, "restarts": [], "stop": {"skip_if_standing": False}}))
    out = tmp_path / "r.obj"
    cli("refine", SHAPES / "table-a.obj", "--config", config, "--out", out, "-q")
    terms = json.loads((tmp_path / "r.log.json").read_text())["iterations"][0]["terms"]
    mesh = atlas_bench.load_mesh(SHAPES / "table-a.obj")
    L = atlas_bench.losses
    # refine's iterate passes through its own frame (vertices shifted there and back): rounding only.
    assert L.stand(mesh.V, mesh.F, T=0.5, centroid_origin=mesh.centroid_origin)[0] == pytest.approx(
        terms["stand"]["raw"], rel=1e-12)
    assert L.stable(mesh.V, mesh.F, centroid_origin=mesh.centroid_origin)[0] == terms["stable"]["raw"]
    assert L.normal(mesh.V, mesh.F)[0] == terms["normal"]["raw"]
    assert L.b_lap(mesh.V, mesh.F)[0] == terms["b_lap"]["raw"]


@pytest.mark.skipif(not torch.cuda.is_available(), reason="no CUDA device on this machine (CI has none)")
@pytest.mark.parametrize("dtype", [torch.float32, torch.float64])
def test_a_cuda_tensor_goes_to_the_cpu_and_its_gradient_comes_back(dtype):
    """Where a GPU exists: the value and the gradient are on V's device, in V's dtype, and equal the
    CPU's (the losses run on the CPU in float64 either way)."""
    for name, loss in LOSSES.items():
        grads = {}
        for device in ("cpu", "cuda"):
            V = torch.tensor(V0, dtype=dtype, device=device, requires_grad=True)
            value = loss(V, torch.tensor(F0, device=device))
            assert value.device.type == device and value.dtype == dtype, name
            value.backward()
            assert V.grad.device.type == device and V.grad.dtype == dtype, name
            grads[device] = V.grad.cpu()
        torch.testing.assert_close(grads["cuda"], grads["cpu"], rtol=0, atol=0)


def test_the_gradient_is_returned_in_the_inputs_dtype_and_layout():
    """A float32 view with strides (a slice of a larger tensor) gives a gradient of its own shape."""
    big = torch.tensor(np.hstack([V0, V0]), dtype=torch.float32, requires_grad=True)
    V = big[:, 3:]
    assert not V.is_contiguous()
    StandLoss(V, torch.tensor(F0), T=0.3).backward()
    assert big.grad.dtype == torch.float32
    assert torch.count_nonzero(big.grad[:, :3]) == 0 and torch.count_nonzero(big.grad[:, 3:]) > 0
