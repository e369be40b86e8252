"""examples/threestudio_stand_loss.py: its loss composition, on a threestudio-like mesh of tensors,
is the weighted sum of StandLoss and StableLoss, and its gradient reaches the vertices."""
import importlib.util
import types

import torch

from atlas_bench.torch import StableLoss, StandLoss
from conftest import ROOT
from shapes import lumpy_body


def test_stand_terms_weigh_the_losses():
    spec = importlib.util.spec_from_file_location("threestudio_stand_loss",
                                                  ROOT / "examples" / "threestudio_stand_loss.py")
    example = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(example)  # without threestudio installed: the function only
    V, F = lumpy_body()
    v_pos = torch.tensor(V, dtype=torch.float32, requires_grad=True)
    mesh = types.SimpleNamespace(v_pos=v_pos, t_pos_idx=torch.tensor(F, dtype=torch.int64))
    loss, values = example.stand_terms(mesh, 1e5, 2e5, T=0.5, scale=1.0)
    expected = 1e5 * StandLoss(v_pos, mesh.t_pos_idx, T=0.5) + 2e5 * StableLoss(v_pos, mesh.t_pos_idx)
    assert set(values) == {"loss_stand", "loss_stable"}
    assert torch.allclose(loss, expected)
    loss.backward()
    assert v_pos.grad is not None and torch.isfinite(v_pos.grad).all() and v_pos.grad.abs().sum() > 0
    zero, none = example.stand_terms(mesh, 0, 0)
    assert zero == 0.0 and none == {}
