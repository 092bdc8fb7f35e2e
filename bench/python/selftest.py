#!/usr/bin/env python3
"""Sanity checks of analyze_config.py against the geometry it claims (python3 selftest.py).

- every sampled box-2 / box-3 position touches the boxes already placed and overlaps none;
- boundaries are counter-clockwise, start at their lowest vertex (ties: smallest x), and
  have no collinear vertices;
- the box-2 boundary length is the Minkowski perimeter 2(L1 + W1 + L2 + W2) at every theta;
- the scipy and shapely hull perimeters agree;
- the sample count and orientation rules of DESIGN.md.
"""

import math
import random

import numpy as np
from shapely.geometry import Polygon

import analyze_config as ac

TOUCH_TOL = 1e-9


def box_polygon(box, pose):
    return Polygon(ac.corners(box, *pose))


def check_boundary(b):
    v = b.vertices
    n = len(v)
    area2 = sum(v[i, 0] * v[(i + 1) % n, 1] - v[(i + 1) % n, 0] * v[i, 1] for i in range(n))
    assert area2 > 0, "boundary not counter-clockwise"
    ymin = v[:, 1].min()
    tied = [i for i in range(n) if v[i, 1] <= ymin + ac.START_TIE_Y]
    assert min(tied, key=lambda i: v[i, 0]) == 0, "boundary does not start at its lowest vertex"
    for i in range(n):
        a, p, c = v[i - 1], v[i], v[(i + 1) % n]
        cross = (p[0] - a[0]) * (c[1] - p[1]) - (p[1] - a[1]) * (c[0] - p[0])
        assert abs(cross) > 1e-15, "collinear vertex left on the boundary"


def main():
    rng = random.Random(1)
    assert len(ac.orientations(math.radians(15))) == 12
    assert len(ac.orientations(math.radians(30))) == 6
    assert len(ac.orientations(math.radians(180))) == 1
    assert len(ac.orientations(math.radians(179))) == 2
    pts = np.array([[rng.random(), rng.random()] for _ in range(12)])
    assert abs(ac.hull_perimeter(pts) - ac.hull_perimeter_shapely(pts)) < 1e-12

    for boxes in ([(1.0, 0.5), (0.8, 0.4), (0.6, 0.6)], [(1.2, 0.3), (0.5, 0.5), (0.9, 0.2)]):
        e = ac.Enumeration(boxes, 15, 0.1)
        box1 = ((0.0, 0.0, 0.0), ac.corners(boxes[0], 0.0, 0.0, 0.0))
        p1 = box_polygon(boxes[0], (0.0, 0.0, 0.0))
        expected_l2 = 2 * (sum(boxes[0]) + sum(boxes[1]))
        checked = 0
        for t2 in e.thetas:
            b2 = e.boundary_for([box1], 1, t2)
            check_boundary(b2)
            assert abs(b2.length - expected_l2) < 1e-12, (b2.length, expected_l2)
            assert b2.sample_count(0.1) == max(1, math.floor(b2.length / 0.1))
            samples2 = b2.samples(b2.sample_count(0.1)).tolist()
            for x2, y2 in rng.sample(samples2, 5):
                p2 = box_polygon(boxes[1], (x2, y2, t2))
                assert p1.distance(p2) < TOUCH_TOL and p1.intersection(p2).area < 1e-12
                placed = [box1, ((x2, y2, t2), ac.corners(boxes[1], x2, y2, t2))]
                for t3 in rng.sample(e.thetas, 3):
                    b3 = e.boundary_for(placed, 2, t3)
                    check_boundary(b3)
                    n3 = b3.sample_count(0.1)
                    for x3, y3 in b3.samples(n3).tolist():
                        p3 = box_polygon(boxes[2], (x3, y3, t3))
                        d = min(p1.distance(p3), p2.distance(p3))
                        over = p1.intersection(p3).area + p2.intersection(p3).area
                        assert d < TOUCH_TOL and over < 1e-12, (d, over)
                        checked += 1
        print(f"boxes {boxes}: {checked} box-3 positions touch without overlap; boundaries ok")
    print("selftest: ok")


if __name__ == "__main__":
    main()
