#!/usr/bin/env python3
"""Check a brakefe HTML report in a real browser (headless Chromium).

    python3 tools/check_report.py REPORT.html [--png OUT.png] [--min-figures N]

1. `chromium --headless --dump-dom` loads the page and prints the DOM as the browser built
   it; every <figure class="plot"> must hold one <svg> whose data-series equals the
   figure's, with at least that many drawn series elements (<polyline> lines, <circle>
   markers), and the number of figures must equal the page's
   <meta name="brakefe-figures"> (and be at least --min-figures).
2. `chromium --headless --screenshot` renders the top of the page to a PNG; the PNG is
   decoded here (zlib + PNG filters, no imaging library) and must not be blank: not one
   uniform colour, at least 1 % non-white pixels, and pixels of the plot palette's first
   colour (the curves are drawn).

Exit code 0 when every check passes, 1 otherwise (each failure printed), 2 when Chromium
is missing. Install it with `apt-get install -y chromium` (Debian).
"""

import argparse
import html.parser
import pathlib
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

BROWSERS = ("chromium", "chromium-browser", "google-chrome")
# The first colour of the plot palette (output/src/plot.rs), RGB.
FIRST_COLOUR = (31, 119, 180)


def browser():
    for b in BROWSERS:
        path = shutil.which(b)
        if path:
            return path
    return None


def chromium(exe, args, timeout=180):
    # A fresh profile per run: no state from other runs, no first-run dialogs.
    with tempfile.TemporaryDirectory() as profile:
        cmd = [exe, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
               "--no-first-run", "--disable-extensions", f"--user-data-dir={profile}"] + args
        return subprocess.run(cmd, capture_output=True, timeout=timeout)


class Dom(html.parser.HTMLParser):
    """Figures, their svg and drawn elements, and the brakefe-figures meta."""

    def __init__(self):
        super().__init__()
        self.figures = []  # dicts: id, series, svgs, svg_series, lines, markers
        self.meta = None
        self.stack = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "meta" and a.get("name") == "brakefe-figures":
            self.meta = int(a.get("content", "-1"))
        if tag == "figure" and "plot" in (a.get("class") or "").split():
            self.figures.append({"id": a.get("id"), "series": int(a.get("data-series", "-1")),
                                 "svgs": 0, "svg_series": None, "lines": 0, "markers": 0})
            self.stack.append("figure")
            return
        if not self.figures or "figure" not in self.stack:
            return
        f = self.figures[-1]
        if tag == "svg":
            f["svgs"] += 1
            f["svg_series"] = int(a.get("data-series", "-1"))
        elif tag == "polyline":
            f["lines"] += 1
        elif tag == "circle":
            f["markers"] += 1

    def handle_endtag(self, tag):
        if tag == "figure" and self.stack:
            self.stack.pop()


def check_dom(dom_text, min_figures):
    d = Dom()
    d.feed(dom_text)
    errors = []
    if d.meta is None:
        errors.append("no <meta name=\"brakefe-figures\">: not a brakefe report")
    elif d.meta != len(d.figures):
        errors.append(f"the page declares {d.meta} figures, the browser's DOM has {len(d.figures)}")
    if len(d.figures) < min_figures:
        errors.append(f"{len(d.figures)} figures, expected at least {min_figures}")
    for f in d.figures:
        if f["svgs"] != 1:
            errors.append(f"figure {f['id']}: {f['svgs']} <svg> elements, expected 1")
        elif f["svg_series"] != f["series"]:
            errors.append(f"figure {f['id']}: svg data-series {f['svg_series']} != figure's {f['series']}")
        # each series draws at least one polyline (line) or circle (marker); the legend
        # adds one more sample per series
        if f["lines"] + f["markers"] < f["series"]:
            errors.append(f"figure {f['id']}: {f['lines']} lines + {f['markers']} markers "
                          f"for {f['series']} series")
    return d, errors


def png_pixels(data):
    """(width, height, rows of RGB tuples) of an 8-bit RGB/RGBA, non-interlaced PNG."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    pos, idat, header = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    w, h, depth, colour, _, _, interlace = header
    if depth != 8 or colour not in (2, 6) or interlace:
        raise ValueError(f"unsupported PNG (depth {depth}, colour type {colour}, interlace {interlace})")
    bpp = 3 if colour == 2 else 4
    raw = zlib.decompress(idat)
    stride = w * bpp
    prev = bytearray(stride)
    rows = []
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pr) & 255
        rows.append([tuple(line[x * bpp:x * bpp + 3]) for x in range(w)])
        prev = line
    return w, h, rows


def check_png(path):
    w, h, rows = png_pixels(pathlib.Path(path).read_bytes())
    pixels = [p for r in rows for p in r]
    distinct = len(set(pixels))
    non_white = sum(1 for p in pixels if p != (255, 255, 255)) / len(pixels)
    curve = sum(1 for p in pixels if all(abs(p[k] - FIRST_COLOUR[k]) <= 12 for k in range(3)))
    errors = []
    if distinct < 2:
        errors.append(f"{path}: the page renders as one uniform colour {pixels[0]}")
    if non_white < 0.01:
        errors.append(f"{path}: only {100 * non_white:.2f} % of the pixels are not white")
    if curve < 50:
        errors.append(f"{path}: {curve} pixels of the first plot colour: no curve drawn")
    return {"size": (w, h), "distinct": distinct, "non_white": non_white, "curve_pixels": curve}, errors


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("report")
    ap.add_argument("--png", help="screenshot file (default: REPORT with .png)")
    ap.add_argument("--min-figures", type=int, default=1)
    ap.add_argument("--window", default="1400,3000", help="screenshot size W,H in pixels")
    args = ap.parse_args()
    exe = browser()
    if exe is None:
        print("check_report: no Chromium found (apt-get install -y chromium)", file=sys.stderr)
        return 2
    report = pathlib.Path(args.report).resolve()
    url = report.as_uri()
    png = pathlib.Path(args.png or report.with_suffix(".png")).resolve()

    r = chromium(exe, ["--dump-dom", url])
    if r.returncode != 0 or not r.stdout:
        print(f"check_report: chromium --dump-dom failed ({r.returncode}): {r.stderr.decode()[-2000:]}")
        return 1
    dom, errors = check_dom(r.stdout.decode("utf-8", "replace"), args.min_figures)
    series = sum(f["series"] for f in dom.figures)

    if png.exists():
        png.unlink()
    r = chromium(exe, [f"--screenshot={png}", f"--window-size={args.window}", url])
    if r.returncode != 0 or not png.exists():
        errors.append(f"chromium --screenshot failed ({r.returncode}): {r.stderr.decode()[-2000:]}")
        stats = None
    else:
        stats, png_errors = check_png(png)
        errors += png_errors
    for e in errors:
        print("FAIL:", e)
    print(f"check_report: {len(dom.figures)} figures with {series} series in the browser's DOM; "
          f"screenshot {png}: {stats}")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
