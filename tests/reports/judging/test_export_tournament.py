"""`atlas-bench judge export-tournament` against GPTEval3D's tournament layout (assets/data_format.md)
and the way its code reads a method folder (utils/t23d_tournament.py, T23DMethod): config.json with
its six criteria in order, prompts.json, methods/<method>/<prompt index>/0/rgb_<i>.png and
normal_<i>.png with unpadded indices, every view found; the views in threestudio's test order (its
azimuths include 360, so view 119 is view 0 again); rgb over white and normals over black, RGB.

Usage: test_export_tournament.py ATLAS_BENCH
"""
import glob
import json
import os
import os.path as osp
import struct
import subprocess
import sys
import tempfile
import zlib

HERE = osp.dirname(osp.abspath(__file__))
sys.path.insert(0, osp.join(HERE, "..", "..", "harness", "run"))
from store_fixture import write_suite  # noqa: E402

GPTEVAL3D_CRITERIA = ["[0] Text-Asset Alignment", "[1] 3D Plausibility", "[2] Text-Geometry Alignment",
                      "[3] Texture Details", "[4] Geometry Details", "[5] Overall"]
SIZE = 24
VIEWS = 120
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def png_pixels(path):
    """(width, height, colour type, rows of bytes) of an 8-bit, non-interlaced PNG."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, header = 8, b"", None
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    width, height, depth, colour, _, _, interlace = header
    assert depth == 8 and interlace == 0, path
    channels = {0: 1, 2: 3, 4: 2, 6: 4}[colour]
    raw, stride, rows, prev = zlib.decompress(idat), width * channels, [], bytearray(width * channels)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b, c = prev[i], prev[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + a) & 255
            elif kind == 2:
                line[i] = (line[i] + b) & 255
            elif kind == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(bytes(line))
        prev = line
    return width, height, colour, rows


def gpteval3d_method_prompt_ids(path, prompts):
    """The prompt ids T23DMethod finds in a method folder."""
    return set(int(f) for f in os.listdir(path) if not f.startswith(".") and int(f) in range(len(prompts)))


def main(binary):
    with tempfile.TemporaryDirectory(prefix="tournament-") as tmp:
        suite = write_suite(osp.join(tmp, "suite"), methods=["baseline", "cut-plane"], metrics=["static", "trd"])
        store = osp.join(tmp, "store")
        r = subprocess.run([binary, "run", suite, "--out", store, "-q"], capture_output=True, text=True)
        check(r.returncode == 0, f"the fixture run exits 0 ({r.stderr[-300:]})")
        out = osp.join(tmp, "tournament")
        r = subprocess.run([binary, "judge", "export-tournament", store, "--out", out, "--size", str(SIZE), "-q"],
                           capture_output=True, text=True)
        check(r.returncode == 0, f"export-tournament exits 0 ({r.stderr[-300:]})")
        check("2 methods, 3 prompts, 6 objects of 120 views" in r.stdout, f"it says what it wrote: {r.stdout.strip()}")
        with open(osp.join(out, "config.json")) as f:
            cfg = json.load(f)
        check([c[0] for c in cfg["criteria"]] == GPTEVAL3D_CRITERIA, "config.json: GPTEval3D's criteria in order")
        check("ensembles" in cfg and cfg["ensembles"] is None, "config.json: ensembles null (GPTEval3D reads the key)")
        with open(osp.join(out, "prompts.json")) as f:
            prompts = json.load(f)
        check(prompts == ["a leaning", "a pillar", "a squat"], f"prompts.json: one prompt per id ({prompts})")
        methods = sorted(os.listdir(osp.join(out, "methods")))
        check(methods == ["given-baseline", "given-cut-plane"], f"one folder per source/method ({methods})")
        check(sorted(cfg["methods"]) == methods, "config.json names the method folders")
        for m in methods:
            path = osp.join(out, "methods", m)
            ids = gpteval3d_method_prompt_ids(path, prompts)
            check(ids == {0, 1, 2}, f"{m}: T23DMethod finds every prompt id ({sorted(ids)})")
            for pid in sorted(ids):
                rgbs = sorted(glob.glob(osp.join(path, str(pid), "0", "rgb_*.png")))
                sfns = sorted(glob.glob(osp.join(path, str(pid), "0", "normal_*.png")))
                check(len(rgbs) == len(sfns) == VIEWS, f"{m}/{pid}: {len(rgbs)} rgb and {len(sfns)} normal views")
                view_ids = [(i % len(rgbs)) for i in range(0, len(rgbs), len(rgbs) // 4)]
                found = all(osp.isfile(osp.join(path, str(pid), "0", f"{k}_{v}.png"))
                            for v in view_ids for k in ("rgb", "normal"))
                check(found and view_ids == [0, 30, 60, 90], f"{m}/{pid}: GPTEval3D's 4-view pick {view_ids} found")
        one = osp.join(out, "methods", "given-baseline", "1", "0")
        check(osp.isfile(osp.join(one, "rgb_7.png")) and not osp.exists(osp.join(one, "rgb_007.png")),
              "view indices are unpadded (rgb_7.png)")
        w, h, colour, rgb0 = png_pixels(osp.join(one, "rgb_0.png"))
        check((w, h, colour) == (SIZE, SIZE, 2), f"rgb: {w} x {h}, RGB (colour type {colour})")
        _, _, colour_n, normal0 = png_pixels(osp.join(one, "normal_0.png"))
        check(colour_n == 2, "normal: RGB")
        check(rgb0[0][:3] == b"\xff\xff\xff", f"rgb background white ({list(rgb0[0][:3])})")
        check(normal0[0][:3] == b"\x00\x00\x00", f"normal background black ({list(normal0[0][:3])})")
        centre = normal0[SIZE // 2][3 * (SIZE // 2):3 * (SIZE // 2) + 3]
        check(centre != b"\x00\x00\x00", f"the object's normal at the centre is not background ({list(centre)})")
        # threestudio's test split: linspace(0, 360, 120) ends where it starts.
        _, _, _, rgb119 = png_pixels(osp.join(one, "rgb_119.png"))
        _, _, _, rgb60 = png_pixels(osp.join(one, "rgb_60.png"))
        check(rgb119 == rgb0, "view 119 is view 0 again (azimuths 0 .. 360, threestudio's test order)")
        check(rgb60 != rgb0, "view 60 looks from the other side")
        with open(osp.join(out, "atlas_bench.json")) as f:
            about = json.load(f)
        check(about["prompt_ids"] == {"0": "leaning", "1": "pillar", "2": "squat"}, "atlas_bench.json maps indices to ids")
        az = [v["azimuth_deg"] for v in about["views"]["cameras"]["views"]] if isinstance(about["views"]["cameras"], dict) \
            else [v["azimuth_deg"] for v in about["views"]["cameras"]]
        check(abs(az[1] - 360 / 119) < 1e-9 and abs(az[-1] - 360) < 1e-9, f"azimuth step 360/119 ({az[1]}, last {az[-1]})")
        r = subprocess.run([binary, "judge", "export-tournament", store, "--out", out, "--size", str(SIZE), "-q"],
                           capture_output=True, text=True)
        check(r.returncode != 0 and out in r.stderr and "not an empty folder" in r.stderr,
              f"a second export into the written folder is refused, naming it ({r.returncode}: {r.stderr.strip()[:160]})")
        check(not any(".partial-" in n for n in os.listdir(tmp)), "no partial folder is left behind")
    print(f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
