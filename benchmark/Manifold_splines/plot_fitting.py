#!/usr/bin/env python3
"""Plot the error-vs-control-points curves written by `bench_fitting --json FILE`.

Usage: python3 benchmark/Manifold_splines/plot_fitting.py IN.json OUT.png

Python 3 standard library only: the PNG (RGB, 8 bit) is rasterised here and written with zlib and
struct. x: spline control points (linear); y: error relative to the bounding-box diagonal (log).
Per model one colour: RMS error as a solid line with filled circles, max error as a dashed, lighter
line with hollow squares; the adaptive run as a filled (RMS) and a hollow (max) diamond. Points with
"failed" are left out and counted in the legend. Text uses a 5x7 bitmap font (upper case).
"""
import json
import math
import os
import struct
import sys
import zlib

# ---------------------------------------------------------------------------------------------
# 5x7 bitmap font: 7 rows of 5 bits per glyph; lower case is drawn as upper case
_FONT_SRC = {
    "0": "01110 10001 10011 10101 11001 10001 01110", "1": "00100 01100 00100 00100 00100 00100 01110",
    "2": "01110 10001 00001 00010 00100 01000 11111", "3": "11111 00010 00100 00010 00001 10001 01110",
    "4": "00010 00110 01010 10010 11111 00010 00010", "5": "11111 10000 11110 00001 00001 10001 01110",
    "6": "00110 01000 10000 11110 10001 10001 01110", "7": "11111 00001 00010 00100 01000 01000 01000",
    "8": "01110 10001 10001 01110 10001 10001 01110", "9": "01110 10001 10001 01111 00001 00010 01100",
    "A": "01110 10001 10001 11111 10001 10001 10001", "B": "11110 10001 10001 11110 10001 10001 11110",
    "C": "01110 10001 10000 10000 10000 10001 01110", "D": "11100 10010 10001 10001 10001 10010 11100",
    "E": "11111 10000 10000 11110 10000 10000 11111", "F": "11111 10000 10000 11110 10000 10000 10000",
    "G": "01110 10001 10000 10111 10001 10001 01111", "H": "10001 10001 10001 11111 10001 10001 10001",
    "I": "01110 00100 00100 00100 00100 00100 01110", "J": "00111 00010 00010 00010 00010 10010 01100",
    "K": "10001 10010 10100 11000 10100 10010 10001", "L": "10000 10000 10000 10000 10000 10000 11111",
    "M": "10001 11011 10101 10101 10001 10001 10001", "N": "10001 10001 11001 10101 10011 10001 10001",
    "O": "01110 10001 10001 10001 10001 10001 01110", "P": "11110 10001 10001 11110 10000 10000 10000",
    "Q": "01110 10001 10001 10001 10101 10010 01101", "R": "11110 10001 10001 11110 10100 10010 10001",
    "S": "01111 10000 10000 01110 00001 00001 11110", "T": "11111 00100 00100 00100 00100 00100 00100",
    "U": "10001 10001 10001 10001 10001 10001 01110", "V": "10001 10001 10001 10001 10001 01010 00100",
    "W": "10001 10001 10001 10101 10101 10101 01010", "X": "10001 10001 01010 00100 01010 10001 10001",
    "Y": "10001 10001 10001 01010 00100 00100 00100", "Z": "11111 00001 00010 00100 01000 10000 11111",
    ".": "00000 00000 00000 00000 00000 01100 01100", "-": "00000 00000 00000 11111 00000 00000 00000",
    "_": "00000 00000 00000 00000 00000 00000 11111", "/": "00000 00001 00010 00100 01000 10000 00000",
    ":": "00000 01100 01100 00000 01100 01100 00000", ",": "00000 00000 00000 00000 01100 00100 01000",
    "(": "00010 00100 01000 01000 01000 00100 00010", ")": "01000 00100 00010 00010 00010 00100 01000",
    "+": "00000 00100 00100 11111 00100 00100 00000", "=": "00000 00000 11111 00000 11111 00000 00000",
    "%": "11000 11001 00010 00100 01000 10011 00011", "?": "01110 10001 00001 00010 00100 00000 00100",
    " ": "00000 00000 00000 00000 00000 00000 00000",
}
FONT = {c: [int(r, 2) for r in s.split()] for c, s in _FONT_SRC.items()}

WHITE = (255, 255, 255)
BLACK = (0, 0, 0)
GRID = (225, 225, 225)
GRID_MINOR = (242, 242, 242)
PALETTE = [(31, 119, 180), (214, 39, 40), (44, 160, 44), (148, 103, 189), (255, 127, 14),
           (23, 190, 207), (140, 86, 75), (227, 119, 194), (127, 127, 127), (188, 189, 34)]


def lighter(c, t=0.45):
    return tuple(int(round(v + (255 - v) * t)) for v in c)


class Canvas:
    def __init__(self, w, h, bg=WHITE):
        self.w, self.h = w, h
        self.px = bytearray(bytes(bg) * (w * h))

    def set(self, x, y, c):
        if 0 <= x < self.w and 0 <= y < self.h:
            i = 3 * (y * self.w + x)
            self.px[i:i + 3] = bytes(c)

    def rect(self, x0, y0, x1, y1, c):
        for y in range(max(0, y0), min(self.h, y1 + 1)):
            for x in range(max(0, x0), min(self.w, x1 + 1)):
                self.set(x, y, c)

    def hline(self, x0, x1, y, c):
        self.rect(min(x0, x1), y, max(x0, x1), y, c)

    def vline(self, x, y0, y1, c):
        self.rect(x, min(y0, y1), x, max(y0, y1), c)

    def disk(self, cx, cy, r, c):
        ri = int(math.ceil(r))
        for dy in range(-ri, ri + 1):
            for dx in range(-ri, ri + 1):
                if dx * dx + dy * dy <= r * r + 0.25:
                    self.set(int(round(cx)) + dx, int(round(cy)) + dy, c)

    def line(self, x0, y0, x1, y1, c, width=2.0, dash=None, phase=0.0):
        """Thick line stamped every half pixel; dash = (on, off) in pixels; returns the new phase."""
        length = math.hypot(x1 - x0, y1 - y0)
        steps = max(1, int(length * 2))
        r = width / 2.0
        for k in range(steps + 1):
            t = k / steps
            s = phase + t * length
            if dash and (s % (dash[0] + dash[1])) >= dash[0]:
                continue
            self.disk(x0 + t * (x1 - x0), y0 + t * (y1 - y0), r, c)
        return phase + length

    def marker(self, kind, x, y, c, size=4):
        x, y = int(round(x)), int(round(y))
        if kind == "circle":
            self.disk(x, y, size, c)
        elif kind == "square":  # hollow
            for d in (0, 1):
                s = size - d
                self.hline(x - s, x + s, y - s, c)
                self.hline(x - s, x + s, y + s, c)
                self.vline(x - s, y - s, y + s, c)
                self.vline(x + s, y - s, y + s, c)
            self.rect(x - size + 2, y - size + 2, x + size - 2, y + size - 2, WHITE)
        elif kind in ("diamond", "hollow_diamond"):
            s = size + 2
            for dy in range(-s, s + 1):
                for dx in range(-s, s + 1):
                    d = abs(dx) + abs(dy)
                    if d <= s and (kind == "diamond" or d >= s - 1):
                        self.set(x + dx, y + dy, c)
            if kind == "hollow_diamond":
                for dy in range(-s + 2, s - 1):
                    for dx in range(-s + 2, s - 1):
                        if abs(dx) + abs(dy) <= s - 2:
                            self.set(x + dx, y + dy, WHITE)

    def text(self, x, y, s, c=BLACK, scale=2, anchor="left"):
        """Draws `s` with its top at y; anchor left, center or right of x."""
        adv = 6 * scale
        width = len(s) * adv - scale
        if anchor == "center":
            x -= width // 2
        elif anchor == "right":
            x -= width
        for ch in s:
            g = FONT.get(ch.upper(), FONT["?"])
            for row, bits in enumerate(g):
                for col in range(5):
                    if bits & (1 << (4 - col)):
                        self.rect(x + col * scale, y + row * scale, x + col * scale + scale - 1,
                                  y + row * scale + scale - 1, c)
            x += adv
        return width

    def png(self, path):
        raw = bytearray()
        stride = 3 * self.w
        for y in range(self.h):
            raw.append(0)  # filter: none
            raw += self.px[y * stride:(y + 1) * stride]

        def chunk(tag, data):
            return (struct.pack(">I", len(data)) + tag + data +
                    struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF))

        with open(path, "wb") as f:
            f.write(b"\x89PNG\r\n\x1a\n")
            f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", self.w, self.h, 8, 2, 0, 0, 0)))
            f.write(chunk(b"IDAT", zlib.compress(bytes(raw), 9)))
            f.write(chunk(b"IEND", b""))


# ---------------------------------------------------------------------------------------------
def nice_step(span, target=6):
    raw = span / max(1, target)
    mag = 10 ** math.floor(math.log10(raw))
    for m in (1, 2, 2.5, 5, 10):
        if m * mag >= raw:
            return m * mag
    return 10 * mag


def fmt_int(v):
    if abs(v - round(v)) < 1e-9:
        return str(int(round(v)))
    return ("%.1f" % v).rstrip("0").rstrip(".")


def short_names(names):
    out = {}
    for n in names:
        b = os.path.splitext(os.path.basename(n))[0]
        out[n] = b
    if len(set(out.values())) != len(out):  # ambiguous: keep the full names
        out = {n: n for n in names}
    return out


def finite_positive(v):
    return isinstance(v, (int, float)) and math.isfinite(v) and v > 0


def load(path):
    with open(path) as f:
        data = json.load(f)
    if data.get("benchmark") not in (None, "fitting"):
        print("warning: benchmark is %r, not 'fitting'" % data.get("benchmark"), file=sys.stderr)
    models = data.get("models") or {}
    series = []
    for name in models:
        m = models[name]
        curve, failed = [], 0
        for e in m.get("curve") or []:
            if "failed" in e:
                failed += 1
                continue
            x = e.get("control_points")
            if not isinstance(x, (int, float)):
                failed += 1
                continue
            curve.append((x, e.get("rms_error"), e.get("max_error")))
        curve.sort(key=lambda t: t[0])
        adaptive = None
        a = m.get("adaptive")
        if isinstance(a, dict):
            if "failed" in a or not isinstance(a.get("control_points"), (int, float)):
                failed += 1
            else:
                adaptive = (a["control_points"], a.get("rms_error"), a.get("max_error"))
        series.append({"name": name, "curve": curve, "adaptive": adaptive, "failed": failed})
    return series


def plot(series, out_path):
    W, H = 1100, 640
    L, T, R, B = 110, 76, 760, 566  # plot area (pixels)
    cv = Canvas(W, H)
    cv.text((L + R) // 2, 12, "FITTING: ERROR VS SPLINE CONTROL POINTS", scale=2, anchor="center")

    xs, ys = [], []
    for s in series:
        pts = list(s["curve"]) + ([s["adaptive"]] if s["adaptive"] else [])
        for x, rms, mx in pts:
            xs.append(x)
            ys += [v for v in (rms, mx) if finite_positive(v)]
    if not xs or not ys:
        cv.rect(L, T, R, B, WHITE)
        cv.text((L + R) // 2, (T + B) // 2, "NO DATA", anchor="center")
        cv.png(out_path)
        return

    # x: linear with nice ticks; y: log with decades
    x0, x1 = min(xs), max(xs)
    if x1 == x0:
        x0, x1 = x0 - max(1, abs(x0) * 0.1), x1 + max(1, abs(x1) * 0.1)
    pad = 0.05 * (x1 - x0)
    x0, x1 = x0 - pad, x1 + pad
    step = nice_step(x1 - x0)
    x0 = math.floor(x0 / step) * step
    x1 = math.ceil(x1 / step) * step
    if min(xs) >= 0 and x0 < 0:
        x0 = 0.0
    d0 = math.floor(math.log10(min(ys)) - 0.02)  # keep points off the frame
    d1 = math.ceil(math.log10(max(ys)) + 0.02)
    if d1 == d0:
        d1 = d0 + 1

    def px(x):
        return L + (x - x0) / (x1 - x0) * (R - L)

    def py(y):
        return B - (math.log10(y) - d0) / (d1 - d0) * (B - T)

    # grid and ticks
    for d in range(d0, d1):
        for m in range(2, 10):
            cv.hline(L, R, int(round(py(m * 10.0 ** d))), GRID_MINOR)
    every = 1 if d1 - d0 <= 8 else 2
    for d in range(d0, d1 + 1):
        y = int(round(py(10.0 ** d)))
        cv.hline(L, R, y, GRID)
        cv.hline(L - 6, L, y, BLACK)
        if (d - d0) % every == 0:
            lab = "1" if d == 0 else ("10" if d == 1 else "1E%d" % d)
            cv.text(L - 10, y - 7, lab, anchor="right")
    xt = x0
    while xt <= x1 + 1e-9 * step:
        x = int(round(px(xt)))
        cv.vline(x, T, B, GRID)
        cv.vline(x, B, B + 6, BLACK)
        cv.text(x, B + 12, fmt_int(xt), anchor="center")
        xt += step
    cv.rect(L, T, R, T + 1, BLACK)
    cv.rect(L, B - 1, R, B, BLACK)
    cv.rect(L, T, L + 1, B, BLACK)
    cv.rect(R - 1, T, R, B, BLACK)
    cv.text((L + R) // 2, B + 36, "SPLINE CONTROL POINTS", anchor="center")
    cv.text(L - 100, T - 24, "ERROR / BBOX DIAGONAL (LOG)", scale=2)

    # data: max (dashed, lighter) first, then RMS on top
    for i, s in enumerate(series):
        col = PALETTE[i % len(PALETTE)]
        for which, style in ((2, "max"), (1, "rms")):
            pts = [(px(p[0]), py(p[which])) for p in s["curve"] if finite_positive(p[which])]
            c = lighter(col) if style == "max" else col
            phase = 0.0
            for (ax, ay), (bx, by) in zip(pts, pts[1:]):
                if style == "max":
                    phase = cv.line(ax, ay, bx, by, c, width=2.0, dash=(8, 6), phase=phase)
                else:
                    cv.line(ax, ay, bx, by, c, width=2.5)
            for x, y in pts:
                cv.marker("square" if style == "max" else "circle", x, y, c)
        a = s["adaptive"]
        if a:
            if finite_positive(a[2]):
                cv.marker("hollow_diamond", px(a[0]), py(a[2]), col, size=5)
            if finite_positive(a[1]):
                cv.marker("diamond", px(a[0]), py(a[1]), col, size=5)

    # legend, right of the plot
    names = short_names([s["name"] for s in series])
    lx, ly = R + 25, T
    cv.text(lx, ly, "MODELS", scale=2)
    ly += 26
    for i, s in enumerate(series):
        col = PALETTE[i % len(PALETTE)]
        cv.line(lx, ly + 7, lx + 34, ly + 7, col, width=2.5)
        cv.marker("circle", lx + 17, ly + 7, col)
        label = names[s["name"]][:24]
        cv.text(lx + 44, ly, label, scale=2)
        ly += 20
        n_ok = len(s["curve"]) + (1 if s["adaptive"] else 0)
        note = "%d POINT%s" % (n_ok, "" if n_ok == 1 else "S") + (", %d FAILED" % s["failed"] if s["failed"] else "")
        cv.text(lx + 44, ly, note, c=(90, 90, 90), scale=1)
        ly += 18
    ly += 14
    grey = (60, 60, 60)
    cv.line(lx, ly + 7, lx + 34, ly + 7, grey, width=2.5)
    cv.marker("circle", lx + 17, ly + 7, grey)
    cv.text(lx + 44, ly, "RMS ERROR", scale=2)
    ly += 24
    cv.line(lx, ly + 7, lx + 34, ly + 7, lighter(grey), width=2.0, dash=(8, 6))
    cv.marker("square", lx + 17, ly + 7, lighter(grey))
    cv.text(lx + 44, ly, "MAX ERROR", scale=2)
    ly += 24
    cv.marker("diamond", lx + 9, ly + 7, grey, size=5)
    cv.marker("hollow_diamond", lx + 27, ly + 7, grey, size=5)
    cv.text(lx + 44, ly, "ADAPTIVE RUN", scale=2)
    ly += 18
    cv.text(lx + 44, ly, "FILLED RMS, HOLLOW MAX", c=(90, 90, 90), scale=1)
    cv.png(out_path)


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 1
    series = load(argv[1])
    plot(series, argv[2])
    print("%s: %d models -> %s" % (argv[1], len(series), argv[2]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
