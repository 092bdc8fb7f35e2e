#!/usr/bin/env python3
"""Renders the docs' measured tables from the committed outputs under docs/results/.

    python3 scripts/docs_tables.py        (scripts/perf-table.sh runs it)

Each table sits in a docs/*.md file between `<!-- table:NAME -->` and `<!-- /table -->`; this
script rewrites what lies between, from docs/results/*.json(l) alone (scripts/docs-results.sh
regenerates those). A table whose input is missing is left as it is and named on stderr.
"""
import json
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
RES = ROOT / "docs" / "results"


def load(name):
    p = RES / name
    if not p.exists():
        raise FileNotFoundError(name)
    if name.endswith(".jsonl"):
        return [json.loads(l) for l in p.read_text().splitlines() if l.strip()]
    return json.loads(p.read_text())


def cpu(name):
    """User + system CPU seconds of the command that wrote `name` (its .time file), or None."""
    p = RES / (name + ".time")
    if not p.exists():
        return None
    u, sy, _ = (float(x) for x in p.read_text().split()[:3])
    return u + sy


def cpu_cell(name):
    c = cpu(name)
    return "—" if c is None else f"{c:.2f}"


def per_cpu(sim_s, name):
    c = cpu(name)
    return "—" if c is None else f"{sim_s / c:.0f}"


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "| " + " | ".join("---" for _ in header) + " |"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def g(x, digits=4):
    """A number with `digits` significant digits, no exponent for ordinary magnitudes."""
    if x is None:
        return "—"
    if x == 0:
        return "0"
    a = abs(x)
    if a >= 1e6 or a < 1e-4:
        return f"{x:.{digits - 1}e}"
    return f"{x:.{digits}g}"


def rng(vals, fmt="{:.2f}"):
    vals = list(vals)
    if not vals:
        return "—"
    lo, hi = min(vals), max(vals)
    return fmt.format(lo) if fmt.format(lo) == fmt.format(hi) else f"{fmt.format(lo)} to {fmt.format(hi)}"


def machine_note():
    m = (RES / "machine.txt").read_text().split("\n") if (RES / "machine.txt").exists() else []
    c = (RES / "commit.txt").read_text().strip() if (RES / "commit.txt").exists() else "?"
    return m, c


# ---- tables -------------------------------------------------------------------------------


def t_validate():
    v = load("validate.json")
    rows = []
    for r in v["rows"]:
        if r.get("group", "law") != "law":
            continue  # the resolution rows: docs/physics-convergence.md
        absolute = (r.get("note") or "").startswith("absolute")
        if r["rel_error"] is None:
            err, tol = "—", g(r["tolerance"])
        elif absolute:
            err, tol = g(r["rel_error"], 3), f"{g(r['tolerance'])} (absolute)"
        else:
            err, tol = f"{100 * r['rel_error']:.2f} %", f"{100 * r['tolerance']:g} %"
        rows.append([r["law"], g(r["expected"]), g(r["measured"]), err, tol, "yes" if r["pass"] else "**no**"])
    return table(["law (unit)", "expected", "measured", "error", "tolerance", "pass"], rows) + (
        f"\n\n{v.get('laws', v)['passed']} pass, {v.get('laws', v)['failed']} fail (`cordon validate --json`).")


def act_table(act):
    rows = []
    for t in act["tasks"]:
        dx, dy = t["displacement_m"]
        rows.append([t["skill"], "yes" if t["success"] else "**no**", f"{t['duration_s']:.1f}",
                     f"{dx:+.3f}, {dy:+.3f}", f"{t['rotation_deg']:+.1f}",
                     {True: "yes", False: "**no**", None: "—"}[t["enclosed"]]])
    return table(["task", "success", "duration (s)", "group moved dx, dy (m)", "turned (deg)",
                  "boxes in the loop"], rows)


def t_demo():
    d = load("demo.json")
    parts = []
    for k, act in enumerate(d["acts"], 1):
        parts.append(f"Act {k}, `{act['scenario']}`, plan `{','.join(act['plan'])}`, seed {act['seed']}: "
                     f"{'every task succeeds' if act['success'] else 'a task fails'}, "
                     f"{act['sim_seconds']:.1f} s simulated.\n\n" + act_table(act))
    return "\n\n".join(parts)


def trials_summary(name):
    lines = load(name)
    trials = [l for l in lines if "seed" in l]
    summary = [l for l in lines if "trials_succeeded" in l][0]
    seeds = [t["seed"] for t in trials]
    rows = []
    for s in summary["skills"]:
        tasks = [x for t in trials for x in t["tasks"] if x["skill"] == s["skill"]]
        moved = [(x["displacement_m"][0] ** 2 + x["displacement_m"][1] ** 2) ** 0.5 for x in tasks]
        turned = [abs(x["rotation_deg"]) for x in tasks]
        dur = [x["duration_s"] for x in tasks]
        rows.append([s["skill"], f"{s['successes']} of {s['attempts']}", rng(dur, "{:.0f}"),
                     rng(moved, "{:.2f}"), rng(turned, "{:.0f}")])
    head = (f"`{summary['scenario']}`, plan `{','.join(summary['plan'])}`, seeds {min(seeds)}-{max(seeds)}: "
            f"**{summary['trials_succeeded']} of {summary['runs']}** plans succeed end to end, "
            f"{summary['world_failures']} world failures.")
    return head + "\n\n" + table(["skill", "successes", "task duration (s)", "group moved (m)",
                                  "group turned, either way (deg)"], rows)


def t_trials_paper():
    return trials_summary("trials-paper.jsonl")


def t_trials_prebound():
    return trials_summary("trials-prebound.jsonl")


def t_rope_friction():
    rows = []
    for name, mu in [("run-prebound-rope03.json", "0.3"), ("run-prebound-rope0.json", "0")]:
        r = load(name)
        its = [t for t in r["tasks"] if t["skill"] == "ratchet"]
        rows.append([mu] + [f"{t['displacement_m'][0]:+.3f} ({'yes' if t['success'] else 'no'})" for t in its]
                    + [f"{sum(t['displacement_m'][0] for t in its):+.3f}"])
    return table(["rope–box μ", "iteration 1: dx (m), success", "iteration 2", "iteration 3", "in all (m)"], rows)


def t_sim():
    rows = []
    def row(label, segs, name):
        s = load(name)
        c = cpu(name)
        rows.append([label, segs, f"{s['real_time_factor']:.0f}", f"{s['wall_seconds']:.2f}",
                     "—" if c is None else f"{c:.2f}", "—" if c is None else f"{s['sim_seconds'] / c:.0f}",
                     f"{100 * s['max_stretch']:.2f} %", g(s["max_box_speed_end"], 3),
                     f"{s['hull_perimeter_end']:.3f}"])
    for kind, label in [("", "5 kg boxes"), ("8kg-", "8 kg boxes")]:
        for n in (55, 110, 220):
            row(label, n, f"sim-tightening-{kind}{n}.json")
    for name, label in (("sim-tightening-drives.json", "`tightening-drives`"), ("sim-lasso.json", "`lasso`")):
        row(label, "file", name)
    return table(["scene", "rope segments", "real-time factor", "wall (s)", "CPU (s)",
                  "simulated s per CPU s", "largest stretch", "fastest box at the end (m/s)",
                  "hull perimeter at the end (m)"], rows)


def t_robot_runs():
    rows = []
    d = load("demo.json")
    rows.append(["`demo` (both acts at once)", f"{d['sim_seconds']:.1f}", f"{d['wall_seconds']:.1f}",
                 cpu_cell("demo.json"), per_cpu(d["sim_seconds"], "demo.json"), f"{d['real_time_factor']:.0f}"])
    for act in d["acts"]:
        per = ", ".join(f"{s['skill']} {s['real_time_factor']:.0f}" for s in act["skills"])
        rows.append([f"act `{act['scenario']}`", f"{act['sim_seconds']:.1f}", f"{act['wall_seconds']:.1f}",
                     "", "", f"{act['real_time_factor']:.0f} ({per})"])
    r = load("run-paper-seed1.json")
    rows.append(["`run paper --seed 1`", f"{r['sim_seconds']:.1f}", f"{r['wall_seconds']:.1f}",
                 cpu_cell("run-paper-seed1.json"), per_cpu(r["sim_seconds"], "run-paper-seed1.json"),
                 f"{r['real_time_factor']:.0f}"])
    for name in ("trials-paper.jsonl", "trials-prebound.jsonl"):
        try:
            lines = load(name)
        except FileNotFoundError:
            continue
        s = [l for l in lines if "trials_succeeded" in l][0]
        w = [l["wall_seconds"] for l in lines if "seed" in l]
        t = s["throughput"]
        rows.append([f"`trials {s['scenario']} --runs {s['runs']} --jobs {t['jobs']}`", f"{s['sim_seconds']:.0f}",
                     f"{t['wall_seconds']:.1f} ({min(w):.1f}-{max(w):.1f} a trial)",
                     cpu_cell(name), per_cpu(s["sim_seconds"], name), f"{t['real_time_factor']:.0f}"])
    return table(["run", "simulated (s)", "wall (s)", "CPU (s)", "simulated s per CPU s", "real-time factor"], rows)


def t_enumerate():
    rows = []
    for name in ("enumerate-5deg-1job.json", "enumerate-5deg.json", "enumerate-1deg.json"):
        try:
            e = load(name)
        except FileNotFoundError:
            continue
        rows.append([f"{e['dtheta_deg']}° / {e['res']} m", e["threads"], f"{e['arrangements']:,}",
                     f"{e['seconds']:.2f}", cpu_cell(name), g(e["arrangements_per_second"], 3),
                     f"{e['min_perimeter']:.4f}"])
    return table(["sampling", "threads", "arrangements", "wall (s)", "CPU (s)", "arrangements / s (loop)",
                  "min perimeter (m)"], rows)


def t_minima():
    e = load("enumerate-5deg.json")
    rows = []
    for k, m in enumerate(e["local_minima"], 1):
        s = m["settled"]
        rows.append([k, f"{m['perimeter']:.4f}", m["kind"], f"{s['perimeter']:.4f}", s["kind"],
                     f"{1000 * s['moved']:.1f}"])
    head = (f"{e['arrangements']:,} arrangements at {e['dtheta_deg']}° / {e['res']} m; "
            f"{sum(m['kind'] == 'flush' for m in e['local_minima'])} flush and "
            f"{sum(m['kind'] == 'jammed' for m in e['local_minima'])} jammed among the "
            f"{len(e['local_minima'])} best distinct discrete minima"
            f"{' (more exist)' if e['local_minima_truncated'] else ''}.")
    return head + "\n\n" + table(["rank", "perimeter (m)", "kind", "settled perimeter (m)", "settled kind",
                                  "settling moved (mm)"], rows)


def t_classes():
    parts = []
    for name, label in [("classes-90.json", "random boxes, θ < 90°"),
                        ("classes-45.json", "w1 0.3, l2 3, w2 0.4, θ < 45°"),
                        ("classes-90-fixed.json", "w1 0.3, l2 3, w2 0.4, θ < 90°")]:
        try:
            c = load(name)
        except FileNotFoundError:
            continue
        rows = [[", ".join(k["hull"]), k["paper_label"] or "(not in the paper)", f"{k['count']:,}",
                 f"{100 * k['count'] / c['samples']:.1f} %"] for k in c["classes"]]
        parts.append(f"{label}, {c['samples']:,} samples (seed {c['seed']}): {len(c['classes'])} classes; "
                     f"the paper's not found: {', '.join(c['paper_classes_not_found']) or 'none'}.\n\n"
                     + table(["hull (counter-clockwise)", "paper", "samples", "share"], rows))
    return "\n\n".join(parts)


def t_two_box():
    s = load("two-box-minima-sweep.json")
    return table(["dimension triples", "minima", "edge-edge", "vertex-edge", "vertex-vertex",
                  "rigid minima", "not edge-edge among the rigid"],
                 [[s["dims_tested"], s["minima"], s["edge_edge"], s["vertex_edge"], s["vertex_vertex"],
                   s["rigid_minima"], s["not_edge_edge_rigid"]]])


def t_machine():
    m, c = machine_note()
    load_lines = [l for l in m if "load" in l]
    return (f"Measured on `{m[0] if m else '?'}`, {m[1] if len(m) > 1 else '?'} cores, at commit `{c}`"
            + (f"; load average {load_lines[0].split('load average:')[-1].strip()} at the end of the run"
               if load_lines else "") + ".")


def t_battery():
    rows = []
    for b in ("0.45", "0.5", "0.55", "0.6", "1"):
        r = load(f"run-prebound-battery-{b}.json")
        it = [t for t in r["tasks"] if t["skill"] == "ratchet"][0]
        ev = it["events"]

        def first(robot, what):
            for e in ev:
                if e["robot"] == robot and what in e["what"]:
                    return f"{e['time_s']:.1f}"
            return "never"
        tugs = sum(1 for e in ev if e["robot"] == "Bonnie"
                   and (e["what"].startswith("tug sent") or "tug again" in e["what"]))
        noticed = first("Clyde", "tug noticed")
        if noticed == "never":
            ends = "never starts"
        elif any(e["robot"] == "Clyde" and "timeout" in e["what"] for e in ev):
            ends = "timeout, " + first("Clyde", "timeout")
        else:
            ends = "her stop signal, " + first("Clyde", "stop signal noticed")
        rows.append([f"{float(b) * 100:.0f} %", tugs, noticed, first("Bonnie", "stop signal sent"), ends,
                     f"{it['displacement_m'][0]:+.3f}", "yes" if it["success"] else "**no**"])
    return ("`cordon run prebound --plan stage,ratchet:1 --set robot.1.battery=B --json` (seed 1; "
            "Bonnie is robot 1, the passive robot; times in s):\n\n"
            + table(["Bonnie's battery", "tugs sent", "Clyde notices a tug", "Bonnie digs in",
                     "Clyde's tow ends at", "group dx (m)", "iteration succeeds"], rows))


def t_settle():
    p = load("analyze-demo.json")["slice"]["path"]
    st, fp = p["start"], p["final_pose"]
    return table(["", "x (m)", "y (m)", "heading (deg)", "perimeter (m)"],
                 [["start", f"{st['x']:.3f}", f"{st['y']:.3f}", f"{st['heading_deg']:.1f}",
                   f"{p['start_perimeter']:.4f}"],
                  [f"end ({p['kind']}, {p['steps']} steps)", f"{fp['x']:.3f}", f"{fp['y']:.3f}",
                   f"{fp['heading_deg']:.1f}", f"{p['final_perimeter']:.4f}"]])


def t_lasso():
    text = (RES / "tightening-test.txt").read_text()
    keep = [l for l in text.splitlines() if l.strip()]
    return ("Its output, one start a line (the hull perimeter at the start, then at the end of the simulation "
            "and of the descent; the touching pairs of each; whether they agree), then the count "
            "(`docs/results/tightening-test.txt`):\n\n```text\n" + "\n".join(keep) + "\n```")


def pct(r):
    """`k/n (rate %, lo–hi %)` of a rate with its Wilson 95 % interval."""
    if r is None:
        return "—"
    lo, hi = r["wilson95"]
    return f"{r['successes']}/{r['attempts']} ({100 * r['rate']:.1f} %, {100 * lo:.1f}–{100 * hi:.1f} %)"


BINDING_RUNS = [
    ("binding", "lasso", "generated groups, lasso"),
    ("binding-90s", "lasso", "generated groups (first 12), lasso 90 s"),
    ("binding-robots", "lasso", "generated groups (first 6), lasso"),
    ("binding-robots", "robots", "generated groups (first 6), robots' binding"),
    ("binding-tightening", "lasso", "tightening starts, lasso 25 s"),
    ("binding-tightening-60s", "lasso", "tightening starts, lasso 60 s"),
]


def t_binding_summary():
    rows = []
    for folder, key, label in BINDING_RUNS:
        try:
            e = load(f"{folder}/summary.json")[key]
        except FileNotFoundError:
            continue
        if e is None:
            continue
        pe = e["perimeter_error"]
        causes = "; ".join(f"{c}: {k}" for c, k in e["causes"].items()) or "none"
        rows.append([f"{label} (`{folder}`)", e["groups"], pct(e["agree"]), pct(e["agree_enumerate"]),
                     pct(e["jammed"]), pct(e.get("jammed_at_rest")), pct(e["not_at_rest"]),
                     f"{100 * pe['mean']:+.2f} / {100 * pe['median']:+.2f} / {100 * pe['p90_abs']:.2f}",
                     causes])
    if not rows:
        raise FileNotFoundError("binding/summary.json")
    return table(["ends", "groups", "agree (same touching pairs, perimeter within 2 %)",
                  "perimeter within 2 % of the nearest enumerated minimum",
                  "jammed (relaxed end falls > 1 %)", "jammed among the ends at rest",
                  "not at rest (> 1 mm/s)",
                  "perimeter error mean / median / 90th percentile of its size (%)",
                  "disagreements by cause"], rows)


def t_binding_thresholds():
    rows = []
    for folder, key, label in BINDING_RUNS:
        try:
            e = load(f"{folder}/summary.json")[key]
        except FileNotFoundError:
            continue
        if e is None:
            continue
        rows.append([label] + [pct(r) for _, r in e["jammed_at"]])
    ths = load("binding/summary.json")["lasso"]["jammed_at"]
    return table(["ends"] + [f"jammed at a fall > {100 * t:g} %" for t, _ in ths], rows)


def verdict(j):
    lo, hi = j["wilson95"]
    if hi < 0.10:
        verdict = ("**confirmed**: the upper end of the interval is below 10 %, so a lasso pulled tight "
                   "round a group in general position ends jammed in fewer than one group in ten")
    elif lo > 0.10:
        verdict = ("**refuted**: the lower end of the interval is above 10 %, so more than one group in ten "
                   "ends jammed")
    else:
        verdict = "**not decided** at this size: the interval spans 10 %"
    return verdict


def t_binding_claim():
    e = load("binding/summary.json")["lasso"]
    j, jr = e["jammed"], e["jammed_at_rest"]
    r = load("binding-robots/summary.json")["robots"] if (RES / "binding-robots/summary.json").exists() else None
    out = (f"Jammed ends of the lasso over {e['groups']} generated groups: {pct(j)}. With \"very rarely\" "
           f"read as fewer than one in ten, the claim is {verdict(j)}. Counting only the ends at rest "
           f"(no box faster than 1 mm/s), jammed: {pct(jr)}; the claim is {verdict(jr)}.")
    if r is not None:
        out += (f" The robots' binding over {r['groups']} groups: jammed {pct(r['jammed'])}; its binding "
                f"task met the strict success rules in {pct(r['bind_success'])}.")
    return out


def t_binding_tightening():
    a = load("binding-tightening/trials.jsonl")
    b = {l["seed"]: l for l in load("binding-tightening-60s/trials.jsonl")}
    rows = []
    for l in a:
        e, f = l["lasso"], b[l["seed"]]["lasso"]
        p = l["prediction"]

        def cell(x):
            c = x["cause"] or "agrees"
            fall = 0.0 if abs(x["relax_drop"]) < 5e-4 else x["relax_drop"]
            return (f"{x['perimeter']:.3f} m, {c} (fall {100 * fall:.1f} %, "
                    f"{1000 * x['speed_end']:.1f} mm/s)")
        nm = e.get("nearest_minimum")
        rows.append([l["seed"], f"{l['start_perimeter']:.3f}", f"{p['perimeter']:.3f}", cell(e), cell(f),
                     "same" if e["contacts"] == p["contacts"] else f"{e['contacts']} vs {p['contacts']}",
                     "—" if nm is None else f"{nm['settled_perimeter']:.3f} m, {nm['distance_m']:.3f} m away"])
    return table(["start", "start perimeter (m)", "predicted (m)", "lasso 25 s", "lasso 60 s",
                  "touching pairs (25 s vs predicted)", "nearest enumerated minimum (settled)"], rows)


def kind(failure):
    """A failure's kind: its `kind`, or for a summary that records only the `reason` text, the
    reason's leading words in snake case ("premature stop (the tow's end)" -> premature_stop)."""
    if "kind" in failure:
        return failure["kind"]
    head = re.split(r"[(:]", failure["reason"], maxsplit=1)[0].strip()
    if head.startswith("advanced"):
        return "short_advance"
    return re.sub(r"[^a-z0-9]+", "_", head.lower()).strip("_")


def t_reliability_match():
    s = load("reliability/summary.json")
    paper = {r["skill"]: r for r in s["paper"]}
    rows = []
    for l in s["levels"]:
        cells = []
        ok = True
        for k in ("ratchet", "floss"):
            r = next((x for x in l["skills"] if x["skill"] == k), None)
            if r is None:
                cells.append("—")
                ok = False
                continue
            inside = r["wilson95"][0] <= paper[k]["rate"] <= r["wilson95"][1]
            ok &= inside
            cells.append(f"{100 * r['rate']:.1f} % ({'covers' if inside else 'misses'} "
                         f"{100 * paper[k]['rate']:.1f} %)")
        prem = sum(f["count"] for f in l["failures"] if kind(f) == "premature_stop")
        first = [it[0] for it in l["by_iteration"] if it and it[0]["skill"] == "ratchet"]
        late = [r for it in l["by_iteration"] if it and it[0]["skill"] == "ratchet" for r in it[1:]]
        fr = (f"{first[0]['attempts'] - first[0]['successes']} / "
              f"{sum(r['attempts'] - r['successes'] for r in late)}") if first else "—"
        rows.append([f"{l['drain']:g}", f"{100 * l['battery_start']:.0f} %"] + cells +
                     ["yes" if ok else "no", prem, fr])
    return table(["drain (J/J)", "battery start", "ratchet", "floss", "both cover the paper's rates",
                  "premature stops", "ratchet failures: first iteration / later"], rows)


def t_reliability_faults():
    rows = []
    base = RES / "reliability-faults"
    if not base.exists():
        raise FileNotFoundError("reliability-faults")
    for d in sorted(base.iterdir()):
        f = d / "summary.json"
        if not f.exists():
            continue
        s = json.loads(f.read_text())
        l = s["levels"][0]
        sk = {r["skill"]: r for r in l["skills"]}
        fails = "; ".join(f"{x['skill']} {kind(x)}: {x['count']}" for x in l["failures"]) or "none"
        rows.append([d.name, pct(sk.get("ratchet")), pct(sk.get("floss")), fails])
    return table(["fault (battery 100 %, no drain)", "ratchet", "floss", "failures"], rows)


FAULT_MODELS = ("sonar", "patches", "rope-per-box")


def t_reliability_fault_models():
    """The fault models of docs/results/reliability-<name>/<level>/, against the paper."""
    rows = []
    found = False
    s = None
    for name in FAULT_MODELS:
        base = RES / f"reliability-{name}"
        if not base.exists():
            continue
        for d in sorted(base.iterdir()):
            f = d / "summary.json"
            if not f.exists():
                continue
            found = True
            s = json.loads(f.read_text())
            paper = {r["skill"]: r for r in s["paper"]}
            l = s["levels"][0]
            sk = {r["skill"]: r for r in l["skills"]}
            covers = all(k in sk and sk[k]["wilson95"][0] <= paper[k]["rate"] <= sk[k]["wilson95"][1]
                         for k in ("ratchet", "floss"))
            prem = sum(x["count"] for x in l["failures"] if x["kind"] == "premature_stop")
            fails = "; ".join(f"{x['skill']} {x['kind']}: {x['count']}" for x in l["failures"]) or "none"
            rows.append([name, d.name, l["trials"], pct(sk.get("ratchet")), pct(sk.get("floss")),
                         "yes" if covers else "no", prem, fails])
    if not found:
        raise FileNotFoundError("reliability-sonar, -patches, -rope-per-box")
    return table(["fault", "level", "trials", "ratchet", "floss", "both cover the paper's rates",
                  "premature stops", "failures"], rows)


def t_reliability_scanner():
    """Binding on `paper` with the scanner's and rope detector's noise scaled
    (docs/results/reliability-scanner/<level>/)."""
    base = RES / "reliability-scanner"
    if not base.exists():
        raise FileNotFoundError("reliability-scanner")
    rows = []
    for d in sorted(base.iterdir()):
        f = d / "summary.json"
        if not f.exists():
            continue
        l = json.loads(f.read_text())["levels"][0]
        sk = {r["skill"]: r for r in l["skills"]}
        fails = "; ".join(f"{x['kind']}: {x['count']}" for x in l["failures"]) or "none"
        rows.append([d.name, l["trials"], pct(sk.get("bind")), fails])
    return table(["level (noise scales)", "trials", "bind", "failures"], rows)



def t_held_out():
    """The held-out generated scenes beside `paper` (scripts/held-out.sh)."""
    rows = []
    notes = []
    for label, name in (("generated, seeds 20001-", "held-out/generated-summary.json"),
                        ("`paper`, seeds 1-", "held-out/paper-summary.json")):
        s = load(name)
        lines = load(name.replace("-summary.json", ".jsonl"))
        walls = sorted(l["wall_seconds"] for l in lines)
        median = walls[len(walls) // 2]
        last = s["seed_start"] + s["runs"] - 1
        where = f"{label}{last}"
        lo, hi = s["trials_wilson95"]
        rows.append([where, "whole plan", f"{s['trials_succeeded']} of {s['trials']}",
                     f"{100 * s['trials_succeeded'] / max(s['trials'], 1):.1f} %",
                     f"{100 * lo:.1f}-{100 * hi:.1f} %", "—"])
        for r in s["reliability"]:
            kinds = ", ".join(f"{k} {n}" for k, n in r["failures_by_kind"].items()) or "—"
            rows.append(["", r["skill"], f"{r['successes']} of {r['attempts']}",
                         f"{100 * r['rate']:.1f} %",
                         f"{100 * r['wilson95'][0]:.1f}-{100 * r['wilson95'][1]:.1f} %", kinds])
        notes.append(f"{where}: median wall time of a trial {median:.1f} s")
    commit = (RES / "held-out" / "commit.txt").read_text().strip()
    head = table(["scenes", "skill", "successes", "rate", "Wilson 95 %", "failures by kind"], rows)
    return head + "\n\n" + "; ".join(notes) + f" (two trials at a time, commit `{commit}`)."



TABLES = {
    "battery": t_battery, "settle": t_settle, "lasso": t_lasso,
    "validate": t_validate, "demo": t_demo, "trials-paper": t_trials_paper,
    "trials-prebound": t_trials_prebound, "rope-friction": t_rope_friction, "sim": t_sim,
    "robot-runs": t_robot_runs, "enumerate": t_enumerate, "minima": t_minima,
    "classes": t_classes, "two-box": t_two_box, "machine": t_machine,
    "binding-summary": t_binding_summary, "binding-thresholds": t_binding_thresholds,
    "binding-claim": t_binding_claim, "binding-tightening": t_binding_tightening,
    "reliability-match": t_reliability_match, "reliability-faults": t_reliability_faults,
    "reliability-fault-models": t_reliability_fault_models,
    "reliability-scanner": t_reliability_scanner,
    "held-out": t_held_out,
}


def main():
    pat = re.compile(r"(<!-- table:([a-z0-9-]+) -->\n)(.*?)(<!-- /table -->)", re.S)
    status = 0
    for md in sorted((ROOT / "docs").glob("*.md")):
        text = md.read_text()

        def sub(m):
            nonlocal status
            name = m.group(2)
            try:
                body = TABLES[name]()
            except (FileNotFoundError, KeyError) as e:
                print(f"{md.name}: table {name} not rendered: {e}", file=sys.stderr)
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
