"""render's arrays are the pixels of the files `atlas-bench render` writes; refine gives the mesh
and log `atlas-bench refine` writes."""
import json

import numpy as np
import pytest
from PIL import Image

import atlas_bench
from conftest import SHAPES, cli


def test_render_is_the_commands_files(corpus, tmp_path):
    mesh = corpus / "cow.off"
    cli("render", mesh, "--up", "+y", "--extent", "1", "--views", "4", "--size", "48", "--out", tmp_path)
    r = atlas_bench.render(mesh, up="+y", extent=1, views=4, size=48)
    assert r["rgb"].shape == (4, 48, 48, 3) and r["rgb"].dtype == np.uint8
    assert r["depth"].shape == (4, 48, 48) and r["depth"].dtype == np.float32
    assert r["cameras"] == json.loads((tmp_path / "cameras.json").read_text())
    for k in range(4):
        rgb = np.asarray(Image.open(tmp_path / f"rgb_{k:03d}.png"))
        normal = np.asarray(Image.open(tmp_path / f"normal_{k:03d}.png"))
        mask = np.asarray(Image.open(tmp_path / f"mask_{k:03d}.png"))
        np.testing.assert_array_equal(r["rgb"][k], rgb[..., :3])
        np.testing.assert_array_equal(r["normal"][k], normal[..., :3])
        np.testing.assert_array_equal(np.floor(r["mask"][k].astype(np.float64) * 255 + 0.5).astype(np.uint8), mask)
        # Depth is the centre sample's and the mask the pixel's coverage: empty pixels have no depth,
        # covered ones have one.
        depth, cover = r["depth"][k], r["mask"][k]
        assert np.isinf(depth[cover == 0]).all() and np.isfinite(depth[cover == 1]).all() and (cover == 1).any()
        assert 1.0 < r["depth"][k][np.isfinite(r["depth"][k])].min() < 2.0  # the camera is 2 m from the centre


def test_render_options_are_checked():
    with pytest.raises(ValueError, match="unknown pass 'albedo'"):
        atlas_bench.render(SHAPES / "tee-a.obj", passes=["albedo"])
    with pytest.raises(ValueError, match="size: must be at least 1"):
        atlas_bench.render(SHAPES / "tee-a.obj", size=0)
    one = atlas_bench.render(SHAPES / "tee-a.obj", views=1, size=16, passes=["mask"], background="black")
    assert set(one) >= {"mask", "cameras"} and "rgb" not in one


def test_refine_is_the_commands(tmp_path):
    config = {"iterations": 40, "restarts": []}
    (tmp_path / "c.json").write_text(json.dumps(config))
    cli("refine", SHAPES / "tee-a.obj", "--config", tmp_path / "c.json", "--out", tmp_path / "r.obj", "-q")
    log_cli = json.loads((tmp_path / "r.log.json").read_text())
    seen = []
    mesh, log = atlas_bench.refine(SHAPES / "tee-a.obj", "atlas3d", config, progress=seen.append)
    placed_cli = atlas_bench.load_mesh(tmp_path / "r.obj")  # the command's output, placed again to compare alike
    placed_py = atlas_bench.place(mesh)
    np.testing.assert_allclose(placed_py.V, placed_cli.V, rtol=0, atol=1e-12)
    for key in ("method", "config", "stop_reason", "metrics", "vertices", "faces", "profile", "frame"):
        assert log[key] == log_cli[key], key
    assert [i["terms"] for i in log["iterations"]] == [i["terms"] for i in log_cli["iterations"]]
    assert len(seen) == len(log["iterations"]) and seen[0]["iteration"] == 0 and "stand" in seen[0]["terms"]
    with pytest.raises(ValueError, match="config: unknown key 'iteratons'"):
        atlas_bench.refine(SHAPES / "tee-a.obj", config={"iteratons": 3})
    with pytest.raises(ValueError, match="method 'nope'"):
        atlas_bench.refine(SHAPES / "tee-a.obj", method="nope")


def test_fidelity_of_a_mesh_with_itself_is_zero():
    mesh = atlas_bench.load_mesh(SHAPES / "tee-a.obj")
    cost = atlas_bench.fidelity(mesh, mesh)
    assert cost["chamfer_fraction_of_diagonal"] < 1e-12 and cost["hausdorff_fraction_of_diagonal"] < 1e-12
