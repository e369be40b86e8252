"""No leak across calls: 1,000 evaluate calls (static and TRD, no DSO) on a small mesh grow the
process's resident memory by less than 10 MB; so do 1,000 L_stand gradients."""
import os

import atlas_bench
from conftest import SHAPES
from shapes import lumpy_body


def resident_mb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2 ** 20


def grows_by(call, n=1000, warm=50):
    for _ in range(warm):
        call()
    before = resident_mb()
    for _ in range(n):
        call()
    return resident_mb() - before


def test_evaluate_does_not_leak():
    mesh = atlas_bench.load_mesh(SHAPES / "tee-a.obj")
    growth = grows_by(lambda: atlas_bench.evaluate(mesh, metrics=["static", "trd"], threads=1))
    assert growth < 10, f"resident memory grew by {growth:.1f} MB over 1000 calls"


def test_stand_gradient_does_not_leak():
    V, F = lumpy_body()
    growth = grows_by(lambda: atlas_bench.losses.stand(V, F, T=0.2, threads=1))
    assert growth < 10, f"resident memory grew by {growth:.1f} MB over 1000 calls"
