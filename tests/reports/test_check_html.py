"""Checks tests/reports/check_html.py on small pages it writes: a good page (two tables of 3 rows, one
SVG image, the loader script of the contract) passes; a page whose image file is missing, a page
without tables, a page without the loader script, and a blank page fail, each for the right reason;
an image that a timer adds 3 s after load still counts (--virtual-time-budget); a missing Chromium
gives 77. The PNG decoder is checked on PNGs built here with every row filter.

    python3 tests/reports/test_check_html.py

Standard library only. Without Chromium the browser checks are skipped and the exit status is 77
when nothing failed. Ends with 'N passed, M failed[, K skipped]'; exit status 1 when a check failed."""
import os
import struct
import subprocess
import sys
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
CHECK = os.path.join(HERE, "check_html.py")
sys.path.insert(0, HERE)
import check_html  # noqa: E402  (the PNG decoder, for the unit checks)
from test_runner import Skip, run_tests  # noqa: E402

LOADER = "<script>window.addEventListener('load',()=>{for(const i of document.images)i.dataset.naturalWidth=i.naturalWidth;})</script>"

FIGURE_SVG = """<svg xmlns="http://www.w3.org/2000/svg" width="360" height="240" viewBox="0 0 360 240">
 <rect width="360" height="240" fill="#ffffff"/>
 <line x1="40" y1="200" x2="340" y2="200" stroke="#000"/><line x1="40" y1="200" x2="40" y2="20" stroke="#000"/>
 <polyline fill="none" stroke="#1f77b4" stroke-width="2" points="40,20 100,40 160,90 220,150 280,185 340,198"/>
 <polyline fill="none" stroke="#d62728" stroke-width="2" points="40,20 100,25 160,40 220,70 280,110 340,150"/>
 <text x="190" y="230" font-size="12" text-anchor="middle">phi_max (rad)</text>
</svg>
"""


def table(caption, rows):
    body = "".join(f"<tr><td>{name}</td><td>{a:.3f}</td><td>{b:.3f}</td></tr>" for name, a, b in rows)
    return (f"<table><caption>{caption}</caption><thead><tr><th>method</th><th>TRD</th><th>success</th></tr></thead>"
            f"<tbody>{body}</tbody></table>")


def page(body, loader=True):
    return ("<!doctype html><html><head><meta charset='utf-8'><title>atlas-bench report</title>"
            "<style>body{font-family:sans-serif;margin:24px}table{border-collapse:collapse;margin:12px 0}"
            "td,th{border:1px solid #888;padding:4px 10px}th{background:#dde6f0}</style></head><body>"
            f"<h1>atlas-bench report: figurines</h1>{body}{LOADER if loader else ''}</body></html>")


TWO_TABLES = (table("TRD per method", [("given/baseline", 0.412, 0.25), ("given/atlas3d", 0.018, 0.958)])
              + table("success at phi_max = 0.02", [("given/baseline", 0.02, 0.2), ("given/atlas3d", 0.02, 0.875)]))


def expect(cond, msg):
    if not cond:
        raise AssertionError(msg)


class Env:
    def __init__(self, tmp):
        self.tmp = tmp
        self.chromium = check_html.find_chromium()

    def needs_chromium(self):
        if self.chromium is None:
            raise Skip("Chromium is not installed (Debian: chromium)")

    def write_page(self, name, html, svg=True):
        d = os.path.join(self.tmp, name)
        os.makedirs(d, exist_ok=True)
        if svg:
            with open(os.path.join(d, "fig_success.svg"), "w") as f:
                f.write(FIGURE_SVG)
        path = os.path.join(d, "index.html")
        with open(path, "w") as f:
            f.write(html)
        return path

    def check(self, index, *args, env=None):
        shot = os.path.join(os.path.dirname(index), "screenshot.png")
        full_env = dict(os.environ)
        full_env.update(env or {})
        r = subprocess.run([sys.executable, CHECK, index, shot] + list(args), capture_output=True, text=True,
                           env=full_env, timeout=600)
        return r, shot


def show(r):
    return f"exit {r.returncode}\n{r.stdout}{r.stderr}"


def test_good_page_passes(env):
    env.needs_chromium()
    index = env.write_page("good", page(TWO_TABLES + '<p><img src="fig_success.svg" alt="success"></p>'))
    r, shot = env.check(index, "--expect-table-rows", "3", "--expect-images", "1")
    expect(r.returncode == 0, show(r))
    expect("tables: 2 (rows: 3, 3); images: 1 (1 loaded)" in r.stdout, show(r))
    expect("check_html: PASS" in r.stdout, show(r))
    expect(os.path.getsize(shot) > 10 * 1024, f"screenshot is {os.path.getsize(shot)} bytes")
    w, h, content, single = check_html.png_stats(shot)
    expect((w, h) == (1280, 2000) and not single and content > 100, f"screenshot {w}x{h}, {content} content rows")
    # The defaults (a table of at least 2 rows, no image needed) pass too.
    r, _ = env.check(index)
    expect(r.returncode == 0, show(r))


def test_missing_image_fails(env):
    env.needs_chromium()
    index = env.write_page("missing_img", page(TWO_TABLES + '<img src="fig_absent.svg">'))
    r, _ = env.check(index, "--expect-images", "1")
    expect(r.returncode == 1, show(r))
    expect('<img src="fig_absent.svg"> did not load (data-natural-width="0")' in r.stdout, show(r))
    expect("images: 1 (0 loaded)" in r.stdout, show(r))


def test_no_tables_fails(env):
    env.needs_chromium()
    index = env.write_page("no_tables", page('<p>No results.</p><img src="fig_success.svg">'))
    r, _ = env.check(index, "--expect-images", "1")
    expect(r.returncode == 1, show(r))
    expect("no table with at least 2 rows (0 tables" in r.stdout, show(r))
    expect("tables: 0 (rows: -); images: 1 (1 loaded)" in r.stdout, show(r))


def test_too_few_rows_or_images_fail(env):
    env.needs_chromium()
    index = env.write_page("counts", page(TWO_TABLES + '<img src="fig_success.svg">'))
    r, _ = env.check(index, "--expect-table-rows", "4", "--expect-images", "2")
    expect(r.returncode == 1, show(r))
    expect("no table with at least 4 rows (2 tables, the largest with 3 rows)" in r.stdout, show(r))
    expect("only 1 <img> elements, expected at least 2" in r.stdout, show(r))


def test_page_without_loader_script_fails(env):
    env.needs_chromium()
    index = env.write_page("no_loader", page(TWO_TABLES + '<img src="fig_success.svg">', loader=False))
    r, _ = env.check(index, "--expect-images", "1")
    expect(r.returncode == 1, show(r))
    expect("lacks the loader script" in r.stdout, show(r))


def test_late_image_within_virtual_time_budget(env):
    """An image a timer adds 3 s after load: seen with the default budget, not without one."""
    env.needs_chromium()
    late = ("<div id='late'></div><script>setTimeout(()=>{const i=new Image();"
            "i.onload=()=>{i.dataset.naturalWidth=i.naturalWidth;};i.onerror=()=>{i.dataset.naturalWidth=0;};"
            "i.src='fig_success.svg';document.getElementById('late').appendChild(i);},3000);</script>")
    index = env.write_page("late", page(TWO_TABLES + late))
    r, _ = env.check(index, "--expect-images", "1")
    expect(r.returncode == 0 and "images: 1 (1 loaded)" in r.stdout, show(r))
    r, _ = env.check(index, "--expect-images", "1", "--virtual-time-budget", "0")
    expect(r.returncode == 1 and "images: 0 (0 loaded)" in r.stdout, "without a budget: " + show(r))


def test_blank_page_fails(env):
    env.needs_chromium()
    index = env.write_page("blank", "<!doctype html><html><body></body></html>", svg=False)
    r, _ = env.check(index, "--expect-table-rows", "0")
    expect(r.returncode == 1, show(r))
    expect("single colour" in r.stdout, show(r))


def test_missing_page_fails(env):
    env.needs_chromium()
    r, _ = env.check(os.path.join(env.tmp, "nowhere", "index.html"))
    expect(r.returncode == 1 and "no such page" in r.stdout, show(r))


def test_no_chromium_gives_77(env):
    r, _ = env.check(os.path.join(env.tmp, "x.html"), env={"CHROMIUM": os.path.join(env.tmp, "no-such-browser")})
    expect(r.returncode == 77 and "not installed" in r.stdout, show(r))


def make_png(path, rows, color_type=2, filters=(0, 1, 2, 3, 4)):
    """Writes rows (lists of pixel tuples) as an 8-bit PNG, row y filtered with filters[y % len]."""
    channels = check_html.CHANNELS[color_type]
    height, width = len(rows), len(rows[0])
    raw = [bytes(v for px in row for v in px) for row in rows]
    out = bytearray()
    prev = bytes(width * channels)
    for y, line in enumerate(raw):
        ft = filters[y % len(filters)]
        enc = bytearray()
        for i, x in enumerate(line):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if ft == 0:
                pred = 0
            elif ft == 1:
                pred = a
            elif ft == 2:
                pred = b
            elif ft == 3:
                pred = (a + b) >> 1
            else:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if (pa <= pb and pa <= pc) else (b if pb <= pc else c)
            enc.append((x - pred) & 0xFF)
        out.append(ft)
        out += enc
        prev = line

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, color_type, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(bytes(out))) + chunk(b"IEND", b""))


def test_png_decoder(env):
    w, h = 37, 23
    plain = [[(250, 250, 250)] * w for _ in range(h)]
    path = os.path.join(env.tmp, "plain.png")
    make_png(path, plain)
    expect(check_html.png_stats(path) == (w, h, 0, True), f"one colour: {check_html.png_stats(path)}")
    # A gradient with a dark dot: every filter type has to be undone exactly for the count to come out.
    rgba = [[((x * 7 + y * 3) % 256, (x * y) % 256, 255 - x, 255) for x in range(w)] for y in range(h)]
    for y in range(h):
        rgba[y] = [(200, 200, 200, 255)] * w if y % 3 else rgba[y]
    path = os.path.join(env.tmp, "rgba.png")
    make_png(path, rgba, color_type=6)
    want_rows = sum(1 for y in range(h) if any(px != rgba[0][0] for px in rgba[y]))  # background: top-left
    got = check_html.png_stats(path)
    expect(got[:2] == (w, h) and got[2] == want_rows and not got[3], f"rgba: {got}, want {want_rows} content rows")
    dot = [row[:] for row in plain]
    dot[h - 1][w - 1] = (0, 0, 0)
    for filters in ((0,), (1,), (2,), (3,), (4,)):
        path = os.path.join(env.tmp, f"dot{filters[0]}.png")
        make_png(path, dot, filters=filters)
        got = check_html.png_stats(path)
        expect(got == (w, h, 1, False), f"filter {filters[0]}: {got}")
    bad = os.path.join(env.tmp, "bad.png")
    with open(bad, "wb") as f:
        f.write(b"GIF89a" + bytes(100))
    try:
        check_html.png_stats(bad)
    except check_html.PngError:
        pass
    else:
        raise AssertionError("a GIF was taken for a PNG")


TESTS = [
    test_png_decoder,
    test_no_chromium_gives_77,
    test_good_page_passes,
    test_missing_image_fails,
    test_no_tables_fails,
    test_too_few_rows_or_images_fail,
    test_page_without_loader_script_fails,
    test_late_image_within_virtual_time_budget,
    test_blank_page_fails,
    test_missing_page_fails,
]


def main():
    return run_tests(TESTS, Env, "atlas-check-html-", "pages and screenshots")


if __name__ == "__main__":
    sys.exit(main())
