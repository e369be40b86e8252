"""The refinement as a user writes it in a few lines of PyTorch: Adam on the vertices of table-a
(prompts/shapes, the tuning part: a four-legged table with one leg 3 cm short, TRD 0.061 as it
is) under StandLoss and StableLoss, with a smoothness term on the displacement written in torch.
After 200 steps it stands (TRD < 0.02 under evaluate) within 1 % Chamfer of its input."""
import numpy as np
import torch

import atlas_bench
from atlas_bench.torch import StableLoss, StandLoss
from conftest import SHAPES

STEPS = 200
WEIGHTS = {"stand": 1e5, "stable": 1e5, "smooth": 1e5}


def uniform_laplacian(F: torch.Tensor, n: int):
    """D -> D - (mean of D over each vertex's edge neighbours), the umbrella operator of the mesh."""
    E = torch.cat([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    E = torch.unique(torch.sort(E, dim=1).values, dim=0)
    degree = torch.zeros(n, dtype=torch.float64).index_add_(0, E.flatten(), torch.ones(E.numel(), dtype=torch.float64))

    def apply(D):
        neighbours = torch.zeros_like(D).index_add_(0, E[:, 0], D[E[:, 1]]).index_add_(0, E[:, 1], D[E[:, 0]])
        return D - neighbours / degree[:, None]
    return apply


def refine_in_torch(mesh: atlas_bench.Mesh):
    """Adam (lr 1e-3 of the diagonal, as refine's) on V; returns the refined vertices and the log."""
    V0 = torch.tensor(mesh.V)
    F = torch.tensor(mesh.F, dtype=torch.int64)
    diagonal = float(torch.linalg.norm(V0.max(0).values - V0.min(0).values))
    laplacian = uniform_laplacian(F, len(V0))
    V = V0.clone().requires_grad_(True)
    adam = torch.optim.Adam([V], lr=1e-3 * diagonal)
    log = []
    for _ in range(STEPS):
        adam.zero_grad()
        stand, stable = StandLoss(V, F, T=1.0), StableLoss(V, F)
        smooth = (laplacian(V - V0) ** 2).sum(dim=1).mean() / diagonal ** 2
        loss = WEIGHTS["stand"] * stand + WEIGHTS["stable"] * stable + WEIGHTS["smooth"] * smooth
        loss.backward()
        adam.step()
        log.append((stand.item(), stable.item(), smooth.item()))
    return V.detach().numpy(), log


def test_a_few_lines_of_adam_make_the_table_stand():
    mesh = atlas_bench.load_mesh(SHAPES / "table-a.obj")
    before = atlas_bench.evaluate(mesh, dso=False)
    assert before["trd"] > 0.05  # it falls onto its short leg
    V, log = refine_in_torch(mesh)
    assert log[-1][0] < 1e-3 * log[0][0]  # L_stand fell by three orders
    refined = atlas_bench.Mesh(V, mesh.F)
    after = atlas_bench.evaluate(atlas_bench.place(refined), dso=False)
    cost = atlas_bench.fidelity(mesh, refined)
    print(f"table-a, {STEPS} Adam steps: TRD {before['trd']:.4f} -> {after['trd']:.5f}, "
          f"Chamfer {100 * cost['chamfer_fraction_of_diagonal']:.2f} % of the diagonal")
    assert after["trd"] < 0.02
    assert cost["chamfer_fraction_of_diagonal"] < 0.01
    assert np.isfinite(V).all()
