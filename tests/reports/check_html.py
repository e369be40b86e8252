"""Checks that a report page renders in a real browser: headless Chromium takes a screenshot of it and
dumps its DOM after the page's scripts ran, and this script checks both.

    python3 tests/reports/check_html.py INDEX.html SCREENSHOT.png [--expect-table-rows N] [--expect-images K]

Checks
  * the screenshot (1280 x 2000 window) is a PNG of more than 10 KB that is not one single colour
    (decoded with zlib from the standard library; a blank white page is about 11.6 KB, so the size
    alone says little);
  * the dumped DOM holds at least one <table> with at least N <tr> rows (default 2; 0 turns it off);
  * it holds at least K <img> elements (default 0), and every <img> loaded: see the contract below.

THE CONTRACT FOR THE PAGE (index.html, written by `atlas-bench report`)
  The check cannot inject anything into the page, so the page itself reports whether its images
  loaded. It must contain this script (anywhere; end of <body> is fine), which, once the page and
  all of its images finished loading, stores each image's natural width in the attribute
  data-natural-width of that <img>:

    <script>window.addEventListener('load',()=>{for(const i of document.images)i.dataset.naturalWidth=i.naturalWidth;})</script>

  An image that loaded gets a width > 0 (an SVG written by reports/figures.py: its width in CSS px);
  a missing or broken file gets data-natural-width="0"; an <img> without the attribute means the
  script is missing or did not run. Every <img> must end up with a value > 0. Images referenced by
  relative paths (<img src="fig_success.svg">) load from the page's folder over file://.

Chromium runs as `chromium --headless --no-sandbox --disable-gpu ... --user-data-dir=FRESH_TEMP_DIR`,
twice (screenshot, then --dump-dom), each with --virtual-time-budget (default 5000 ms of virtual
time, so timers and late loads settle before the output is taken). Its stderr carries D-Bus and
GPU noise and is not read for errors: only its exit status and outputs count.

Exit status: 0 pass, 1 fail (what was missing is printed), 77 when Chromium is not installed
(Debian: apt-get install chromium), 2 on bad usage. The counts found are printed either way.
Set CHROMIUM=/path/to/binary to use another binary."""
import argparse
import html.parser
import os
import pathlib
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time
import zlib

MIN_PNG_BYTES = 10 * 1024
WINDOW = "1280,2000"
CHROMIUM_FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--disable-quic",
    "--no-first-run", "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--hide-scrollbars", "--mute-audio", "--no-default-browser-check",
]
SKIP = 77


def find_chromium():
    env = os.environ.get("CHROMIUM")
    if env:
        return env if os.path.isfile(env) and os.access(env, os.X_OK) else None
    for name in ("chromium", "chromium-browser", "google-chrome", "chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def run_chromium(binary, args, timeout):
    """Runs Chromium with a fresh profile; returns (exit status or None on timeout, stdout bytes, seconds)."""
    profile = tempfile.mkdtemp(prefix="atlas-chromium-")
    cmd = [binary] + CHROMIUM_FLAGS + [f"--user-data-dir={profile}"] + args
    start = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, stdin=subprocess.DEVNULL,
                            start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=timeout)
        status = proc.returncode
    except subprocess.TimeoutExpired:
        # The browser's helper processes share the session (and group) it was started in.
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        out, _ = proc.communicate()
        status = None
    finally:
        shutil.rmtree(profile, ignore_errors=True)
    return status, out, time.monotonic() - start


# ----------------------------------------------------------------------------------------------
# PNG, with the standard library only

class PngError(Exception):
    pass


CHANNELS = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}


def _add_bytes(a, b):
    """Byte-wise (a + b) mod 256 of two equal-length byte strings, using one big-integer addition."""
    n = len(a)
    if n == 0:
        return b""
    x = int.from_bytes(a, "big")
    y = int.from_bytes(b, "big")
    low = int.from_bytes(b"\x7f" * n, "big")
    high = int.from_bytes(b"\x80" * n, "big")
    return (((x & low) + (y & low)) ^ ((x ^ y) & high)).to_bytes(n, "big")


def _unfilter(ftype, line, prev, bpp):
    if ftype == 0:
        return bytes(line)
    if ftype == 2:
        return _add_bytes(line, prev)
    out = bytearray(line)
    n = len(out)
    if ftype == 1:
        for i in range(bpp, n):
            out[i] = (out[i] + out[i - bpp]) & 0xFF
    elif ftype == 3:
        for i in range(n):
            left = out[i - bpp] if i >= bpp else 0
            out[i] = (out[i] + ((left + prev[i]) >> 1)) & 0xFF
    elif ftype == 4:
        for i in range(n):
            a = out[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            p = a + b - c
            pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            pred = a if (pa <= pb and pa <= pc) else (b if pb <= pc else c)
            out[i] = (out[i] + pred) & 0xFF
    else:
        raise PngError(f"unknown row filter {ftype}")
    return bytes(out)


def png_stats(path):
    """(width, height, rows holding a pixel unlike the top-left one, whether the image is one colour)."""
    with open(path, "rb") as f:
        data = f.read()
    if not data.startswith(b"\x89PNG\r\n\x1a\n"):
        raise PngError("not a PNG (bad signature)")
    pos, idat, header = 8, [], None
    while pos + 8 <= len(data):
        length, ctype = struct.unpack(">I4s", data[pos:pos + 8])
        chunk = data[pos + 8:pos + 8 + length]
        if len(chunk) != length:
            raise PngError("truncated chunk")
        if ctype == b"IHDR":
            header = struct.unpack(">IIBBBBB", chunk)
        elif ctype == b"IDAT":
            idat.append(chunk)
        elif ctype == b"IEND":
            break
        pos += 12 + length
    if header is None or not idat:
        raise PngError("no IHDR or no IDAT chunk")
    width, height, depth, color, _, _, interlace = header
    if color not in CHANNELS or width == 0 or height == 0:
        raise PngError(f"unsupported header {header}")
    if interlace:
        raise PngError("interlaced PNGs are not supported")
    try:
        raw = zlib.decompress(b"".join(idat))
    except zlib.error as err:
        raise PngError(f"image data does not inflate: {err}")
    bits = depth * CHANNELS[color]
    stride = (width * bits + 7) // 8
    bpp = max(1, bits // 8)
    if len(raw) < height * (stride + 1):
        raise PngError("image data is shorter than the header says")
    prev = bytes(stride)
    background = None
    content_rows = 0
    for y in range(height):
        off = y * (stride + 1)
        row = _unfilter(raw[off], raw[off + 1:off + 1 + stride], prev, bpp)
        if background is None:
            # The background: the top-left pixel repeated over the row (for depths below 8 bits, the first byte).
            background = (row[:bpp] * (stride // bpp + 1))[:stride]
        if row != background:
            content_rows += 1
        prev = row
    return width, height, content_rows, content_rows == 0


# ----------------------------------------------------------------------------------------------
# DOM

class DomCounter(html.parser.HTMLParser):
    """Counts tables with their rows (a <tr> counts for the innermost open table) and images."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.table_rows = []  # rows per table, in document order
        self.open_tables = []  # indices into table_rows
        self.images = []  # (src, data-natural-width or None)

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table":
            self.table_rows.append(0)
            self.open_tables.append(len(self.table_rows) - 1)
        elif tag == "tr" and self.open_tables:
            self.table_rows[self.open_tables[-1]] += 1
        elif tag == "img":
            self.images.append((a.get("src") or "", a.get("data-natural-width")))

    def handle_startendtag(self, tag, attrs):
        self.handle_starttag(tag, attrs)

    def handle_endtag(self, tag):
        if tag == "table" and self.open_tables:
            self.open_tables.pop()


def natural_width(value):
    try:
        return float(value)
    except (TypeError, ValueError):
        return None


def main(argv=None):
    ap = argparse.ArgumentParser(description="Render a report page in headless Chromium and check it.")
    ap.add_argument("index", help="the HTML page (e.g. RUN/report/index.html)")
    ap.add_argument("screenshot", help="where to write the PNG screenshot")
    ap.add_argument("--expect-table-rows", type=int, default=2, metavar="N",
                    help="a table with at least N rows must render (default 2; 0: no table needed)")
    ap.add_argument("--expect-images", type=int, default=0, metavar="K",
                    help="at least K <img> must be present (default 0); every <img> must have loaded")
    ap.add_argument("--virtual-time-budget", type=int, default=5000, metavar="MS",
                    help="virtual time Chromium lets pass before taking its output (default 5000)")
    ap.add_argument("--timeout", type=float, default=120.0, metavar="S",
                    help="wall-clock limit for each Chromium run (default 120)")
    args = ap.parse_args(argv)

    binary = find_chromium()
    if binary is None:
        print("check_html: SKIP: Chromium is not installed (Debian: apt-get install chromium)")
        return SKIP
    if not os.path.isfile(args.index):
        print(f"check_html: FAIL: no such page: {args.index}")
        return 1
    url = pathlib.Path(os.path.abspath(args.index)).as_uri()
    budget = [f"--virtual-time-budget={args.virtual_time_budget}"] if args.virtual_time_budget > 0 else []
    problems = []

    # (a) the screenshot
    shot = os.path.abspath(args.screenshot)
    if os.path.dirname(shot):
        os.makedirs(os.path.dirname(shot), exist_ok=True)
    if os.path.exists(shot):
        os.remove(shot)
    status, _, secs = run_chromium(binary, budget + [f"--window-size={WINDOW}", f"--screenshot={shot}", url],
                                   args.timeout)
    print(f"chromium --screenshot: exit {status if status is not None else 'timeout'}, {secs:.1f} s")
    if status != 0:
        problems.append(f"chromium --screenshot exited {status if status is not None else 'by timeout'}")
    if not os.path.isfile(shot):
        problems.append(f"no screenshot written at {shot}")
    else:
        size = os.path.getsize(shot)
        try:
            w, h, content_rows, single = png_stats(shot)
            print(f"screenshot: {shot}: {w} x {h} px, {size} bytes, {content_rows} of {h} rows hold content")
            if single:
                problems.append("the screenshot is a single colour (blank page)")
        except PngError as err:
            print(f"screenshot: {shot}: {size} bytes")
            problems.append(f"the screenshot does not decode as a PNG: {err}")
        if size <= MIN_PNG_BYTES:
            problems.append(f"the screenshot is only {size} bytes (want > {MIN_PNG_BYTES})")

    # (b) the DOM after the page's scripts ran
    status, out, secs = run_chromium(binary, budget + ["--dump-dom", url], args.timeout)
    print(f"chromium --dump-dom: exit {status if status is not None else 'timeout'}, {secs:.1f} s, "
          f"{len(out)} bytes of DOM")
    if status != 0:
        problems.append(f"chromium --dump-dom exited {status if status is not None else 'by timeout'}")
    dom = DomCounter()
    dom.feed(out.decode("utf-8", errors="replace"))
    dom.close()
    rows = dom.table_rows
    loaded = [s for s, v in dom.images if (natural_width(v) or 0) > 0]
    print(f"tables: {len(rows)} (rows: {', '.join(map(str, rows)) if rows else '-'}); "
          f"images: {len(dom.images)} ({len(loaded)} loaded)")
    if status == 0 and not out.strip():
        problems.append("chromium printed no DOM")
    if args.expect_table_rows > 0 and not any(r >= args.expect_table_rows for r in rows):
        best = max(rows) if rows else 0
        problems.append(f"no table with at least {args.expect_table_rows} rows "
                        f"({len(rows)} tables, the largest with {best} rows)")
    if len(dom.images) < args.expect_images:
        problems.append(f"only {len(dom.images)} <img> elements, expected at least {args.expect_images}")
    no_attr = [s for s, v in dom.images if v is None]
    for src, value in dom.images:
        width = natural_width(value)
        if value is None:
            problems.append(f"<img src=\"{src}\"> has no data-natural-width")
        elif width is None or width <= 0:
            problems.append(f"<img src=\"{src}\"> did not load (data-natural-width=\"{value}\")")
    if no_attr and len(no_attr) == len(dom.images):
        problems.append("no <img> has data-natural-width: the page lacks the loader script "
                        "(see the contract at the top of tests/reports/check_html.py)")

    if problems:
        for p in problems:
            print(f"check_html: FAIL: {p}")
        return 1
    print("check_html: PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
