"""load_mesh gives the vertices and faces `atlas-bench place` writes; Mesh(V, F) checks its arrays;
and every hostile file of the command line's tests gives, through load_mesh and evaluate, the
command's message as an exception (or, for a run without a verdict, the command's record)."""
import json
import os
import sys

import numpy as np
import pytest

import atlas_bench
from conftest import ROOT, SHAPES, cli, cli_records

sys.path.insert(0, str(ROOT / "tests" / "harness" / "cli"))
from hostile_cases import ROUND_TWO  # noqa: E402
from test_hostile_files import as_round_two, first_round  # noqa: E402

HOSTILE = [as_round_two(*c) for c in first_round()] + ROUND_TWO


def read_obj(path):
    """(V, F) of an OBJ that `place` wrote (v and f lines only)."""
    V, F = [], []
    for line in open(path):
        w = line.split()
        if w and w[0] == "v":
            V.append([float(x) for x in w[1:4]])
        elif w and w[0] == "f":
            F.append([int(c.split("/")[0]) - 1 for c in w[1:4]])
    return np.array(V), np.array(F)


@pytest.mark.parametrize("name,up,extent,frame", [("cow.off", "+y", 1.0, "upright"), ("head.off", "+y", 1.0, "atlas3d"),
                                                  ("pig.stl", "+z", 0.5, "upright")])
def test_load_mesh_is_place(corpus, tmp_path, name, up, extent, frame):
    out = tmp_path / "placed.obj"
    cli("place", corpus / name, "--up", up, "--extent", extent, "--frame", frame, "--out", out)
    V, F = read_obj(out)
    mesh = atlas_bench.load_mesh(corpus / name, up=up, extent=extent, frame=frame)
    assert mesh.V.dtype == np.float64 and mesh.V.shape == V.shape
    assert mesh.F.dtype == np.int32 and mesh.F.shape == F.shape
    np.testing.assert_array_equal(mesh.F, F)
    np.testing.assert_allclose(mesh.V, V, rtol=0, atol=1e-12)  # the OBJ holds 17 significant digits
    assert mesh.V[:, 2].min() == 0.0
    assert mesh.source == str(corpus / name)


def test_place_a_mesh_in_memory():
    """Mesh(V, F) of a box lying on its side, placed with up=+y, stands on its base, centred."""
    V = np.array([[x, y, z] for x in (0, 1) for y in (0, 3) for z in (0, 1)], dtype=float) + 10
    F = np.array([[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                  [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]])
    placed = atlas_bench.place(atlas_bench.Mesh(V, F), up="+y")
    assert placed.V[:, 2].min() == pytest.approx(0) and placed.V[:, 2].max() == pytest.approx(3)
    np.testing.assert_allclose(placed.V[:, :2].mean(axis=0), 0, atol=1e-12)
    assert atlas_bench.evaluate(placed, metrics=["static"])["standable_static"] is True


@pytest.mark.parametrize("V,F,message", [
    (np.zeros((3, 2)), [[0, 1, 2]], r"V must have shape \(n, 3\)"),
    (np.zeros((3, 3)), [[0, 1, 3]], "face 0 refers to vertex 3 but 3 are defined"),
    (np.zeros((3, 3)), [[0, 1, -1]], "is not a vertex index"),
    (np.zeros((3, 3)), np.zeros((0, 3), int), "F: no faces"),
    (np.array([[0, 0, np.nan], [1, 0, 0], [0, 1, 0]]), [[0, 1, 2]], "vertex 0, coordinate 2 is not a finite number"),
    (np.zeros((3, 3)), [[0.0, 1.0, 2.0]], "integer vertex indices"),
])
def test_bad_arrays_are_value_errors(V, F, message):
    with pytest.raises(ValueError, match=message):
        atlas_bench.Mesh(V, F)


def test_arrays_changed_after_the_check_are_checked_again():
    """The C++ side checks every mesh it is given, so an index changed after Mesh() is an error, not a crash."""
    mesh = atlas_bench.Mesh(np.eye(3), [[0, 1, 2]])
    mesh.F[0, 0] = 7
    with pytest.raises(ValueError, match="refers to vertex 7"):
        atlas_bench.evaluate(mesh)


@pytest.mark.parametrize("case", range(len(HOSTILE)), ids=[c[0] for c in HOSTILE])
def test_hostile_files_give_the_commands_message(tmp_path, case):
    name, make, (want_status, want_text) = HOSTILE[case]
    path = make(str(tmp_path))
    record = cli_records(tmp_path, path, "--no-dso")["meshes"][0]
    if want_status == 0:
        assert record["error"] is None
        assert len(atlas_bench.load_mesh(path).V) > 0
        assert atlas_bench.evaluate(path, dso=False) == record
        return
    assert want_text in record["error"]
    if record["error_kind"] != "error":  # a run without a verdict: the record, as the command writes it
        assert atlas_bench.evaluate(path, dso=False) == record
        return
    with pytest.raises((ValueError, OSError)) as e:
        atlas_bench.evaluate(path, dso=False)
    assert str(e.value) == record["error"]
    # load_mesh is `place`: a file place reads (a flat one, say) loads; one it refuses raises its message.
    placed = cli("place", path, "--out", tmp_path / "placed.obj", check=False)
    if placed.returncode == 0:
        assert len(atlas_bench.load_mesh(path).V) > 0
        return
    with pytest.raises((ValueError, OSError)) as e:
        atlas_bench.load_mesh(path)
    assert "atlas-bench place: " + str(e.value) == placed.stderr.strip()
