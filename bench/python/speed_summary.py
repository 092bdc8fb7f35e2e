#!/usr/bin/env python3
"""Speed table for compare.sh: speed_summary.py DIR REPEAT HULL...

Reads DIR/speed-cordon-{1,default}-{1..REPEAT}.json and DIR/speed-python-HULL.json and prints
arrangements per second (cordon: median over the repeats) and the cordon/python ratios.
"""
import json
import statistics
import sys


def main():
    tmp, repeat, hulls = sys.argv[1], int(sys.argv[2]), sys.argv[3:]

    def load(name):
        with open(f"{tmp}/speed-{name}.json") as f:
            return json.load(f)

    rows = {}
    for jobs in ("1", "default"):
        runs = [load(f"cordon-{jobs}-{r}") for r in range(1, repeat + 1)]
        aps = statistics.median(r["arrangements_per_second"] for r in runs)
        sec = statistics.median(r["seconds"] for r in runs)
        spread = (min(r["arrangements_per_second"] for r in runs),
                  max(r["arrangements_per_second"] for r in runs))
        rows[f"cordon --jobs {jobs}"] = (
            runs[0]["arrangements"], sec, aps,
            f"median of {repeat} (range {spread[0]:.3g}..{spread[1]:.3g}), "
            f"threads={runs[0]['threads']}")
    for h in hulls:
        p = load(f"python-{h}")
        rows[f"python --hull {h}"] = (p["arrangements"], p["seconds"],
                                      p["arrangements_per_second"], "")
    print(f"{'implementation':<28}{'arrangements':>13}{'seconds':>10}{'arr/s':>11}"
          f"{'n/seconds':>11}")
    for name, (n, sec, aps, note) in rows.items():
        print(f"{name:<28}{n:>13}{sec:>10.3f}{aps:>11.3g}{n / sec:>11.3g}  {note}")
    print("(arr/s is each tool's arrangements_per_second; cordon's counts the enumeration only,")
    print(" while its 'seconds' also includes confirming/settling the local minima, hence the")
    print(" n/seconds column. Python's seconds is the whole enumeration. Ratios use arr/s.)")
    print("ratio cordon / python, arrangements per second:")
    for jobs in ("1", "default"):
        for h in hulls:
            c, p = rows[f"cordon --jobs {jobs}"][2], rows[f"python --hull {h}"][2]
            print(f"  cordon --jobs {jobs:<8} / python --hull {h:<14}{c / p:>8.0f}x")


if __name__ == "__main__":
    main()
