#!/usr/bin/env python3
"""MuJoCo's model of cordon's `tightening-drives` scene, run back to back with `cordon sim`.

Builds the scene of scenarios/tightening-drives.toml in MuJoCo (1 ms steps, a chain of
capsules with as many segments as the scenario's rope), runs both for the scenario's
duration, and prints (or writes as markdown) both real-time factors, their ratio and both
end states (the convex-hull perimeter of the boxes, m, and each box's heading, deg).
The model and its contact settings are described in bench/mujoco/README.md.

    python3 bench/mujoco/tightening_drives.py [--cordon target/release/cordon]
        [--segments N] [--repeat K] [--markdown docs/performance-mujoco.md]
"""

import argparse
import json
import math
import platform
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import mujoco
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "tightening-drives.toml"

BOX_HEIGHT = 0.2  # m, the boxes' height (the planar scene has none; the rope runs at half)
ROPE_RADIUS = 0.003  # m, cordon's default rope radius
ROPE_DENSITY = 0.05  # kg/m, cordon's default linear density
HINGE_DAMPING = 1e-3  # N·m·s/rad, the rope hinges' damping (MuJoCo's cable uses some)
HINGE_ARMATURE = 1e-5  # kg·m², the rope hinges' armature (conditions the light chain)
DRIVE_GAIN = 3.0e4  # N/(m/s), the velocity actuators' gain (a stiff motor, clamped at max_force)


def resample(path, n):
    """n + 1 points at equal arc length along the polyline `path`."""
    pts = [np.array(p, float) for p in path]
    seg = [np.linalg.norm(b - a) for a, b in zip(pts, pts[1:])]
    total = sum(seg)
    out, i, acc = [], 0, 0.0
    for k in range(n + 1):
        s = total * k / n
        while i < len(seg) - 1 and acc + seg[i] < s:
            acc += seg[i]
            i += 1
        t = 0.0 if seg[i] == 0 else min(max((s - acc) / seg[i], 0.0), 1.0)
        out.append(pts[i] + t * (pts[i + 1] - pts[i]))
    return out, total


def build_xml(sc, segments):
    w = sc["world"]
    mu_floor = w.get("floor_static_friction", 0.5)
    rope = sc["rope"]
    mu_rope = rope.get("friction", 0.3)
    n = segments or rope["segments"]
    nodes, length = resample(rope["path"], n)
    seg_len = length / n
    z = BOX_HEIGHT / 2
    lines = [
        '<mujoco model="tightening-drives">',
        '  <option timestep="0.001" integrator="implicitfast" cone="pyramidal"/>',
        '  <default><geom solref="0.02 1" solimp="0.9 0.95 0.001"/></default>',
        "  <worldbody>",
        f'    <geom name="floor" type="plane" size="10 10 0.1" contype="4" conaffinity="0" friction="{mu_floor} 0.005 0.0001"/>',
    ]
    for i, b in enumerate(sc["box"]):
        lx, ly = b["size"]
        x, y, hd = b["pose"]
        lines += [
            f'    <body name="box{i}" pos="{x} {y} {z}" euler="0 0 {hd}">',
            f'      <joint name="box{i}x" type="slide" axis="1 0 0"/>',
            f'      <joint name="box{i}y" type="slide" axis="0 1 0"/>',
            f'      <joint name="box{i}z" type="slide" axis="0 0 1"/>',
            f'      <joint name="box{i}h" type="hinge" axis="0 0 1"/>',
            f'      <geom type="box" size="{lx/2} {ly/2} {BOX_HEIGHT/2}" mass="{b["mass"]}" contype="1" conaffinity="7" friction="{mu_floor} 0.005 0.0001"/>',
            "    </body>",
        ]
    pullers = sc["puller"]
    # Drive 1 carries the rope's chain; drive 2 holds its last node by a connect constraint.
    for j, p in enumerate(pullers):
        x, y = p["position"]
        lines += [
            f'    <body name="drive{j}" pos="{x} {y} {z}" gravcomp="1">',
            f'      <joint name="drive{j}x" type="slide" axis="1 0 0" damping="0"/>',
            f'      <joint name="drive{j}y" type="slide" axis="0 1 0" damping="0"/>',
            f'      <geom type="cylinder" size="{p["radius"]} {BOX_HEIGHT/2}" mass="{p["mass"]}" contype="1" conaffinity="1"/>',
        ]
        if j == 0:
            angles = [math.atan2(*(b - a)[::-1]) for a, b in zip(nodes, nodes[1:])]
            prev = 0.0
            indent = "      "
            for k in range(n):
                pos = "0 0 0" if k == 0 else f"{seg_len} 0 0"
                rel = math.degrees(angles[k] - prev)
                prev = angles[k]
                lines.append(f'{indent}<body name="r{k}" pos="{pos}" euler="0 0 {rel}" gravcomp="1">')
                lines.append(f'{indent}  <joint name="r{k}" type="hinge" axis="0 0 1" damping="{HINGE_DAMPING}" armature="{HINGE_ARMATURE}"/>')
                lines.append(
                    f'{indent}  <geom type="capsule" fromto="0 0 0 {seg_len} 0 0" size="{ROPE_RADIUS}" '
                    f'mass="{ROPE_DENSITY * seg_len}" contype="2" conaffinity="0" priority="1" '
                    f'friction="{mu_rope} 0.005 0.0001"/>'
                )
                indent += "  "
            for k in reversed(range(n)):
                indent = indent[:-2]
                lines.append(f"{indent}</body>")
        lines.append("    </body>")
    lines += [
        "  </worldbody>",
        "  <equality>",
        f'    <connect body1="r{n-1}" body2="drive1" anchor="{seg_len} 0 0"/>',
        "  </equality>",
        "  <actuator>",
    ]
    for j, p in enumerate(pullers):
        fx, fy = p["max_force"]
        for axis, f in (("x", fx), ("y", fy)):
            lines.append(
                f'    <velocity joint="drive{j}{axis}" kv="{DRIVE_GAIN}" forcelimited="true" forcerange="{-f} {f}"/>'
            )
    lines += ["  </actuator>", "</mujoco>"]
    return "\n".join(lines), n


def hull_perimeter(points):
    pts = sorted(set(map(tuple, points)))
    if len(pts) < 3:
        return 0.0

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    hull = lower[:-1] + upper[:-1]
    return sum(math.dist(hull[i], hull[(i + 1) % len(hull)]) for i in range(len(hull)))


def corners(boxes, poses):
    out = []
    for b, (x, y, hd) in zip(boxes, poses):
        lx, ly = b["size"]
        c, s = math.cos(math.radians(hd)), math.sin(math.radians(hd))
        for u, v in ((lx / 2, ly / 2), (-lx / 2, ly / 2), (-lx / 2, -ly / 2), (lx / 2, -ly / 2)):
            out.append((x + c * u - s * v, y + s * u + c * v))
    return out


def run_mujoco(sc, segments):
    xml, n = build_xml(sc, segments)
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    for j, p in enumerate(sc["puller"]):
        vx, vy = p["velocity"]
        data.ctrl[2 * j] = vx
        data.ctrl[2 * j + 1] = vy
    duration = sc["world"]["duration"]
    steps = int(round(duration / model.opt.timestep))
    t0 = time.perf_counter()
    for _ in range(steps):
        mujoco.mj_step(model, data)
    wall = time.perf_counter() - t0
    poses = []
    for i, b in enumerate(sc["box"]):
        x0, y0, hd0 = b["pose"]
        qx = data.qpos[model.jnt_qposadr[model.joint(f"box{i}x").id]]
        qy = data.qpos[model.jnt_qposadr[model.joint(f"box{i}y").id]]
        qh = data.qpos[model.jnt_qposadr[model.joint(f"box{i}h").id]]
        poses.append((x0 + qx, y0 + qy, hd0 + math.degrees(qh)))
    bad = data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number
    if bad or not np.all(np.isfinite(data.qpos)):
        raise SystemExit(f"error: MuJoCo's model went unstable ({bad} bad-acceleration "
                         f"warnings, last at t = {data.warning[mujoco.mjtWarning.mjWARN_BADQACC].lastinfo})")
    return {
        "segments": n,
        "wall_seconds": wall,
        "real_time_factor": duration / wall,
        "hull_perimeter_end": hull_perimeter(corners(sc["box"], poses)),
        "headings_deg": [p[2] for p in poses],
        "poses": poses,
    }


def run_cordon(cordon, segments):
    cmd = [str(cordon), "sim", str(SCENARIO), "--json"]
    if segments:
        cmd += ["--set", f"rope.segments={segments}"]
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"error: {' '.join(cmd)} failed: {out.stderr.strip()}")
    j = json.loads(out.stdout)
    return {
        "segments": segments,
        "wall_seconds": j["wall_seconds"],
        "real_time_factor": j["real_time_factor"],
        "hull_perimeter_end": j["hull_perimeter_end"],
        "headings_deg": [p["heading_deg"] for p in j["final_poses"]],
    }


def best(runs):
    """The run with the highest real-time factor (the least disturbed by other load)."""
    return max(runs, key=lambda r: r["real_time_factor"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cordon", default=str(ROOT / "target" / "release" / "cordon"))
    ap.add_argument("--segments", type=int, action="append",
                    help="rope segments (repeatable); default: the scenario's")
    ap.add_argument("--repeat", type=int, default=3, help="runs of each engine (best kept)")
    ap.add_argument("--markdown", help="write the table to this markdown file")
    a = ap.parse_args()
    if a.repeat < 1:
        ap.error("--repeat must be at least 1")
    if not Path(a.cordon).exists():
        ap.error(f"--cordon: {a.cordon} does not exist (cargo build --release -p cli)")
    with open(SCENARIO, "rb") as f:
        sc = tomllib.load(f)
    rows = []
    for seg in a.segments or [sc["rope"]["segments"]]:
        if seg < 1 or seg > 10000:
            ap.error(f"--segments: must be in 1..=10000, got {seg}")
        cs, ms = [], []
        for _ in range(a.repeat):  # back to back
            cs.append(run_cordon(a.cordon, seg))
            ms.append(run_mujoco(sc, seg))
        c, m = best(cs), best(ms)
        rows.append((seg, c, m))
    head = ("| segments | engine | real-time factor | hull perimeter at end, m | "
            "box headings at end, deg |")
    table = [head, "|---|---|---|---|---|"]
    for seg, c, m in rows:
        for name, r in (("cordon", c), ("MuJoCo", m)):
            hd = ", ".join(f"{h:.1f}" for h in r["headings_deg"])
            table.append(f"| {seg} | {name} | {r['real_time_factor']:.3g} | "
                         f"{r['hull_perimeter_end']:.3f} | {hd} |")
        table.append(f"| {seg} | ratio cordon / MuJoCo | "
                     f"{c['real_time_factor'] / m['real_time_factor']:.2f} | | |")
    text = "\n".join(table)
    print(text)
    if a.markdown:
        start = " ".join(f"{p:.3f}" for p in [hull_perimeter(corners(
            sc["box"], [b["pose"] for b in sc["box"]]))])
        md = [
            "# cordon against MuJoCo on `tightening-drives`",
            "",
            "Generated by `python3 bench/mujoco/tightening_drives.py --markdown "
            "docs/performance-mujoco.md`; do not edit by hand. The MuJoCo model and its "
            "contact settings are described in `bench/mujoco/README.md`.",
            "",
            f"Machine: {platform.processor() or platform.machine()}, Python "
            f"{platform.python_version()}, MuJoCo {mujoco.__version__}. Each engine ran "
            f"{a.repeat} time(s) back to back per row; the fastest run of each is shown "
            "(the machine is shared, so the factors are lower bounds). Simulated "
            f"{sc['world']['duration']} s; the hull perimeter at the start is {start} m.",
            "",
            text,
            "",
        ]
        Path(a.markdown).write_text("\n".join(md))


if __name__ == "__main__":
    sys.exit(main())
