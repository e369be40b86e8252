"""Atlas3D's standing losses inside a threestudio mesh-refinement stage.

Registers "magic3d-stand-system": threestudio's Magic3D system whose refinement stage (a DMTet
mesh, the geometry's isosurface()) also minimises atlas-bench's L_stand and L_stable, so the mesh learns to stand
while the guidance shapes it. Put this file where threestudio imports custom systems (for example
custom/atlas_stand/__init__.py, imported by threestudio's launch.py), then run the refinement stage
with `system_type: magic3d-stand-system` and the keys below.

Config keys it adds (under `system`):
    loss.lambda_stand   weight of L_stand (default 0: off; the paper's 1e5 against SDS 1)
    loss.lambda_stable  weight of L_stable (default 0: off; the paper's 1e5)
    stand_T             simulated seconds of L_stand (default 2.0; Atlas3D grows it from 0.5)
    stand_scale         metres per threestudio unit (default 1.0: its [-1, 1] box is a 2 m body)

L_stand runs on the CPU in float64 (atlas-bench's simulator); the vertices go over and the gradient
comes back to the GPU each step. threestudio's meshes are z-up, as atlas-bench's losses expect.
"""
from dataclasses import dataclass

from atlas_bench.torch import StableLoss, StandLoss


def stand_terms(mesh, lambda_stand, lambda_stable, T=2.0, scale=1.0):
    """The weighted standing terms of `mesh` (anything with v_pos (n, 3) and t_pos_idx (m, 3)
    tensors, as threestudio's Mesh), and their raw values for logging: (loss, {name: value})."""
    V = mesh.v_pos * scale
    loss, values = 0.0, {}
    if lambda_stand > 0:
        values["loss_stand"] = StandLoss(V, mesh.t_pos_idx, T=T)
        loss = loss + lambda_stand * values["loss_stand"]
    if lambda_stable > 0:
        values["loss_stable"] = StableLoss(V, mesh.t_pos_idx)
        loss = loss + lambda_stable * values["loss_stable"]
    return loss, values


try:
    import threestudio
    from threestudio.systems.magic3d import Magic3D
except ImportError:  # atlas-bench's own tests import stand_terms without threestudio
    threestudio = None

if threestudio is not None:

    @threestudio.register("magic3d-stand-system")
    class Magic3DStand(Magic3D):
        @dataclass
        class Config(Magic3D.Config):
            stand_T: float = 2.0
            stand_scale: float = 1.0

        cfg: Config

        def training_step(self, batch, batch_idx):
            step = super().training_step(batch, batch_idx)
            if not self.cfg.refinement:
                return step
            # The stage's mesh as its renderer extracts it (differentiable in the geometry's parameters).
            extra, values = stand_terms(self.geometry.isosurface(), self.C(self.cfg.loss.get("lambda_stand", 0.0)),
                                        self.C(self.cfg.loss.get("lambda_stable", 0.0)), self.cfg.stand_T,
                                        self.cfg.stand_scale)
            for name, value in values.items():
                self.log(f"train/{name}", value)
            return {"loss": step["loss"] + extra}
