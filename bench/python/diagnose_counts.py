#!/usr/bin/env python3
"""Why do two implementations of the DESIGN.md sampling rule count differently?

The rule n = max(1, floor(L / res)) is discontinuous exactly where L / res is an integer, and
that is common: the perimeter of a Minkowski sum of convex shapes is the sum of their
perimeters, so box 2's boundary has length 2(L1 + W1 + L2 + W2) at EVERY orientation, and
with round box sizes and a round res, L / res is an integer to the last bit or one ulp off.
Which side of the integer a particular implementation lands on depends on its summation
order, so two correct implementations of the letter of the rule can differ by one sample on
such a boundary (and, on box 2's boundary, in every arrangement below it).

This script (3 boxes) lists the "ambiguous" boundaries, |L/res - round(L/res)| < 1e-9, and
computes the exact range of totals an implementation could get by rounding each of them
either way. For box 2 the choice changes all positions below, so both choices are enumerated
per theta2; for box 3 the choice only adds or removes one sample, so it is an interval.
Given another implementation's count (--other), it says which box-2 choices are consistent.

    python3 diagnose_counts.py --boxes 1.2x0.3,0.5x0.5,0.9x0.2 --dtheta-deg 30 --res 0.2 --other 28757
"""

import argparse
import itertools
import math

import analyze_config as ac

AMBIGUOUS = 1e-9  # |L/res - nearest integer| below this: either rounding is plausible


def classify(length, res):
    """(literal floor count, tolerant count, ambiguous?) for a boundary of length L."""
    r = length / res
    literal = max(1, math.floor(r))
    tolerant = max(1, math.floor(r + AMBIGUOUS))
    amb = abs(r - round(r)) < AMBIGUOUS and round(r) >= 2
    return literal, tolerant, amb


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--boxes", required=True)
    ap.add_argument("--dtheta-deg", type=float, required=True)
    ap.add_argument("--res", type=float, required=True)
    ap.add_argument("--other", type=int, help="the other implementation's arrangement count")
    args = ap.parse_args()
    boxes = ac.parse_boxes(args.boxes)
    if len(boxes) != 3:
        raise SystemExit("diagnose_counts.py handles 3 boxes")
    e = ac.Enumeration(boxes, args.dtheta_deg, args.res)
    res = args.res
    box1 = ((0.0, 0.0, 0.0), ac.corners(boxes[0], 0.0, 0.0, 0.0))

    literal_total = 0
    per_j2 = []  # per theta2: {choice name: (lo, hi)}
    amb3_total = 0
    print(f"{'j2':>3} {'theta2':>7} {'L2 (repr)':>22} {'n2':>4} amb2 | choice: n2, box-3 "
          "boundaries, ambiguous, total range [lo, hi], literal-rule total")
    for j2, t2 in enumerate(e.thetas):
        b2 = e.boundary_for([box1], 1, t2)
        lit2, tol2, amb2 = classify(b2.length, res)
        choices = {"up": tol2}
        if amb2:
            choices["down"] = tol2 - 1
        ranges = {}
        for name, n2 in choices.items():
            lo = hi = lit_sum = n_amb = n_b3 = 0
            for x, y in b2.samples(n2).tolist():
                placed = [box1, ((x, y, t2), ac.corners(boxes[1], x, y, t2))]
                for t3 in e.thetas:
                    b3 = e.boundary_for(placed, 2, t3)
                    lit3, tol3, amb3 = classify(b3.length, res)
                    n_b3 += 1
                    n_amb += amb3
                    lo += tol3 - amb3
                    hi += tol3
                    lit_sum += lit3
            ranges[name] = (lo, hi)
            if n2 == lit2:
                literal_total += lit_sum
                amb3_total += n_amb
            print(f"{j2:>3} {math.degrees(t2):>7.2f} {b2.length!r:>22} {lit2:>4} {str(amb2):>4} | "
                  f"{name}: n2={n2}, {n_b3}, {n_amb}, [{lo}, {hi}], "
                  f"{lit_sum if n2 == lit2 else '-'}")
        per_j2.append(ranges)

    lo_all = sum(min(r[0] for r in rs.values()) for rs in per_j2)
    hi_all = sum(max(r[1] for r in rs.values()) for rs in per_j2)
    tol_total = sum(rs["up"][1] for rs in per_j2)
    print()
    print(f"this implementation, literal floor(L/res): {literal_total}")
    print(f"tolerant floor(L/res + 1e-9) (every ambiguous boundary rounds up): {tol_total}")
    print(f"ambiguous box-3 boundaries (literal run): {amb3_total}; "
          f"ambiguous box-2 boundaries: {sum(len(rs) == 2 for rs in per_j2)} of {len(per_j2)}")
    print(f"any rounding of the ambiguous boundaries gives a total in [{lo_all}, {hi_all}]")
    if args.other is None:
        return
    inside = args.other >= lo_all and args.other <= hi_all
    print(f"other implementation: {args.other}  -> {'inside' if inside else 'OUTSIDE'} that range")
    # Which box-2 rounding patterns are consistent with the other count?
    names = [list(rs.keys()) for rs in per_j2]
    consistent = {}
    for combo in itertools.product(*names):
        lo = sum(per_j2[j][c][0] for j, c in enumerate(combo))
        hi = sum(per_j2[j][c][1] for j, c in enumerate(combo))
        if lo <= args.other <= hi:
            downs = tuple(j for j, c in enumerate(combo) if c == "down")
            consistent.setdefault(len(downs), []).append(downs)
    if not consistent:
        print("no box-2 rounding pattern is consistent: the difference is not (only) rounding")
    for k in sorted(consistent):
        pats = consistent[k]
        shown = ", ".join(str(p) for p in pats[:8]) + (" ..." if len(pats) > 8 else "")
        print(f"consistent with {k} box-2 boundaries rounded down ({len(pats)} patterns): {shown}")


if __name__ == "__main__":
    main()
