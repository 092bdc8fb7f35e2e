#!/usr/bin/env python3
"""Compare one `cordon analyze enumerate --json` result with one analyze_config.py --json result.

    python3 compare.py CORDON.json PYTHON.json [--label TEXT]

Prints one line: arrangement counts, minimum perimeters and their difference, and how the
argmin poses relate:
  same      - identical poses (every coordinate within 1e-9 m / 1e-9 deg);
  tie       - different poses, but cordon's argmin is one of the Python arrangements within
              1e-9 of the minimum (both picked a minimiser; tie broken differently);
  differ    - cordon's argmin is not among Python's near-minimal arrangements; the perimeter
              of cordon's argmin poses, re-evaluated here, is printed.
Exit status 0 when counts agree exactly, |min difference| <= 1e-9 and the argmin is same/tie;
1 otherwise.
"""

import argparse
import json
import math
import sys

import numpy as np

import analyze_config as ac

TOL = 1e-9


def poses_equal(a, b):
    return len(a) == len(b) and all(
        abs(p["x"] - q["x"]) <= TOL and abs(p["y"] - q["y"]) <= TOL
        and abs(p["heading_deg"] - q["heading_deg"]) <= TOL for p, q in zip(a, b))


def perimeter_of(boxes, poses):
    pts = np.vstack([ac.corners(b, p["x"], p["y"], math.radians(p["heading_deg"]))
                     for b, p in zip(boxes, poses)])
    return ac.hull_perimeter(pts)


def fmt_poses(poses):
    return " ".join(f"({p['x']:.6f},{p['y']:.6f},{p['heading_deg']:.2f})" for p in poses[1:])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("cordon")
    ap.add_argument("python")
    ap.add_argument("--label", default="")
    args = ap.parse_args()
    with open(args.cordon) as f:
        c = json.load(f)
    with open(args.python) as f:
        p = json.load(f)
    boxes = [(b["length"], b["width"]) for b in p["boxes"]]
    cp, pp = c["argmin"]["poses"], p["argmin"]["poses"]
    if poses_equal(cp, pp):
        argmin = "same"
    elif any(poses_equal(cp, t["poses"]) for t in p.get("argmin_ties", [])):
        argmin = "tie"
    else:
        argmin = f"differ (cordon's argmin re-evaluated: {perimeter_of(boxes, cp)!r})"
    counts_ok = c["arrangements"] == p["arrangements"]
    dmin = c["min_perimeter"] - p["min_perimeter"]
    ok = counts_ok and abs(dmin) <= TOL and argmin in ("same", "tie")
    print(f"{args.label:<34} count cordon={c['arrangements']:<9} python={p['arrangements']:<9} "
          f"{'EQUAL' if counts_ok else 'DIFF(%+d)' % (c['arrangements'] - p['arrangements'])}"
          f" | min cordon={c['min_perimeter']!r} python={p['min_perimeter']!r} d={dmin:+.1e}"
          f" | argmin {argmin}")
    if argmin != "same":
        print(f"{'':<34}   cordon argmin {fmt_poses(cp)}")
        print(f"{'':<34}   python argmin {fmt_poses(pp)}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
