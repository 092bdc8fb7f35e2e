#!/usr/bin/env python3
"""Why `tightening` depends on the substep count (issue 15): runs `cordon sim tightening`
at several substep counts under one-at-a-time variants of the model and prints, per run,
the boxes' hull perimeter and headings at the end, the worst single segment strain of the
run (after 1 s; from the trace, against the rope's rest segment length) and the time the
hull perimeter has made 90 % of its fall (t90).

usage: scripts/substep-dependence.py [CORDON] > docs/results/convergence/substep-dependence.txt
CORDON defaults to target/release/cordon. Deterministic: the same build prints the same.
"""
import json, math, subprocess, sys, tempfile, os

CORDON = sys.argv[1] if len(sys.argv) > 1 else "target/release/cordon"
# The tightening scene's boxes (scenarios/tightening.toml), m.
SIZES = [(0.6, 0.4), (0.5, 0.5), (0.4, 0.4)]

VARIANTS = [
    ("defaults (friction in the chain solve)", [], [16, 32, 64, 128]),
] + [
    # The diagnosis of the friction outside the chain solve: that model, one term switched
    # or changed at a time.
    (f"outside: {name}", ["world.rope_hold_resting=false"] + sets, subs)
    for name, sets, subs in [
        ("friction outside the chain solve (world.rope_hold_resting=false)", [], [16, 32, 64, 128]),
        ("no rope-box friction (rope.friction=0)", ["rope.friction=0"], [16, 64]),
        ("no box-box friction", [f"box.{i}.contact_friction=0" for i in (1, 2, 3)], [16, 64]),
        ("floor mu_s = mu_k = 0.4", ["world.floor_static_friction=0.4"], [16, 64]),
        ("drive limit 1000 N", [f"puller.{i}.max_force=[1000.0, 1000.0]" for i in (1, 2)], [16, 64]),
        ("no rope-floor friction", ["rope.floor_friction=0"], [16, 64]),
        ("damping time 0.2 ms", ["world.rope_damping_time=0.0002"], [16, 32, 64]),
        ("damping time 5 ms", ["world.rope_damping_time=0.005"], [16, 64]),
        ("drift sweep on", ["world.rope_drift_projection=true"], [16, 32, 64]),
        ("segments contact, sharp corners", ["world.rope_segment_contact=true", "world.rope_corner_radius=0"], [16, 32, 64, 128]),
    ]
]


def hull_perimeter(points):
    pts = sorted(set(points))
    cross = lambda o, a, b: (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    lo, up = [], []
    for p in pts:
        while len(lo) >= 2 and cross(lo[-2], lo[-1], p) <= 0:
            lo.pop()
        lo.append(p)
    for p in reversed(pts):
        while len(up) >= 2 and cross(up[-2], up[-1], p) <= 0:
            up.pop()
        up.append(p)
    h = lo[:-1] + up[:-1]
    return sum(math.dist(h[i], h[(i + 1) % len(h)]) for i in range(len(h)))


def boxes_perimeter(boxes):
    pts = []
    for (x, y, deg), (l, w) in zip(boxes, SIZES):
        c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
        for sx, sy in [(1, 1), (1, -1), (-1, -1), (-1, 1)]:
            px, py = sx * l / 2, sy * w / 2
            pts.append((x + c * px - s * py, y + s * px + c * py))
    return hull_perimeter(pts)


def run(sets, substeps, trace):
    args = [CORDON, "sim", "tightening", "--json", "--trace", trace, "--trace-every", "3",
            "--set", f"world.substeps={substeps}"]
    for s in sets:
        args += ["--set", s]
    out = subprocess.run(args, capture_output=True, text=True)
    if out.returncode != 0:
        return None, out.stderr.strip().splitlines()[-1]
    d = json.loads(out.stdout)
    worst, perims, times, rest = (0.0, 0, 0.0), [], [], None
    for line in open(trace):
        r = json.loads(line)
        if rest is None:
            # The rest segment length: the rope as built (the first step has not
            # stretched it: `max_stretch` 0 after one step).
            rope = r["rope"]
            rest = sum(math.dist(rope[k], rope[k + 1]) for k in range(len(rope) - 1)) / (len(rope) - 1)
        perims.append(boxes_perimeter(r["boxes"]))
        times.append(r["t"])
        if r["t"] > 1.0:
            rope = r["rope"]
            for k in range(len(rope) - 1):
                e = math.dist(rope[k], rope[k + 1]) / rest - 1.0
                if e > worst[0]:
                    worst = (e, k, r["t"])
    p0, p1 = d["hull_perimeter_start"], d["hull_perimeter_end"]
    t90 = next(t for t, p in zip(times, perims) if p <= p1 + 0.1 * (p0 - p1))
    return (p1, [b["heading_deg"] % 180.0 for b in d["final_poses"]], worst, t90, rest), None


def heading_gap(a, b):
    return max(abs((x - y + 90.0) % 180.0 - 90.0) for x, y in zip(a, b))


print("cordon sim tightening, 20 s, 110 segments; worst segment strain after 1 s, against the rest length")
with tempfile.TemporaryDirectory() as tmp:
    trace = os.path.join(tmp, "trace.jsonl")
    for name, sets, subs in VARIANTS:
        print(f"\n## {name}")
        print("| substeps | hull perimeter (m) | headings (deg) | worst segment strain | t90 (s) |")
        print("| --- | --- | --- | --- | --- |")
        ends = {}
        for n in subs:
            end, err = run(sets, n, trace)
            if end is None:
                print(f"| {n} | failed: {err} | | | |")
                continue
            ends[n] = end
            p, hd, (e, k, t), t90, _ = end
            print(f"| {n} | {p:.4f} | {', '.join(f'{x:.1f}' for x in hd)} | {100 * e:.1f} % (segment {k}, {t:.1f} s) | {t90:.2f} |")
        if 16 in ends and 64 in ends:
            a, b = ends[16], ends[64]
            print(f"\n16 vs 64 substeps: perimeter {100 * abs(a[0] - b[0]) / b[0]:.2f} % apart, worst heading {heading_gap(a[1], b[1]):.1f} deg")
