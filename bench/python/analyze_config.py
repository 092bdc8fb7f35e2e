#!/usr/bin/env python3
"""Independent reference implementation of Analyze-Config (paper Figure 5), N boxes.

Written from /work/shared/DESIGN.md ("The wrapping analysis", paragraph "Analyze-Config
(Figure 5), generalised to N boxes" and its "Sampling" rules), with shapely and scipy, to
cross-check `cordon analyze enumerate` and to measure the speed ratio. It is deliberately
plain: one shapely union and one scipy convex hull per step, no incremental tricks.

Conventions (all lengths in metres, angles in radians unless named *_deg):
- Box i is an L x W rectangle, L along its own x axis. Box 1 is centred at the origin with
  heading 0.
- Orientations of boxes 2..N: theta = j * dtheta for j = 0, 1, ... while theta < pi - 1e-12.
- The configuration-space obstacle of a placed body P for box k at orientation theta is
  P (+) (-B_k(theta)), B_k rotated about its own centre. For convex polygons this is the
  convex hull of all vertex differences p - b.
- Box 2's centre runs along the boundary of box 1's obstacle; box k's centre runs along the
  outer boundary (exterior ring) of the union of the obstacles of boxes 1..k-1 for box k.
- Positions on a closed boundary of length L: n = max(1, floor(L / res)) points at arc
  lengths i * L / n, i = 0..n-1, walking counter-clockwise from the boundary vertex of
  smallest y (ties within 1e-9: smallest x).
- The value of an arrangement is the perimeter of the convex hull of all 4N corners.

Usage:
    python3 analyze_config.py --boxes 1.0x0.5,0.8x0.4,0.6x0.6 --dtheta-deg 15 --res 0.1 [--json]
    python3 analyze_config.py ... --dump-counts counts.csv   # per-boundary lengths/sample counts
"""

import argparse
import json
import math
import sys
import time

import numpy as np
import shapely
from scipy.spatial import ConvexHull
from shapely.geometry import MultiPoint, Polygon
from shapely.geometry.polygon import orient
from shapely.ops import unary_union

# Tolerances fixed by DESIGN.md.
THETA_TOL = 1e-12  # orientations: theta < pi - THETA_TOL
START_TIE_Y = 1e-9  # start vertex: y within this of the minimum counts as a tie
# Tolerances of this implementation (not in DESIGN.md): cleaning up shapely's rings.
DUP_TOL = 1e-12  # consecutive vertices closer than this are merged
COLLINEAR_TOL = 1e-12  # |sin(turn angle)| below this: the vertex is collinear, dropped


def parse_boxes(text):
    """'1.0x0.5,0.8x0.4' -> [(1.0, 0.5), (0.8, 0.4)]."""
    boxes = []
    for item in text.split(","):
        parts = item.strip().lower().split("x")
        if len(parts) != 2:
            raise ValueError(f"--boxes: '{item}' is not LxW")
        length, width = float(parts[0]), float(parts[1])
        if not (length > 0 and width > 0 and math.isfinite(length) and math.isfinite(width)):
            raise ValueError(f"--boxes: '{item}' needs positive finite L and W")
        boxes.append((length, width))
    if len(boxes) < 2:
        raise ValueError("--boxes: need at least 2 boxes")
    return boxes


def orientations(dtheta):
    """theta_j = j * dtheta for j = 0, 1, ... while theta_j < pi (1e-12 rad tolerance)."""
    thetas = []
    j = 0
    while j * dtheta < math.pi - THETA_TOL:
        thetas.append(j * dtheta)
        j += 1
    return thetas


def corners(box, x, y, theta):
    """The 4 corners (counter-clockwise) of box (L, W) centred at (x, y) with heading theta."""
    half_l, half_w = box[0] / 2.0, box[1] / 2.0
    c, s = math.cos(theta), math.sin(theta)
    local = ((-half_l, -half_w), (half_l, -half_w), (half_l, half_w), (-half_l, half_w))
    return np.array([(x + c * u - s * v, y + s * u + c * v) for u, v in local])


def obstacle(placed_corners, moving_box, theta):
    """C-space obstacle P (+) (-B(theta)): hull of pairwise differences p - b (a Polygon)."""
    b = corners(moving_box, 0.0, 0.0, theta)
    diffs = (placed_corners[:, None, :] - b[None, :, :]).reshape(-1, 2)
    return MultiPoint(diffs).convex_hull


def clean_ring(coords):
    """Open CCW ring without duplicate or collinear vertices.

    shapely/GEOS keeps the intersection and junction vertices of a union on its exterior,
    including vertices that are collinear with their neighbours (e.g. where two obstacles
    share a straight edge). Collinear extra vertices do not move the boundary, but they can
    change which vertex is "the lowest" under the 1e-9 tie rule, so they are removed before
    the start vertex is chosen (shapely's simplify(0) does the same for exact collinearity;
    this pass also catches rounding-level collinearity).
    """
    pts = [tuple(p) for p in coords[:-1]]  # drop the closing repeat
    # Merge (near-)duplicates, including last vs first.
    out = []
    for p in pts:
        if not out or math.hypot(p[0] - out[-1][0], p[1] - out[-1][1]) > DUP_TOL:
            out.append(p)
    while len(out) > 1 and math.hypot(out[0][0] - out[-1][0], out[0][1] - out[-1][1]) <= DUP_TOL:
        out.pop()
    # Drop collinear vertices until none is left.
    changed = True
    while changed and len(out) > 3:
        changed = False
        for i in range(len(out)):
            a, b, c = out[i - 1], out[i], out[(i + 1) % len(out)]
            ux, uy = b[0] - a[0], b[1] - a[1]
            vx, vy = c[0] - b[0], c[1] - b[1]
            cross = ux * vy - uy * vx
            dot = ux * vx + uy * vy
            if abs(cross) <= COLLINEAR_TOL * math.hypot(ux, uy) * math.hypot(vx, vy) and dot > 0:
                del out[i]
                changed = True
                break
    return np.array(out)


class Boundary:
    """A closed boundary ring, CCW, starting at its lowest vertex (ties: smallest x)."""

    def __init__(self, polygon):
        ring = clean_ring(np.asarray(orient(polygon, 1.0).exterior.coords))
        ys = ring[:, 1]
        tied = np.nonzero(ys <= ys.min() + START_TIE_Y)[0]
        start = tied[np.argmin(ring[tied, 0])]
        self.vertices = np.roll(ring, -start, axis=0)
        closed = np.vstack([self.vertices, self.vertices[:1]])
        seg = np.hypot(np.diff(closed[:, 0]), np.diff(closed[:, 1]))
        self.closed = closed
        self.cum = np.concatenate([[0.0], np.cumsum(seg)])
        self.length = float(self.cum[-1])

    def sample_count(self, res, count_tie=0.0):
        """n = max(1, floor(L / res)); count_tie > 0 lets L / res within count_tie below an
        integer count as that integer (not in DESIGN.md; see --count-tie)."""
        return max(1, math.floor(self.length / res + count_tie))

    def samples(self, n):
        """The n points at arc lengths i * L / n, i = 0..n-1, from the start vertex, CCW."""
        s = np.arange(n) * self.length / n
        k = np.searchsorted(self.cum, s, side="right") - 1
        k = np.clip(k, 0, len(self.cum) - 2)
        seg_len = self.cum[k + 1] - self.cum[k]
        t = np.where(seg_len > 0, (s - self.cum[k]) / np.where(seg_len > 0, seg_len, 1.0), 0.0)
        a, b = self.closed[k], self.closed[k + 1]
        return a + (b - a) * t[:, None]


def hull_perimeter(points):
    """Perimeter of the convex hull (in 2-D scipy's ConvexHull.area is the perimeter)."""
    return ConvexHull(points).area


def hull_perimeter_shapely(points):
    """The same with shapely/GEOS (agrees with scipy to a few ulps)."""
    return MultiPoint(points).convex_hull.length


def hull_perimeters_batch(point_sets):
    """Perimeters of many hulls at once: shapely's vectorised GEOS calls, array (n, k, 2)."""
    return shapely.length(shapely.convex_hull(shapely.multipoints(point_sets)))


TIE_TOL = 1e-9  # arrangements within this of the minimum are kept as "argmin ties"
MAX_TIES = 1000


class Enumeration:
    def __init__(self, boxes, dtheta_deg, res, hull="scipy", count_tie=0.0, dump=None):
        self.boxes = boxes
        self.res = res
        self.thetas = orientations(math.radians(dtheta_deg))
        self.hull = hull
        self.count_tie = count_tie
        self.arrangements = 0
        self.min_perimeter = math.inf
        self.argmin = None
        self.ties = []  # (perimeter, poses) within TIE_TOL of the running minimum
        self.dump = dump  # optional writer of per-boundary (indices, length, count) rows

    def boundary_for(self, placed, k, theta):
        """Outer boundary of the union of the obstacles of the placed boxes for box k."""
        obstacles = [obstacle(c, self.boxes[k], theta) for (_, c) in placed]
        shape = obstacles[0] if len(obstacles) == 1 else unary_union(obstacles)
        if not isinstance(shape, Polygon):
            raise RuntimeError(f"union of obstacles is not one polygon: {shape.geom_type}")
        return Boundary(shape)

    def run(self):
        box1 = ((0.0, 0.0, 0.0), corners(self.boxes[0], 0.0, 0.0, 0.0))
        self.descend([box1], 1, [])
        self.ties = [t for t in self.ties if t[0] <= self.min_perimeter + TIE_TOL]
        return self

    def sample_count(self, idx, k, boundary):
        """Samples on the boundary of box k (0-based) reached by indices idx = (j2, i2, ..., jk).
        A hook: diagnose_counts.py overrides it to ask "what if this count were one less"."""
        return boundary.sample_count(self.res, self.count_tie)

    def record(self, per, placed, pose):
        """Strict '<': the first arrangement in enumeration order wins exact ties."""
        if per < self.min_perimeter:
            self.min_perimeter = per
            self.argmin = [p for (p, _) in placed] + [pose]
            self.ties = [t for t in self.ties if t[0] <= per + TIE_TOL]
        if per <= self.min_perimeter + TIE_TOL and len(self.ties) < MAX_TIES:
            self.ties.append((per, [p for (p, _) in placed] + [pose]))

    def descend(self, placed, k, idx):
        last = k == len(self.boxes) - 1
        for j, theta in enumerate(self.thetas):
            b = self.boundary_for(placed, k, theta)
            pts = b.samples(self.sample_count(idx + [j], k, b))
            if self.dump is not None:
                self.dump.write(",".join(map(str, idx + [j]))
                                + f",{k + 1},{b.length!r},{len(pts)}\n")
            if not last:
                for i, (x, y) in enumerate(pts.tolist()):
                    pose = (x, y, theta)
                    self.descend(placed + [(pose, corners(self.boxes[k], x, y, theta))],
                                 k + 1, idx + [j, i])
                continue
            # Last box: one convex hull of all 4N corners per sample position.
            fixed = np.vstack([c for (_, c) in placed])
            self.arrangements += len(pts)
            if self.hull == "shapely-batch":
                # All sample positions of this boundary at once: corners by broadcasting.
                local = corners(self.boxes[k], 0.0, 0.0, theta)
                moving = pts[:, None, :] + local[None, :, :]
                sets = np.concatenate(
                    [np.broadcast_to(fixed, (len(pts),) + fixed.shape), moving], axis=1)
                pers = hull_perimeters_batch(sets)
                bound = min(self.min_perimeter, float(pers.min())) + TIE_TOL
                for i in np.nonzero(pers <= bound)[0].tolist():
                    x, y = pts[i].tolist()
                    self.record(float(pers[i]), placed, (x, y, theta))
            else:
                perimeter = hull_perimeter if self.hull == "scipy" else hull_perimeter_shapely
                for x, y in pts.tolist():
                    per = perimeter(np.vstack([fixed, corners(self.boxes[k], x, y, theta)]))
                    if per <= self.min_perimeter + TIE_TOL:
                        self.record(per, placed, (x, y, theta))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--boxes", required=True, help="LxW,LxW,... in metres")
    ap.add_argument("--dtheta-deg", type=float, required=True, help="orientation step, degrees")
    ap.add_argument("--res", type=float, required=True, help="position resolution, metres")
    ap.add_argument("--json", action="store_true", help="print the result as JSON")
    ap.add_argument("--hull", choices=["scipy", "shapely", "shapely-batch"], default="scipy",
                    help="hull perimeter backend: scipy ConvexHull per arrangement (default), "
                         "shapely per arrangement, or shapely vectorised over one boundary")
    ap.add_argument("--count-tie", type=float, default=0.0, metavar="EPS",
                    help="n = max(1, floor(L/res + EPS)); DESIGN.md says EPS = 0 (default); "
                         "cordon since commit c9be6b8 uses 1e-9")
    ap.add_argument("--dump-counts", metavar="CSV",
                    help="write one row per boundary: indices (j2,i2,...,jk), box k, length, samples")
    args = ap.parse_args(argv)
    try:
        boxes = parse_boxes(args.boxes)
        if not (args.dtheta_deg > 0 and math.isfinite(args.dtheta_deg)):
            raise ValueError("--dtheta-deg: must be positive and finite")
        if not (args.res > 0 and math.isfinite(args.res)):
            raise ValueError("--res: must be positive and finite")
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2

    dump = open(args.dump_counts, "w") if args.dump_counts else None
    if dump is not None:
        dump.write("indices...,box,length,samples\n")
    started = time.perf_counter()
    e = Enumeration(boxes, args.dtheta_deg, args.res, args.hull, args.count_tie, dump).run()
    seconds = time.perf_counter() - started
    if dump is not None:
        dump.close()

    result = {
        "boxes": [{"length": l, "width": w} for (l, w) in boxes],
        "dtheta_deg": args.dtheta_deg,
        "res": args.res,
        "orientations": len(e.thetas),
        "arrangements": e.arrangements,
        "min_perimeter": e.min_perimeter,
        "argmin": {"poses": [{"x": x, "y": y, "heading_deg": math.degrees(t)}
                             for (x, y, t) in e.argmin]},
        "seconds": seconds,
        "arrangements_per_second": e.arrangements / seconds if seconds > 0 else None,
        "hull": args.hull,
        "count_tie": args.count_tie,
        "argmin_ties": [{"perimeter": per,
                         "poses": [{"x": x, "y": y, "heading_deg": math.degrees(t)}
                                   for (x, y, t) in poses]}
                        for (per, poses) in e.ties],
    }
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(f"arrangements: {result['arrangements']}")
        print(f"min_perimeter: {result['min_perimeter']!r}")
        print("argmin:")
        for p in result["argmin"]["poses"]:
            print(f"  x={p['x']!r} y={p['y']!r} heading_deg={p['heading_deg']!r}")
        print(f"seconds: {seconds:.3f}")
        print(f"arrangements_per_second: {result['arrangements_per_second']:.1f}")
        print(f"argmin_ties (within {TIE_TOL} of the minimum): {len(e.ties)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
