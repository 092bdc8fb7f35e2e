#!/usr/bin/env python3
"""Renders the measured tables of docs/physics-convergence.md and the fixed-cost table of
docs/performance.md from the committed outputs under docs/results/convergence/.

    python3 scripts/convergence_tables.py     (after scripts/convergence-results.sh)

Each table sits between `<!-- convergence:NAME -->` and `<!-- /convergence -->`; this script
rewrites what lies between from those files alone.
"""
import json
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
RES = ROOT / "docs" / "results" / "convergence"


def load(name):
    return json.loads((RES / name).read_text())


def cpu(name):
    u, s, _ = (float(x) for x in (RES / (name + ".time")).read_text().split()[:3])
    return u + s


def wall(name):
    return float((RES / (name + ".time")).read_text().split()[2])


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "| " + " | ".join("---" for _ in header) + " |"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def heading_gap(a, b):
    d = (a - b) % 180.0
    return min(d, 180.0 - d)


def yes(ok):
    return "yes" if ok else "**no**"


def t_scenes():
    rows = []
    for name, n in [("tightening", 110), ("lasso", 160)]:
        base = load(f"sim-{name}-defaults.json")
        for label, f in [
            ("4× the substeps (64)", f"sim-{name}-substeps64.json"),
            (f"half the segment length ({2 * n} segments)", f"sim-{name}-segments{2 * n}.json"),
        ]:
            fine = load(f)
            p0, p1 = base["hull_perimeter_end"], fine["hull_perimeter_end"]
            h0 = [p["heading_deg"] for p in base["final_poses"]]
            h1 = [p["heading_deg"] for p in fine["final_poses"]]
            rel = abs(p0 - p1) / p1
            worst = max(heading_gap(a, b) for a, b in zip(h0, h1))
            rows.append([
                f"`{name}`", label, f"{p0:.4f}", f"{p1:.4f}", f"{100 * rel:.2f} %",
                ", ".join(f"{h:.1f}" for h in h0), ", ".join(f"{h:.1f}" for h in h1),
                f"{worst:.1f}°", yes(rel <= 0.01 and worst <= 3.0),
            ])
    pat = re.compile(
        r"prebound tow, (\d+) vs (\d+) (substeps|segments): perimeter ([\d.]+) vs ([\d.]+) m "
        r"\(([\d.]+) %\), headings \[([^\]]*)\] vs \[([^\]]*)\] deg \(worst ([\d.]+)°\)")
    for line in (RES / "convergence-tests.txt").read_text().splitlines():
        m = pat.search(line)
        if not m:
            continue
        a, b, what, p0, p1, rel, h0, h1, worst = m.groups()
        label = "4× the substeps (64)" if what == "substeps" else f"half the segment length ({b} segments)"
        rows.append([
            "`prebound`, the ratchet's first tow", label, p0, p1, f"{rel} %", h0, h1,
            f"{worst}°", yes(float(rel) <= 1.0 and float(worst) <= 3.0),
        ])
    return table(
        ["scene", "against", "hull perimeter at the defaults (m)", "refined (m)", "gap",
         "headings at the defaults (deg)", "refined (deg)", "worst heading gap", "holds"],
        rows)


def t_resolution(name="validate.json", command="cordon validate --json"):
    v = load(name)
    rows = []
    for r in v["rows"]:
        if r["group"] != "resolution":
            continue
        m = r["measured"]
        rows.append([
            r["law"], f"{r['expected']:.4g}", "—" if m is None else f"{m:.4g}",
            "—" if r["rel_error"] is None else f"{r['rel_error']:.3g}", f"{r['tolerance']:.3g}",
            yes(r["pass"]),
        ])
    res, laws = v["resolution"], v["laws"]
    return table(["row", "expected", "measured", "error", "tolerance", "holds"], rows) + (
        f"\n\n{res['passed']} of {res['passed'] + res['failed']} resolution rows hold; "
        f"{laws['passed']} of {laws['passed'] + laws['failed']} laws hold "
        f"(`{command}`, `docs/results/convergence/{name}`).")


def t_resolution_outside():
    return t_resolution("validate-outside.json", "cordon validate --outside-friction --json")


def t_energy():
    rows = []
    for line in (RES / "energy-probe.jsonl").read_text().splitlines():
        d = json.loads(line)
        rows.append([
            f"{100 * d['segment_m']:g} cm", d["variant"], f"{d['energy_start_j']:.3f}",
            f"{d['energy_lowest_j']:.4f}", f"{d['largest_rise_j']:.3g}", d["rise_step"],
            f"{d['rise_elastic_j']:.3g}", f"{d['rise_kinetic_j']:.3g}",
            d["error"] or "none",
        ])
    return table(
        ["segments", "variant", "energy at the start (J)", "lowest (J)",
         "largest rise in a step (J)", "at step", "of it elastic (J)", "kinetic (J)",
         "step error"], rows)


def t_cost():
    rows, xs, ys = [], [], []
    for n in [28, 55, 110, 220]:
        f = f"sim-tightening-cost-{n}.json"
        d = load(f)
        c = cpu(f)
        xs.append(n)
        ys.append(c)
        rows.append([n, f"{c:.2f}", f"{wall(f):.2f}", f"{d['sim_seconds'] / c:.0f}",
                     f"`{d['state_hash']}`"])
    k = len(xs)
    mx, my = sum(xs) / k, sum(ys) / k
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    icpt = my - slope * mx
    substeps = 20.0 * 60 * 16
    return table(["rope segments", "CPU (s)", "wall (s)", "simulated s per CPU s",
                  "state_hash"], rows) + (
        f"\n\nA straight line through the CPU times: {icpt:.3f} s fixed plus "
        f"{1000 * slope:.2f} ms per segment per 20 s run, i.e. {1e6 * icpt / substeps:.1f} µs "
        f"a substep for the bodies and {1e9 * slope / substeps:.0f} ns a substep per segment.")


def t_profile():
    out = []
    for n in [28, 110]:
        rows = []
        for line in (RES / f"perf-tightening-{n}.txt").read_text().splitlines()[:10]:
            parts = line.split()
            rows.append([parts[0], f"`{parts[-1]}`"])
        out.append(f"At {n} segments:\n\n" + table(["share of samples", "function"], rows))
    return "\n\n".join(out)



def t_robots():
    rows = []
    for name, what in (("default", "the defaults (dig-in 6 s)"),
                       ("dig4", "dig-in 4 s"),
                       ("outside", "friction outside the solve, dig-in 4 s")):
        summary = load(f"trials-paper-{name}-summary.json")  # `cordon trials merge --json`
        skills = {r["skill"]: r for r in summary["reliability"]}
        fails = sorted(f"{k}: {kind} {n}" for k, r in skills.items()
                       for kind, n in r["failures_by_kind"].items())
        user, system, elapsed = (RES / f"trials-paper-{name}.time").read_text().split()[:3]
        sk = lambda k: f"{skills[k]['successes']}/{skills[k]['attempts']}" if k in skills else "0/0"
        rows.append([what, f"{summary['trials_succeeded']}/{summary['runs']}", sk("bind"),
                     sk("ratchet"), sk("floss"), ", ".join(fails) or "none",
                     f"{float(elapsed):.0f} s ({float(user) + float(system):.0f} s CPU)"])
    return table(["run", "plans", "bind", "ratchet iterations", "floss strokes",
                  "failures by kind", "24 trials at --jobs 2: wall (CPU)"], rows)


def t_capstan_grid():
    pat = re.compile(r"(onset|sliding)\s+(.+?) mu ([0-9.]+) phi\s+(\d+) seg\s+([0-9.]+) cm\s+(\d+) "
                     r"sub: ratio ([0-9.]+) vs ([0-9.]+) \(\s*([-+0-9.]+) %\), worst strain "
                     r"([0-9.]+) % \(bound ([0-9.]+) %\)")
    rigs = [m.groups() for m in map(pat.match, (RES / "capstan-grid.txt").read_text().splitlines())
            if m]
    names = {"particles r=0.078": "the default (friction in the solve, corners rounded 0.078 m)",
             "particles r=0": "the default with sharp corners",
             "segments": "the segments contact (friction outside the solve, sharp corners)"}
    rows = []
    for model, what in names.items():
        for mode in ("onset", "sliding"):
            rs = [r for r in rigs if r[1] == model and r[0] == mode]
            if not rs:
                continue
            ratio = lambda r: abs(float(r[8])) <= 5.0
            strain = lambda r: float(r[9]) <= float(r[10])
            both = lambda r: ratio(r) and strain(r)
            per_sub = ", ".join(
                f"{sum(both(r) for r in rs if r[5] == sub)}/{sum(1 for r in rs if r[5] == sub)}"
                for sub in ("8", "16", "32"))
            worst = max(rs, key=lambda r: abs(float(r[8])))
            rows.append([what, mode, f"{sum(ratio(r) for r in rs)}/{len(rs)}",
                         f"{sum(strain(r) for r in rs)}/{len(rs)}", f"{sum(both(r) for r in rs)}/{len(rs)}",
                         per_sub, f"{worst[8]} % (μ {worst[2]}, {worst[3]}°, {worst[4]} cm, {worst[5]} substeps)"])
    return table(["model", "mode", "ratio within 5 %", "strain under the bound", "both",
                  "both at 8, 16, 32 substeps", "worst ratio"], rows)

def t_machine():
    return (RES / "machine.txt").read_text().strip().replace("\n", "; ") + \
        f"; commit `{(RES / 'commit.txt').read_text().strip()}`."


TABLES = {"scenes": t_scenes, "resolution": t_resolution,
          "resolution-outside": t_resolution_outside, "robots": t_robots, "capstan-grid": t_capstan_grid, "energy": t_energy,
          "cost": t_cost, "profile": t_profile, "machine": t_machine}


def main():
    pat = re.compile(r"(<!-- convergence:([a-z-]+) -->\n)(.*?)(<!-- /convergence -->)", re.S)
    status = 0
    for md in [ROOT / "docs" / "physics-convergence.md", ROOT / "docs" / "performance.md",
               ROOT / "docs" / "physics-rope-contact.md"]:
        text = md.read_text()

        def sub(m):
            nonlocal status
            try:
                body = TABLES[m.group(2)]()
            except (FileNotFoundError, KeyError) as e:
                print(f"{md.name}: table {m.group(2)} not rendered: {e}", file=sys.stderr)
                status = 1
                return m.group(0)
            return m.group(1) + body + "\n" + m.group(4)

        new = pat.sub(sub, text)
        if new != text:
            md.write_text(new)
            print(f"rendered {md.relative_to(ROOT)}")
    return status


if __name__ == "__main__":
    sys.exit(main())
