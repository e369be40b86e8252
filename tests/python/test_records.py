"""atlas_bench.evaluate gives the record `atlas-bench evaluate --json` writes, key for key and
value for value, on five corpus meshes and three shapes, under both profiles; and a Mesh in
memory gives the record of its file."""
import json

import numpy as np
import pytest

import atlas_bench
from conftest import SHAPES, cli, cli_records

# (file under the corpus or the shapes, its up axis, the extent it is scaled to); closed and open
# surfaces, OFF and STL, 1.2k to 8.6k vertices, standing and falling. pig.stl is refused under profile
# exact (its caps make no solid): the exception must carry the command's message.
CORPUS_CASES = [("elk.off", "+y", 1.0), ("cow.off", "+y", 1.0), ("hand.off", "+z", 1.0), ("head.off", "+y", 1.0),
                ("pig.stl", "+z", 1.0), ("bull.off", "+y", 1.0)]
SHAPE_CASES = [("bust-a.obj", "+z", None), ("table-a.obj", "+z", None), ("tee-a.obj", "+z", None)]
PROFILES = ["atlas3d", "exact"]


def cases(corpus):
    return [(corpus / f, up, e) for f, up, e in CORPUS_CASES] + [(SHAPES / f, up, e) for f, up, e in SHAPE_CASES]


@pytest.fixture(scope="module")
def cli_side(corpus, tmp_path_factory):
    """Every case's CLI record, by (profile, file); one command per profile, up axis and extent."""
    tmp = tmp_path_factory.mktemp("cli")
    records = {}
    for profile in PROFILES:
        groups = {}
        for path, up, extent in cases(corpus):
            groups.setdefault((up, extent), []).append(path)
        for (up, extent), paths in groups.items():
            args = [*paths, "--up", up, "--profile", profile] + (["--extent", extent] if extent else [])
            for r in cli_records(tmp, *args)["meshes"]:
                records[(profile, r["mesh"])] = r
    return records


@pytest.mark.parametrize("profile", PROFILES)
@pytest.mark.parametrize("case", range(len(CORPUS_CASES) + len(SHAPE_CASES)))
def test_evaluate_equals_the_command(corpus, cli_side, profile, case):
    path, up, extent = cases(corpus)[case]
    expected = cli_side[(profile, str(path))]
    if expected["error_kind"] == "error":
        with pytest.raises(ValueError) as e:
            atlas_bench.evaluate(path, profile, up=up, extent=extent)
        assert str(e.value) == expected["error"]
        assert (path.name, profile) == ("pig.stl", "exact"), expected["error"]
        return
    got = atlas_bench.evaluate(path, profile, up=up, extent=extent)
    assert sorted(got) == sorted(expected)
    for key in expected:
        assert got[key] == expected[key], f"{path.name} {profile}: {key}: {got[key]!r} != {expected[key]!r}"


def test_a_mesh_in_memory_gives_its_files_record(corpus, cli_side):
    """The same arrays through Mesh(V, F) (no file) give the file's record but for its name."""
    path, up, extent = cases(corpus)[len(CORPUS_CASES)]  # bust-a: its own units, z up
    expected = cli_side[("atlas3d", str(path))]
    raw = atlas_bench.load_mesh(path, frame="atlas3d")  # the atlas3d frame keeps the body the same
    mesh = atlas_bench.Mesh(raw.V, raw.F)
    got = atlas_bench.evaluate(mesh, id="bust-a")
    assert got["mesh"] == "(arrays)" and got["id"] == "bust-a"
    for key in ("trd", "standable_static", "mass", "volume", "final_tilt_deg", "dso_angle_deg"):
        assert got[key] == pytest.approx(expected[key], rel=1e-9, abs=1e-12), key


def test_metrics_choose_what_runs(corpus):
    path = SHAPES / "table-a.obj"
    r = atlas_bench.evaluate(path, metrics=["static", "trd"])
    assert r["trd"] is not None and r["dso_angle_deg"] is None and r["perturbation"] is None
    r = atlas_bench.evaluate(path, dso=False)
    assert r["dso_angle_deg"] is None and r["trd"] is not None
    r = atlas_bench.evaluate(path, metrics=["static"])
    assert r["trd"] is None and r["standable_static"] is False
    with pytest.raises(ValueError, match="unknown metric 'clip'"):
        atlas_bench.evaluate(path, metrics=["clip"])


def test_parameters_are_the_commands(tmp_path):
    """evaluation_parameters() is the "parameters" header of the command's result file."""
    doc = cli_records(tmp_path, SHAPES / "table-a.obj", "--profile", "exact", "--metrics", "perturbation",
                      "--trials", "7")
    got = atlas_bench.evaluation_parameters("exact", ["static", "trd", "perturbation", "dso"], trials=7)
    assert got == doc["parameters"]


def test_threads_do_not_change_the_record():
    path = SHAPES / "tee-a.obj"
    one = atlas_bench.evaluate(path, metrics=["static", "trd", "perturbation"], trials=10, threads=1)
    two = atlas_bench.evaluate(path, metrics=["static", "trd", "perturbation"], trials=10, threads=2)
    assert one == two


def test_sweep_and_replay_match_the_record():
    path = SHAPES / "table-a.obj"
    sweep = atlas_bench.perturbation_sweep(path, [0.0, 0.05], trials=8)
    assert sweep["phi_max"] == [0.0, 0.05] and len(sweep["success_rate"]) == 2
    replay = atlas_bench.replay(path, 0.0, 0.0)
    assert isinstance(replay["t"], np.ndarray) and replay["t"][-1] == pytest.approx(2.0)
    # The upright trial is TRD's run: the same final tilt to the bit (table-a tips 3.7 degrees onto
    # a leg pair and settles, its top within the success band).
    assert replay["final_tilt_deg"] == atlas_bench.evaluate(path, dso=False)["final_tilt_deg"]
    printed = cli("replay", path, "--phi-x", "0.3", "--phi-y", "0").stdout.splitlines()[-1]
    tilted = atlas_bench.replay(path, 0.3, 0.0)
    assert printed.endswith("SUCCESS" if tilted["success"] else "FAILURE")
    assert f"final tilt {tilted['final_tilt_deg']:.4f} deg" in printed
    assert f"worst judged deviation {100 * tilted['worst_deviation']:.4f} %" in printed
    json.dumps({k: v for k, v in replay.items() if not isinstance(v, np.ndarray)})


def small_cube(side):
    """A closed cube of `side` metres, lowest face on z = 0, as 12 counter-clockwise triangles."""
    V = np.array([[x, y, z] for z in (0, side) for y in (0, side) for x in (0, side)], dtype=float)
    F = np.array([[0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4], [2, 6, 3], [3, 6, 7],
                  [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5]], dtype=np.int32)
    return atlas_bench.Mesh(V, F, source="cube")


def test_the_stable_step_fallback_is_the_commands(tmp_path):
    """A 0.1 m cube (1 kg) is integration_unstable at 1 ms: by default it runs at its stable step and
    says so, as the command does; dt_fallback=False keeps the flag, as --no-dt-fallback."""
    cube = small_cube(0.1)
    path = tmp_path / "cube.obj"
    path.write_text("".join(f"v {x!r} {y!r} {z!r}\n" for x, y, z in cube.V.tolist())
                    + "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in cube.F.tolist()))
    fell_back = atlas_bench.evaluate(path, dso=False)
    assert fell_back["authors_dt_unstable"] is True and fell_back["error"] is None
    assert fell_back["dt"] < 1e-3 and fell_back["trd"] < 1e-3
    cli_record = cli_records(tmp_path, path, "--no-dso")["meshes"][0]
    assert {k: v for k, v in fell_back.items() if k != "mesh"} == {k: v for k, v in cli_record.items() if k != "mesh"}
    flagged = atlas_bench.evaluate(path, dso=False, dt_fallback=False)
    assert flagged["error_kind"] == "integration_unstable" and flagged["trd"] is None
    assert flagged["authors_dt_unstable"] is False
    with pytest.raises(ValueError, match="dt_fallback"):
        atlas_bench.evaluate(path, dso=False, dt_fallback="no")
