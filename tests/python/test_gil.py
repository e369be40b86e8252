"""The GIL is released during the C++ work: while evaluate runs in a thread for about a second,
the interpreter's main thread keeps running (its ticks never stall for the call's length)."""
import threading
import time

import atlas_bench
from conftest import SHAPES


def test_the_main_thread_runs_while_evaluate_works():
    mesh = atlas_bench.load_mesh(SHAPES / "tee-a-fine.obj")
    done = {}

    def work():
        t0 = time.perf_counter()
        atlas_bench.evaluate(mesh, metrics=["static", "trd", "perturbation"], trials=150, dso=False, threads=1)
        done["seconds"] = time.perf_counter() - t0

    worker = threading.Thread(target=work)
    ticks = [time.perf_counter()]
    worker.start()
    while worker.is_alive():
        time.sleep(0.005)
        ticks.append(time.perf_counter())
    worker.join()
    longest_stall = max(b - a for a, b in zip(ticks, ticks[1:]))
    assert done["seconds"] > 0.5, f"the call took only {done['seconds']:.2f} s: too short to tell"
    assert longest_stall < 0.25 * done["seconds"], f"the main thread stalled {longest_stall:.2f} s of {done['seconds']:.2f} s"
