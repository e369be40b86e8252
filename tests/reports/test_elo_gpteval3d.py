"""`atlas-bench elo` against GPTEval3D's own fit (glide_elo_reference.py: its Adam schedule) on
random tournaments of 2 to 6 methods with 15 % draws, written as GPTEval3D's comparisons.json:
with one method frozen at 1000 (as GPTEval3D freezes DreamFusion) the ratings agree to 1e-4 Elo;
without an anchor they differ by one constant per tournament (Adam's per-coordinate steps let
GPTEval3D's mean drift from 1000, ours stays there), which the test measures and prints; with
`--gauge gpteval3d` the free ratings are GPTEval3D's to 1e-4 Elo.

Usage: test_elo_gpteval3d.py ATLAS_BENCH"""
import json
import os
import subprocess
import sys
import tempfile

import random
import statistics

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from glide_elo_reference import glide_elo  # noqa: E402


def tournament(rng, n):
    """(methods, games) of one random tournament: Bradley-Terry strengths, 15 % draws."""
    methods = [f"method-{k}" for k in range(n)]
    strength = [rng.gauss(0, 150) for _ in range(n)]
    games = []
    for _ in range(40 * n):
        i, j = rng.sample(range(n), 2)
        if rng.random() < 0.15:
            result = 0
        else:
            p = 1 / (1 + 10 ** ((strength[j] - strength[i]) / 400))
            result = -1 if rng.random() < p else 1
        games.append((methods[i], methods[j], result))
    return methods, games


def ours(binary, tmp, games, anchor=None, gauge=None):
    path = os.path.join(tmp, "comparisons.json")
    with open(path, "w") as f:  # GPTEval3D's file: criterion 5 (overall), keyed as its code keys it
        json.dump({"5": [{"m1": a, "m2": b, "result": r} for a, b, r in games]}, f)
    out = os.path.join(tmp, "elo.json")
    cmd = [binary, "elo", "--judgments", path, "--bootstrap", "0", "--json", out]
    if anchor:
        cmd += ["--anchor", f"{anchor}=1000"]
    if gauge:
        cmd += ["--gauge", gauge]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    ratings = json.load(open(out))["criteria"]["overall"]["ratings"]
    return {m: r["elo"] for m, r in ratings.items()}


def main():
    binary = sys.argv[1]
    rng = random.Random(2026)
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        for t, n in enumerate([2, 3, 4, 5, 6, 6]):
            methods, games = tournament(rng, n)
            anchored = ours(binary, tmp, games, anchor=methods[0])
            ref_anchored = glide_elo(methods, games, frozen={methods[0]})
            worst = max(abs(anchored[m] - ref_anchored[m]) for m in methods)
            free = ours(binary, tmp, games)
            ref_free = glide_elo(methods, games)
            offsets = [free[m] - ref_free[m] for m in methods]
            spread = max(offsets) - min(offsets)
            mean_ref = statistics.mean(ref_free.values())
            print(f"tournament {t}: {n} methods, {len(games)} games: anchored, worst difference {worst:.2e} Elo; "
                  f"free, ours - GPTEval3D's = {statistics.mean(offsets):+.3f} Elo for every method (spread {spread:.1e}; "
                  f"GPTEval3D's mean {mean_ref:.3f}, ours {statistics.mean(free.values()):.3f})")
            if not worst < 1e-4:
                print(f"FAIL tournament {t}: anchored ratings differ by {worst} Elo")
                failures += 1
            gauged = ours(binary, tmp, games, gauge="gpteval3d")
            worst_gauged = max(abs(gauged[m] - ref_free[m]) for m in methods)
            print(f"tournament {t}: --gauge gpteval3d, worst difference from GPTEval3D's free ratings {worst_gauged:.2e} Elo")
            if not worst_gauged < 1e-4:
                print(f"FAIL tournament {t}: --gauge gpteval3d differs from GPTEval3D's free fit by {worst_gauged} Elo")
                failures += 1
            if not spread < 1e-3:
                print(f"FAIL tournament {t}: the free ratings differ by more than one constant (spread {spread})")
                failures += 1
    print("elo against GPTEval3D's fit:", "ok" if failures == 0 else f"{failures} failures")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
