"""torch is an extra: with it unimportable, the package imports, loads, evaluates and gives the
numpy losses; only atlas_bench.torch needs it, and says how to get it."""
import subprocess
import sys

from conftest import SHAPES

SCRIPT = f"""
import sys
sys.modules["torch"] = None  # as if torch were not installed
import atlas_bench
mesh = atlas_bench.load_mesh({str(SHAPES / "tee-a.obj")!r})
record = atlas_bench.evaluate(mesh, metrics=["static", "trd"])
value, grad = atlas_bench.losses.stand(mesh.V, mesh.F, T=0.1)
assert record["trd"] > 0 and value > 0 and grad.shape == mesh.V.shape
assert "torch" not in [m for m in sys.modules if sys.modules[m] is not None]
try:
    import atlas_bench.torch
except ImportError as e:
    print("ImportError:", e)
"""


def test_the_package_works_without_torch():
    p = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "ImportError:" in p.stdout and "pip install" in p.stdout, p.stdout
