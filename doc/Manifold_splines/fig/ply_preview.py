#!/usr/bin/env python3
"""Draws outputs of the manifold_splines tool as SVG, for the figures of the manual.

The `fit` (conformal atlas) and `one-form` commands write PLY files but no SVG preview; this script
draws those files with the projection, painter's algorithm and flat shading of the tool's own
preview (`tools/Svg_preview.h`, used by `polycube` and `fit --atlas polycube`): the same view
direction, light and layout (two square panels side by side). It draws only what the files hold
(positions, the per-vertex `error` and `hole_patch` of surface.ply, the per-corner texture coordinates
of one_form.ply); the numbers in the captions come from the runs' JSON reports. Python 3 standard
library only.

The manual's figures, from the repository root (M=build/cgal_data/data/meshes, F=doc/Manifold_splines/fig):

  build/bin/manifold_splines demo --output /tmp/fig_demo --json /tmp/fig_demo.json
  build/bin/manifold_splines fit $M/eight.off --output /tmp/fig_eight --json /tmp/fig_eight.json
  build/bin/manifold_splines one-form $M/knot1.off --output /tmp/fig_of_knot1 --json /tmp/fig_of_knot1.json
  build/bin/manifold_splines one-form $M/eight.off --output /tmp/fig_of_eight --json /tmp/fig_of_eight.json
  python3 $F/ply_preview.py fit-error $M/knot1.off /tmp/fig_demo/surface.ply 5e-3 $F/fit_demo_knot1_error.svg \
      --left-title "input: knot1.off" --right-title "demo / fit: error 0 (blue) to 5e-3 (red)"
  python3 $F/ply_preview.py fit $M/eight.off /tmp/fig_eight/surface.ply $F/fit_eight_hole_patches.svg \
      --left-title "input: eight.off" --right-title "fit: spline (blue), hole patches (orange)"
  python3 $F/ply_preview.py one-form /tmp/fig_of_knot1/one_form.ply /tmp/fig_of_knot1/zeros.ply \
      /tmp/fig_of_eight/one_form.ply /tmp/fig_of_eight/zeros.ply $F/one_form_knot1_eight.svg --cells 32 \
      --left-title "knot1.off (genus 1): no zero" --right-title "eight.off (genus 2): a simple zero (red)"

Usage:

  ply_preview.py fit INPUT.off DIR/surface.ply OUT.svg [--left-title T] [--right-title T]
      the input (grey) beside the tessellation of the fitted surface: blue where the spline is
      used, orange where a hole patch is (per-vertex int `hole_patch` >= 0), as the preview of
      `fit --atlas polycube` colours its corner disks
  ply_preview.py fit-error INPUT.off DIR/surface.ply TOLERANCE OUT.svg [...]
      the same, the surface coloured by its per-vertex `error` (largest of a triangle's corners)
      from blue (0) to red (>= TOLERANCE)
  ply_preview.py one-form DIR_A/one_form.ply DIR_A/zeros.ply DIR_B/one_form.ply DIR_B/zeros.ply OUT.svg
                 [--cells N] [--left-title T] [--right-title T]
      two meshes side by side with the checkerboard of their per-corner texture coordinates
      (u, v) = (Re, Im) of the integral of the 1-form (face property `texcoord`), N squares
      (default 24) across the larger extent of (u, v); every face is cut along the lines of the
      checkerboard in its (linear) texture coordinates; in red the faces around the vertex nearest
      to the representative point of each zero cluster of zeros.ply
"""
import math
import struct
import sys

TYPES = {
    "char": "b", "int8": "b", "uchar": "B", "uint8": "B", "short": "h", "int16": "h",
    "ushort": "H", "uint16": "H", "int": "i", "int32": "i", "uint": "I", "uint32": "I",
    "float": "f", "float32": "f", "double": "d", "float64": "d",
}


def read_ply(path):
    """binary_little_endian or ascii PLY: {element: [dict per item]}"""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header") + len(b"end_header")
    while data[end:end + 1] in (b"\r", b"\n"):
        end += 1
        if data[end - 1:end] == b"\n":
            break
    header = data[:end].decode("ascii").split("\n")
    fmt, elements = None, []
    for line in header:
        w = line.split()
        if not w:
            continue
        if w[0] == "format":
            fmt = w[1]
        elif w[0] == "element":
            elements.append((w[1], int(w[2]), []))
        elif w[0] == "property":
            if w[1] == "list":
                elements[-1][2].append((w[4], "list", w[2], w[3]))
            else:
                elements[-1][2].append((w[2], "scalar", w[1], None))
    if fmt == "ascii":
        tokens, cursor = data[end:].split(), [0]

        def values(n, t):
            cursor[0] += n
            return [float(x) for x in tokens[cursor[0] - n:cursor[0]]]
    elif fmt == "binary_little_endian":
        cursor = [end]

        def values(n, t):
            c = TYPES[t]
            v = struct.unpack_from("<%d%s" % (n, c), data, cursor[0])
            cursor[0] += n * struct.calcsize(c)
            return list(v)
    else:
        raise ValueError(path + ": unsupported PLY format " + str(fmt))
    # one element loop for both encodings; a list is its count, then its values
    out = {}
    for name, count, props in elements:
        items = []
        for _ in range(count):
            item = {}
            for pname, kind, t, t2 in props:
                if kind == "list":
                    item[pname] = values(int(values(1, t)[0]), t2)
                else:
                    item[pname] = values(1, t)[0]
            items.append(item)
        out[name] = items
    return out


def read_off(path):
    words = []
    with open(path) as f:
        for line in f:
            line = line.split("#")[0]
            words.extend(line.split())
    if not words[0].upper().endswith("OFF"):
        raise ValueError(path + ": not an OFF file")
    nv, nf = int(words[1]), int(words[2])
    pos = 4
    points = []
    for _ in range(nv):
        points.append([float(words[pos]), float(words[pos + 1]), float(words[pos + 2])])
        pos += 3
    polygons = []
    for _ in range(nf):
        n = int(words[pos])
        polygons.append([int(x) for x in words[pos + 1:pos + 1 + n]])
        pos += 1 + n
        # colours or other trailing values on the line are not supported by this reader
    return points, polygons


# --- the drawing of tools/Svg_preview.h -------------------------------------------------------------
def sub(a, b): return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
def dot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
def cross(a, b): return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
def unit(a):
    l = math.sqrt(dot(a, a))
    return [a[0] / l, a[1] / l, a[2] / l]


def draw(out, points, polygons, colours, title, x0, size):
    eye = unit([1.0, -1.3, 0.9])
    right = unit(cross([0, 0, 1], eye))
    up = cross(eye, right)
    us = [dot(p, right) for p in points]
    vs = [dot(p, up) for p in points]
    lo, hi = [min(us), min(vs)], [max(us), max(vs)]
    scale = 0.9 * size / max(hi[0] - lo[0], hi[1] - lo[1], 1e-300)
    sx = lambda i: x0 + 0.5 * size + scale * (us[i] - 0.5 * (lo[0] + hi[0]))
    sy = lambda i: 0.55 * size - scale * (vs[i] - 0.5 * (lo[1] + hi[1]))
    order = []
    for i, P in enumerate(polygons):
        n = cross(sub(points[P[1]], points[P[0]]), sub(points[P[2]], points[P[0]]))
        if dot(n, eye) <= 0:
            continue  # back face
        depth = sum(dot(points[v], eye) for v in P) / len(P)
        order.append((depth, i))
    order.sort()
    light = unit([0.4, -0.6, 1.0])
    for depth, i in order:
        P = polygons[i]
        n = unit(cross(sub(points[P[1]], points[P[0]]), sub(points[P[2]], points[P[0]])))
        shade = 0.35 + 0.65 * abs(dot(n, light))
        c = colours[i]
        colour = "#%02x%02x%02x" % (int(255 * shade * c[0]), int(255 * shade * c[1]), int(255 * shade * c[2]))
        d = "".join("%s%.1f %.1f" % ("M" if k == 0 else "L", sx(v), sy(v)) for k, v in enumerate(P))
        out.write('<path fill="%s" stroke="%s" d="%sZ"/>\n' % (colour, colour, d))
    out.write('<text x="%g" y="%g" text-anchor="middle" font-family="sans-serif" font-size="%g">%s</text>\n'
              % (x0 + 0.5 * size, 0.97 * size, 0.045 * size, title))


def write_side_by_side(path, a, b, size=400):
    with open(path, "w") as out:
        out.write('<svg xmlns="http://www.w3.org/2000/svg" width="%g" height="%g">\n' % (2 * size, size))
        out.write('<rect width="100%" height="100%" fill="white"/>\n<g stroke-width="0.3">\n')
        draw(out, *a, 0, size)
        draw(out, *b, size, size)
        out.write("</g>\n</svg>\n")


# --- the figures -------------------------------------------------------------------------------------
GREY, BLUE, ORANGE, RED = [0.8, 0.8, 0.8], [0.45, 0.65, 1.0], [1.0, 0.62, 0.2], [0.9, 0.1, 0.1]


def cut(polygon, g):
    """the parts of a convex polygon (points in barycentric coordinates) where g <= 0 and g >= 0"""
    neg, pos = [], []
    for i, p in enumerate(polygon):
        q = polygon[(i + 1) % len(polygon)]
        gp, gq = g(p), g(q)
        (neg if gp <= 0 else pos).append(p)
        if (gp < 0 < gq) or (gq < 0 < gp):
            s = gp / (gp - gq)
            x = tuple(p[k] + s * (q[k] - p[k]) for k in range(3))
            neg.append(x)
            pos.append(x)
    return [piece for piece in (neg, pos) if len(piece) >= 3]


def options(argv, names):
    values, rest, i = {}, [], 0
    while i < len(argv):
        if argv[i] in names:
            values[argv[i]] = argv[i + 1]
            i += 2
        else:
            rest.append(argv[i])
            i += 1
    return values, rest


def surface(path):
    ply = read_ply(path)
    points = [[v["x"], v["y"], v["z"]] for v in ply["vertex"]]
    return ply, points, [f["vertex_indices"] for f in ply["face"]]


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    mode = argv[1]
    opts, args = options(argv[2:], {"--left-title", "--right-title", "--cells"})
    if mode in ("fit", "fit-error"):
        inp, ply_path, out_path = args[0], args[1], args[-1]
        ip, ipoly = read_off(inp)
        ply, sp, spoly = surface(ply_path)
        if mode == "fit":
            region = [v["hole_patch"] for v in ply["vertex"]]
            colours = [ORANGE if any(region[v] >= 0 for v in P) else BLUE for P in spoly]
        else:
            tol = float(args[2])
            err = [v["error"] for v in ply["vertex"]]
            colours = []
            for P in spoly:
                t = min(1.0, max(err[v] for v in P) / tol)
                colours.append([BLUE[0] + t * (RED[0] - BLUE[0]), BLUE[1] + t * (RED[1] - BLUE[1]),
                                BLUE[2] + t * (RED[2] - BLUE[2])])
        write_side_by_side(out_path, (ip, ipoly, [GREY] * len(ipoly), opts.get("--left-title", "input")),
                           (sp, spoly, colours, opts.get("--right-title", "fitted surface")))
    elif mode == "one-form":
        cells = int(opts.get("--cells", "24"))
        panels = []
        for form_path, zeros_path, title in ((args[0], args[1], opts.get("--left-title", "")),
                                             (args[2], args[3], opts.get("--right-title", ""))):
            ply, points, polys = surface(form_path)
            zeros = [[z["x"], z["y"], z["z"]] for z in read_ply(zeros_path).get("vertex", [])]
            # faces around a zero: the faces incident to the vertex nearest to each cluster's representative
            near = set()
            for z in zeros:
                near.add(min(range(len(points)), key=lambda i: math.dist(points[i], z)))
            tcs = [f["texcoord"] for f in ply["face"]]
            us = [t[k] for t in tcs for k in (0, 2, 4)]
            vs = [t[k] for t in tcs for k in (1, 3, 5)]
            cell = max(max(us) - min(us), max(vs) - min(vs)) / cells
            pts, subpolys, colours = [], [], []
            for P, t in zip(polys, tcs):
                zero_face = any(v in near for v in P)
                P3 = [points[v] for v in P]
                T = [(t[0], t[1]), (t[2], t[3]), (t[4], t[5])]
                # pieces of the face, in barycentric coordinates, cut along the lines of the checkerboard
                pieces = [[(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]]
                if not zero_face:
                    for axis in (0, 1):
                        f = lambda q, axis=axis: sum(q[k] * T[k][axis] for k in range(3)) / cell
                        values = [T[k][axis] / cell for k in range(3)]
                        for line in range(math.floor(min(values)) + 1, math.ceil(max(values))):
                            split = []
                            for piece in pieces:
                                split.extend(cut(piece, lambda q: f(q) - line))
                            pieces = split
                for piece in pieces:
                    c = [sum(q[k] for q in piece) / len(piece) for k in range(3)]
                    u = sum(c[k] * T[k][0] for k in range(3))
                    v = sum(c[k] * T[k][1] for k in range(3))
                    corners = [[q[0] * P3[0][k] + q[1] * P3[1][k] + q[2] * P3[2][k] for k in range(3)] for q in piece]
                    # start at the corner whose two successors span the largest triangle, so that the
                    # normal the drawing takes from the first three corners is well defined
                    m = len(corners)
                    best = max(range(m), key=lambda i: dot(*(2 * [cross(sub(corners[(i + 1) % m], corners[i]),
                                                                         sub(corners[(i + 2) % m], corners[i]))])))
                    subpolys.append(list(range(len(pts), len(pts) + m)))
                    pts.extend(corners[best:] + corners[:best])
                    if zero_face:
                        colours.append(RED)
                    else:
                        colours.append(BLUE if (math.floor(u / cell) + math.floor(v / cell)) % 2 else [0.97, 0.97, 0.97])
            panels.append((pts, subpolys, colours, title))
        write_side_by_side(args[4], panels[0], panels[1])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main(sys.argv)
