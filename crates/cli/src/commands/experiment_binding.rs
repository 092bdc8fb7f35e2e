//! `cordon experiment binding`: where a group of boxes ends after a rope is pulled tight round
//! it (a lasso, and with `--robots` the robots' binding), against the wrapping analysis'
//! prediction from the same start ([`lab::binding`]). One JSON line per group in
//! `DIR/trials.jsonl` (a rerun with the same flags resumes), then `summary.json`,
//! `summary.md` and figures of the perimeter error and of the relaxed end's fall
//! (`perimeter-error.svg`/`.png`, `relax-drop.svg`/`.png`).

use crate::commands::experiment::Rate;
use crate::commands::run::{self, Outputs};
use crate::commands::scenarios::SceneFlags;
use crate::error::{CliError, CliResult};
use analysis::boxes::{hull_perimeter, BoxDims};
use analysis::enumerate::{enumerate, Options, Spec};
use geom::Pose;
use lab::binding::{self, Comparison, JAMMED_DROP, JAM_THRESHOLDS};
use lab::figures::{line_plot, Axes, Series};
use rayon::prelude::*;
use serde::Serialize;
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Where the groups come from.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Groups {
    /// `cordon scenarios generate --seed N` for N = S..S+N-1 (boxes in general position).
    Generated,
    /// The tightening check's random starts of the built-in `lasso`'s three boxes
    /// (`lab::tightening::random_starts` with seed S; `--runs 10 --seed-start 1` are the
    /// starts of `crates/lab/tests/tightening.rs`).
    Tightening,
}

/// Flags of `experiment binding`.
#[derive(clap::Args, Debug)]
pub struct BindingArgs {
    /// Groups, in 1..=100000.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub runs: u64,
    /// The first seed, S.
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed_start: u64,
    /// Where the groups come from.
    #[arg(long, value_enum, value_name = "FROM", default_value_t = Groups::Generated)]
    pub groups: Groups,
    /// The generator's distribution (`--groups generated`); the box count defaults to 3.
    #[command(flatten)]
    pub scene: SceneFlags,
    /// Also run the robots' binding (plan `bind`) on each generated scene and compare its end.
    #[arg(long)]
    pub robots: bool,
    /// Orientation step of the enumeration whose nearest local minimum is reported, degrees,
    /// in [1, 90] (groups of 2 or 3 boxes only).
    #[arg(long, value_name = "DEG", default_value_t = 10.0)]
    pub enumerate_dtheta_deg: f64,
    /// Position step of that enumeration, m, in [0.005, 0.5].
    #[arg(long, value_name = "M", default_value_t = 0.02)]
    pub enumerate_res: f64,
    /// Skip the enumeration.
    #[arg(long)]
    pub no_enumerate: bool,
    /// Override a field of every lasso scene (as `sim --set`), e.g. `world.duration=60`.
    /// Repeatable.
    #[arg(long = "lasso-set", value_name = "FIELD=VALUE")]
    pub lasso_set: Vec<String>,
    /// Groups at once, in 1..=1024. Default: the machine's cores.
    #[arg(long, value_name = "J")]
    pub jobs: Option<usize>,
    /// Folder for the lines, summary and figures (created if absent).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

/// The flags that decide a line's content: a resumed file must have been written with them.
fn config(a: &BindingArgs) -> String {
    let s = &a.scene;
    format!(
        "groups={:?} boxes={:?} box_count={:?} side_m={:?} mass_kg={:?} gap_m={:?} spread_deg={:?} heading_deg={:?} centre_m={:?} robots={} enumerate={} lasso_set={:?}",
        a.groups,
        s.boxes,
        s.box_count,
        s.side_m,
        s.mass_kg,
        s.gap_m,
        s.spread_deg,
        s.heading_deg,
        s.centre_m,
        a.robots,
        if a.no_enumerate {
            "off".to_string()
        } else {
            format!("{}deg/{}m", a.enumerate_dtheta_deg, a.enumerate_res)
        },
        a.lasso_set
    )
}

fn check(a: &BindingArgs) -> CliResult<()> {
    if !(1..=100_000).contains(&a.runs) {
        return Err(CliError::input(
            "--runs",
            format!("must be in 1..=100000, got {}", a.runs),
        ));
    }
    if a.seed_start.checked_add(a.runs).is_none() {
        return Err(CliError::input(
            "--seed-start",
            "the last seed overflows u64",
        ));
    }
    if let Some(j) = a.jobs {
        if !(1..=1024).contains(&j) {
            return Err(CliError::input(
                "--jobs",
                format!("must be in 1..=1024, got {j}"),
            ));
        }
    }
    if !(a.enumerate_dtheta_deg.is_finite() && (1.0..=90.0).contains(&a.enumerate_dtheta_deg)) {
        return Err(CliError::input(
            "--enumerate-dtheta-deg",
            format!("must be in [1, 90], got {}", a.enumerate_dtheta_deg),
        ));
    }
    if !(a.enumerate_res.is_finite() && (0.005..=0.5).contains(&a.enumerate_res)) {
        return Err(CliError::input(
            "--enumerate-res",
            format!("must be in [0.005, 0.5], got {}", a.enumerate_res),
        ));
    }
    if a.groups == Groups::Tightening {
        if a.robots {
            return Err(CliError::input(
                "--robots",
                "needs --groups generated (the tightening starts have no robots)",
            ));
        }
        let s = &a.scene;
        if s.boxes.is_some()
            || s.box_count.is_some()
            || s.side_m.is_some()
            || s.mass_kg.is_some()
            || s.gap_m.is_some()
            || s.spread_deg.is_some()
            || s.heading_deg.is_some()
            || s.centre_m.is_some()
        {
            return Err(CliError::input(
                "--groups",
                "the generator's flags need --groups generated",
            ));
        }
    } else {
        let p = params(a, a.seed_start)?;
        if p.boxes.0 < 2 {
            let flag = if a.scene.box_count.is_some() {
                "--box-count"
            } else {
                "--boxes"
            };
            return Err(CliError::input(flag, "a group needs at least 2 boxes"));
        }
    }
    let first = group(a, a.seed_start, &tightening_starts(a, 1)?)?;
    load_lasso(&first.lasso, &a.lasso_set).map_err(|e| {
        let field = if e.field == "--set" {
            "--lasso-set".to_string()
        } else {
            format!("--lasso-set: {}", e.field)
        };
        CliError::input(field, e.reason)
    })?;
    if a.out.exists() && !a.out.is_dir() {
        return Err(CliError::input(
            "--out",
            format!("{} is a file, not a folder", a.out.display()),
        ));
    }
    Ok(())
}

fn params(a: &BindingArgs, seed: u64) -> CliResult<lab::scenario::generate::GenerateParams> {
    let mut flags = a.scene.clone();
    if flags.boxes.is_none() && flags.box_count.is_none() {
        flags.box_count = Some(3);
    }
    flags.params(seed, Some("bind"))
}

/// The lasso run of a group: a generated lasso scene, or the built-in `lasso` with its boxes
/// moved by these overrides (the tightening check's runs).
enum Lasso {
    Text(String),
    BuiltIn(Vec<String>),
}

/// A group: its boxes, masses, start, and the scenario texts to run.
struct Group {
    dims: Vec<BoxDims>,
    start: Vec<Pose>,
    lasso: Lasso,
    robots_text: Option<String>,
    scene: Option<Value>,
}

fn group(a: &BindingArgs, seed: u64, starts: &[Vec<Pose>]) -> CliResult<Group> {
    let fail = |e: lab::scenario::ScenarioError| {
        CliError::Failed(format!("group {seed}: {}: {}", e.field, e.reason))
    };
    match a.groups {
        Groups::Generated => {
            let g = SceneFlags::generate(&params(a, seed)?)?;
            let dims = g.scenario.box_dims();
            let start = g.scenario.box_poses();
            let masses: Vec<f64> = g.scenario.file.boxes.iter().map(|b| b.mass).collect();
            let lasso = Lasso::Text(binding::lasso_scene(
                &format!("lasso-generated-{seed}"),
                seed,
                &dims,
                &start,
                &masses,
            ));
            Ok(Group {
                dims,
                start,
                lasso,
                robots_text: a.robots.then(|| g.text.clone()),
                scene: Some(serde_json::to_value(&g.summary).unwrap_or(Value::Null)),
            })
        }
        Groups::Tightening => {
            let text = lab::scenario::built_in("lasso").expect("built-in lasso");
            let k = (seed - a.seed_start) as usize;
            let start = starts[k].clone();
            let sets: Vec<String> = start
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    format!(
                        "box.{}.pose=[{}, {}, {}]",
                        i + 1,
                        p.position.x,
                        p.position.y,
                        p.heading.to_degrees()
                    )
                })
                .collect();
            let sc = lab::scenario::load(text, &sets).map_err(fail)?;
            Ok(Group {
                dims: sc.box_dims(),
                start,
                lasso: Lasso::BuiltIn(sets),
                robots_text: None,
                scene: None,
            })
        }
    }
}

fn load_lasso(
    l: &Lasso,
    extra: &[String],
) -> Result<lab::scenario::Scenario, lab::scenario::ScenarioError> {
    match l {
        Lasso::BuiltIn(sets) => {
            let all: Vec<String> = sets.iter().chain(extra).cloned().collect();
            lab::scenario::load(
                lab::scenario::built_in("lasso").expect("built-in lasso"),
                &all,
            )
        }
        Lasso::Text(text) => lab::scenario::load(text, extra),
    }
}

/// The tightening check's first `count` starts (`--groups tightening`; none otherwise).
fn tightening_starts(a: &BindingArgs, count: usize) -> CliResult<Vec<Vec<Pose>>> {
    if a.groups != Groups::Tightening {
        return Ok(Vec::new());
    }
    let base = lab::scenario::load(lab::scenario::built_in("lasso").expect("lasso"), &[])
        .map_err(|e| CliError::Failed(format!("lasso: {}", e.reason)))?;
    Ok(lab::tightening::random_starts(&base, count, a.seed_start))
}

/// Fastest box of a world: centre speed plus turn rate times radius of gyration, m/s.
fn box_speed(world: &physics::World, dims: &[BoxDims]) -> f64 {
    let s = world.state();
    dims.iter()
        .enumerate()
        .map(|(i, d)| {
            s.body_velocity[i].length() + s.body_angular_velocity[i].abs() * d.radius_of_gyration()
        })
        .fold(0.0, f64::max)
}

fn pose_list(poses: &[Pose]) -> Vec<[f64; 3]> {
    poses
        .iter()
        .map(|p| [p.position.x, p.position.y, p.heading.to_degrees()])
        .collect()
}

/// One group's line.
fn trial(a: &BindingArgs, cfg: &str, seed: u64, starts: &[Vec<Pose>]) -> CliResult<Value> {
    let g = group(a, seed, starts)?;
    let n = g.dims.len();
    let mut line = json!({
        "seed": seed,
        "config": cfg,
        "boxes_m": g.dims.iter().map(|d| [d.length, d.width]).collect::<Vec<_>>(),
        "start": pose_list(&g.start),
        "start_perimeter": hull_perimeter(&g.dims, &g.start),
    });
    if let Some(s) = g.scene {
        line["scene"] = s;
    }
    let prediction = match binding::predict(&g.dims, &g.start) {
        Ok(p) => p,
        Err(e) => {
            line["error"] = json!(format!("prediction: {}", e.reason));
            return Ok(line);
        }
    };
    line["prediction"] = serde_json::to_value(&prediction).unwrap_or(Value::Null);
    let minima = if a.no_enumerate || n > 3 {
        None
    } else {
        let t0 = std::time::Instant::now();
        let spec = Spec::new(
            g.dims.clone(),
            a.enumerate_dtheta_deg.to_radians(),
            a.enumerate_res,
        )
        .map_err(|e| CliError::Failed(format!("group {seed}: enumerate: {e}")))?;
        let opts = Options {
            max_minima: 100,
            ..Options::default()
        };
        match enumerate(&spec, opts) {
            Ok(e) => {
                line["enumeration"] = json!({
                    "dtheta_deg": a.enumerate_dtheta_deg,
                    "res_m": a.enumerate_res,
                    "minima": e.local_minima.len(),
                    "truncated": e.local_minima_truncated,
                    "min_perimeter": e.min_perimeter,
                    "seconds": t0.elapsed().as_secs_f64(),
                });
                Some(e.local_minima)
            }
            Err(e) => {
                line["enumeration"] = json!({ "error": e.to_string() });
                None
            }
        }
    };
    let cmp = |end: &[Pose], speed: f64| -> Comparison {
        binding::compare(&g.dims, end, speed, &prediction, minima.as_deref())
    };
    match load_lasso(&g.lasso, &a.lasso_set) {
        Err(e) => line["error"] = json!(format!("lasso scene: {}: {}", e.field, e.reason)),
        Ok(sc) => match lab::sim::run(&sc, None, 1) {
            Err(e) => line["error"] = json!(format!("lasso run: {e}")),
            Ok((report, world)) => {
                let end = binding::box_poses(&world, n);
                let mut v = serde_json::to_value(cmp(&end, box_speed(&world, &g.dims)))
                    .unwrap_or(Value::Null);
                v["end"] = json!(pose_list(&end));
                v["sim_seconds"] = json!(report.sim_seconds);
                v["wall_seconds"] = json!(report.wall_seconds);
                v["max_tension_end_n"] = json!(report.max_tension_end);
                line["lasso"] = v;
            }
        },
    }
    if let Some(text) = &g.robots_text {
        let label = format!("generated scene {seed}");
        let p = run::prepare_text(&label, text, Some("bind"), &[], Some(seed))?;
        let (report, rig) = run::execute_rig(p, Outputs::default())?;
        let end = binding::box_poses(&rig.world, n);
        let mut v =
            serde_json::to_value(cmp(&end, box_speed(&rig.world, &g.dims))).unwrap_or(Value::Null);
        let task = report.tasks.first();
        v["bind_success"] = json!(task.is_some_and(|t| t.success));
        v["bind_failure"] = json!(task.and_then(|t| t.failure.clone()));
        v["world_error"] = json!(report.error);
        v["end"] = json!(pose_list(&end));
        v["sim_seconds"] = json!(report.sim_seconds);
        v["wall_seconds"] = json!(report.wall_seconds);
        line["robots"] = v;
    }
    Ok(line)
}

/// The lines already in `path` (resuming), keyed by seed; refuses lines of other flags.
fn read_done(path: &Path, cfg: &str) -> CliResult<BTreeMap<u64, Value>> {
    let mut done = BTreeMap::new();
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(done);
    };
    for (k, l) in text.lines().enumerate() {
        if l.trim().is_empty() {
            continue;
        }
        // A line cut short by a killed run is dropped and rerun.
        let Ok(v) = serde_json::from_str::<Value>(l) else {
            continue;
        };
        if v["config"].as_str() != Some(cfg) {
            return Err(CliError::input(
                "--out",
                format!(
                    "{} line {} was written with other flags ({}); use another folder",
                    path.display(),
                    k + 1,
                    v["config"]
                ),
            ));
        }
        if let Some(s) = v["seed"].as_u64() {
            done.insert(s, v);
        }
    }
    Ok(done)
}

/// Statistics of one kind of end (`lasso` or `robots`) over the groups.
#[derive(Debug, Serialize)]
pub struct EndSummary {
    /// Groups with this end.
    pub groups: u64,
    /// Same touching pairs and perimeter within 2 % of the prediction.
    pub agree: Rate,
    /// Perimeter within 2 % of the nearest enumerated minimum's settled perimeter (groups with
    /// an enumeration).
    pub agree_enumerate: Option<Rate>,
    /// Ends not at a local minimum: the relaxed end falls more than 1 %.
    pub jammed: Rate,
    /// Jammed among the ends at rest (no box faster than 1 mm/s): the rate a run's length
    /// does not blur.
    pub jammed_at_rest: Rate,
    /// The jammed rate at other thresholds of the fall: (threshold fraction, rate).
    pub jammed_at: Vec<(f64, Rate)>,
    /// Ends whose fastest box moves faster than 1 mm/s.
    pub not_at_rest: Rate,
    /// Disagreements by cause (see `lab::binding::Comparison::cause`).
    pub causes: BTreeMap<String, u64>,
    /// Touching pairs differ from the prediction's.
    pub contacts_differ: u64,
    /// Perimeter error (end − predicted) / predicted, fraction: mean, median, min, max and
    /// the 90th percentile of its absolute value.
    pub perimeter_error: Stats,
    /// The relaxed end's fall, fraction: the same statistics.
    pub relax_drop: Stats,
    /// Mean and largest distance to the nearest enumerated minimum, m.
    pub nearest_minimum_distance_m: Option<[f64; 2]>,
    /// Robots only: binding tasks that met the strict success rules.
    pub bind_success: Option<Rate>,
}

/// Summary statistics of a sample.
#[derive(Debug, Serialize)]
pub struct Stats {
    /// Mean.
    pub mean: f64,
    /// Median.
    pub median: f64,
    /// Smallest.
    pub min: f64,
    /// Largest.
    pub max: f64,
    /// 90th percentile of the absolute values.
    pub p90_abs: f64,
}

fn stats(v: &[f64]) -> Stats {
    if v.is_empty() {
        return Stats {
            mean: f64::NAN,
            median: f64::NAN,
            min: f64::NAN,
            max: f64::NAN,
            p90_abs: f64::NAN,
        };
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let mut a: Vec<f64> = v.iter().map(|x| x.abs()).collect();
    a.sort_by(f64::total_cmp);
    let q = |s: &[f64], f: f64| s[((s.len() - 1) as f64 * f).round() as usize];
    Stats {
        mean: v.iter().sum::<f64>() / v.len() as f64,
        median: q(&s, 0.5),
        min: s[0],
        max: s[s.len() - 1],
        p90_abs: q(&a, 0.9),
    }
}

fn end_summary(lines: &[Value], key: &str) -> Option<EndSummary> {
    let ends: Vec<&Value> = lines
        .iter()
        .map(|l| &l[key])
        .filter(|v| v.is_object())
        .collect();
    let contacts_differ = lines
        .iter()
        .filter(|l| l[key].is_object() && l[key]["contacts"] != l["prediction"]["contacts"])
        .count() as u64;
    if ends.is_empty() {
        return None;
    }
    let n = ends.len() as u64;
    let count = |f: &dyn Fn(&Value) -> bool| ends.iter().filter(|v| f(v)).count() as u64;
    let rate = |name: &str, k: u64, n: u64| Rate::new(name, k, n);
    let drops: Vec<f64> = ends
        .iter()
        .filter_map(|v| v["relax_drop"].as_f64())
        .collect();
    let errors: Vec<f64> = ends
        .iter()
        .filter_map(|v| v["perimeter_error"].as_f64())
        .collect();
    let with_min: Vec<&Value> = ends
        .iter()
        .map(|v| &v["nearest_minimum"])
        .filter(|m| m.is_object())
        .collect();
    let mut causes = BTreeMap::new();
    for v in &ends {
        if let Some(c) = v["cause"].as_str() {
            *causes.entry(c.to_string()).or_insert(0) += 1;
        }
    }
    let dist: Vec<f64> = with_min
        .iter()
        .filter_map(|m| m["distance_m"].as_f64())
        .collect();
    Some(EndSummary {
        groups: n,
        agree: rate("agree", count(&|v| v["agree"] == json!(true)), n),
        agree_enumerate: (!with_min.is_empty()).then(|| {
            rate(
                "agree_enumerate",
                with_min
                    .iter()
                    .filter(|m| m["agree"] == json!(true))
                    .count() as u64,
                with_min.len() as u64,
            )
        }),
        jammed: rate("jammed", count(&|v| v["jammed"] == json!(true)), n),
        jammed_at_rest: rate(
            "jammed_at_rest",
            count(&|v| v["jammed"] == json!(true) && at_rest(v)),
            count(&at_rest),
        ),
        jammed_at: JAM_THRESHOLDS
            .iter()
            .map(|&t| {
                (
                    t,
                    rate(
                        "jammed",
                        count(&|v| v["relax_drop"].as_f64().is_some_and(|d| d > t)),
                        n,
                    ),
                )
            })
            .collect(),
        not_at_rest: rate(
            "not_at_rest",
            count(&|v| {
                v["speed_end"]
                    .as_f64()
                    .is_some_and(|s| s > binding::REST_SPEED)
            }),
            n,
        ),
        causes,
        contacts_differ,
        perimeter_error: stats(&errors),
        relax_drop: stats(&drops),
        nearest_minimum_distance_m: (!dist.is_empty()).then(|| {
            [
                dist.iter().sum::<f64>() / dist.len() as f64,
                dist.iter().cloned().fold(0.0, f64::max),
            ]
        }),
        bind_success: (key == "robots")
            .then(|| rate("bind", count(&|v| v["bind_success"] == json!(true)), n)),
    })
}

/// The end's fastest box is at most [`binding::REST_SPEED`].
fn at_rest(v: &Value) -> bool {
    v["speed_end"]
        .as_f64()
        .is_some_and(|s| s <= binding::REST_SPEED)
}

/// `summary.json`.
#[derive(Debug, Serialize)]
pub struct BindingSummary {
    /// `binding`.
    pub experiment: &'static str,
    /// `generated` or `tightening`.
    pub groups_from: String,
    /// The flags that decide the lines.
    pub config: String,
    /// First seed.
    pub seed_start: u64,
    /// Groups asked for.
    pub runs: u64,
    /// Groups whose line has an `error` (no comparison).
    pub errors: u64,
    /// The thresholds: perimeter agreement (fraction), the jammed fall (fraction), the
    /// touching gap (m), the rest speed (m/s).
    pub thresholds: Value,
    /// The lasso's ends.
    pub lasso: Option<EndSummary>,
    /// The robots' binding ends (`--robots`).
    pub robots: Option<EndSummary>,
    /// Wall-clock seconds of the groups run by this invocation.
    pub wall_seconds: f64,
}

/// Runs `experiment binding`.
pub fn run(a: BindingArgs) -> CliResult<()> {
    check(&a)?;
    let cfg = config(&a);
    std::fs::create_dir_all(&a.out)
        .map_err(|e| CliError::Failed(format!("cannot create {}: {e}", a.out.display())))?;
    let path = a.out.join("trials.jsonl");
    let done = read_done(&path, &cfg)?;
    let starts = tightening_starts(&a, a.runs as usize)?;
    let todo: Vec<u64> = (a.seed_start..a.seed_start + a.runs)
        .filter(|s| !done.contains_key(s))
        .collect();
    let file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&path)
        .map_err(|e| CliError::Failed(format!("cannot open {}: {e}", path.display())))?;
    let file = Mutex::new(file);
    let new_lines = Mutex::new(Vec::new());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(a.jobs.unwrap_or(0))
        .build()
        .map_err(|e| CliError::Failed(format!("cannot start worker threads: {e}")))?;
    let t0 = std::time::Instant::now();
    let total = todo.len();
    let finished = std::sync::atomic::AtomicUsize::new(0);
    let result: CliResult<()> = pool.install(|| {
        todo.par_iter().try_for_each(|&seed| {
            let line = trial(&a, &cfg, seed, &starts)?;
            let text = serde_json::to_string(&line)
                .map_err(|e| CliError::Failed(format!("cannot encode JSON: {e}")))?;
            {
                let mut f = file.lock().expect("lines file lock");
                writeln!(f, "{text}")
                    .and_then(|()| f.flush())
                    .map_err(|e| {
                        CliError::Failed(format!("cannot write {}: {e}", path.display()))
                    })?;
            }
            let k = finished.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            eprintln!(
                "cordon experiment binding: group {seed} done ({k}/{total}, {:.0} s)",
                t0.elapsed().as_secs_f64()
            );
            new_lines.lock().expect("lines lock").push((seed, line));
            Ok(())
        })
    });
    result?;
    let mut all = done;
    for (s, l) in new_lines.into_inner().expect("lines") {
        all.insert(s, l);
    }
    let lines: Vec<Value> = all
        .range(a.seed_start..a.seed_start + a.runs)
        .map(|(_, v)| v.clone())
        .collect();
    // Lines in seed order, so that the file does not depend on the thread timing.
    let mut sorted = String::new();
    for l in all.values() {
        sorted += &serde_json::to_string(l)
            .map_err(|e| CliError::Failed(format!("cannot encode JSON: {e}")))?;
        sorted.push('\n');
    }
    lab::atomic::write_atomic(&path, sorted.as_bytes())
        .map_err(|e| CliError::Failed(format!("cannot write {}: {e}", path.display())))?;
    let summary = BindingSummary {
        experiment: "binding",
        groups_from: format!("{:?}", a.groups).to_lowercase(),
        config: cfg,
        seed_start: a.seed_start,
        runs: a.runs,
        errors: lines.iter().filter(|l| l["error"].is_string()).count() as u64,
        thresholds: json!({
            "agree_perimeter": binding::AGREE_PERIMETER,
            "jammed_drop": JAMMED_DROP,
            "touch_m": binding::TOUCH_M,
            "rest_speed_m_per_s": binding::REST_SPEED,
        }),
        lasso: end_summary(&lines, "lasso"),
        robots: end_summary(&lines, "robots"),
        wall_seconds: t0.elapsed().as_secs_f64(),
    };
    let mut text = serde_json::to_string_pretty(&summary)
        .map_err(|e| CliError::Failed(format!("cannot encode JSON: {e}")))?;
    text.push('\n');
    write(&a.out.join("summary.json"), &text)?;
    let md = markdown(&summary);
    write(&a.out.join("summary.md"), &md)?;
    eprint!("{md}");
    for ext in ["svg", "png"] {
        histogram(
            &a.out.join(format!("perimeter-error.{ext}")),
            &lines,
            "perimeter_error",
            "Binding: end perimeter against the prediction",
            "perimeter error, (end − predicted) / predicted (%)",
            &[],
        )?;
        histogram(
            &a.out.join(format!("relax-drop.{ext}")),
            &lines,
            "relax_drop",
            "Binding: how far the end is from a local minimum",
            "fall of the perimeter when the end is relaxed (%)",
            &[(100.0 * JAMMED_DROP, "jammed above 1 %".to_string())],
        )?;
    }
    Ok(())
}

fn write(path: &Path, text: &str) -> CliResult<()> {
    lab::atomic::write_atomic(path, text.as_bytes())
        .map_err(|e| CliError::Failed(format!("cannot write {}: {e}", path.display())))
}

fn pct(r: &Rate) -> String {
    format!(
        "{}/{} ({:.1} %, {:.1}–{:.1} %)",
        r.successes,
        r.attempts,
        100.0 * r.rate,
        100.0 * r.wilson95[0],
        100.0 * r.wilson95[1]
    )
}

/// The summary as Markdown: one row per kind of end.
pub fn markdown(s: &BindingSummary) -> String {
    let mut t = format!(
        "Groups `{}` (seeds {}..={}), {} runs, {} with errors. Rates with their Wilson 95 % intervals.\n\n",
        s.groups_from,
        s.seed_start,
        s.seed_start + s.runs.saturating_sub(1),
        s.runs,
        s.errors
    );
    t += "| end | agree (contacts, perimeter ±2 %) | agree with nearest enumerated minimum | jammed (relaxed end falls > 1 %) | not at rest | perimeter error mean / median / 90 % abs | causes of disagreement |\n|---|---|---|---|---|---|---|\n";
    for (name, e) in [("lasso", &s.lasso), ("robots", &s.robots)] {
        let Some(e) = e else { continue };
        let causes: Vec<String> = e.causes.iter().map(|(c, k)| format!("{c}: {k}")).collect();
        t += &format!(
            "| {name} | {} | {} | {} | {} | {:+.2} % / {:+.2} % / {:.2} % | {} |\n",
            pct(&e.agree),
            e.agree_enumerate.as_ref().map_or("–".into(), pct),
            pct(&e.jammed),
            pct(&e.not_at_rest),
            100.0 * e.perimeter_error.mean,
            100.0 * e.perimeter_error.median,
            100.0 * e.perimeter_error.p90_abs,
            if causes.is_empty() {
                "none".into()
            } else {
                causes.join("; ")
            }
        );
    }
    t
}

/// A histogram of `field` (a fraction, drawn in %) of the lasso's and robots' ends, as step
/// outlines.
fn histogram(
    path: &Path,
    lines: &[Value],
    field: &str,
    title: &str,
    x_label: &str,
    vlines: &[(f64, String)],
) -> CliResult<()> {
    let mut series = Vec::new();
    let samples: Vec<(&str, Vec<f64>)> = ["lasso", "robots"]
        .iter()
        .map(|k| {
            (
                *k,
                lines
                    .iter()
                    .filter_map(|l| l[*k][field].as_f64())
                    .map(|x| 100.0 * x)
                    .collect::<Vec<f64>>(),
            )
        })
        .filter(|(_, v)| !v.is_empty())
        .collect();
    let all: Vec<f64> = samples
        .iter()
        .flat_map(|(_, v)| v.iter().copied())
        .collect();
    let (mut lo, mut hi) = all
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if !lo.is_finite() {
        (lo, hi) = (0.0, 1.0);
    }
    lo = lo.min(0.0);
    hi = hi.max(lo + 1.0);
    let bins = 20usize;
    let width = (hi - lo) / bins as f64;
    for (name, v) in &samples {
        let mut counts = vec![0u64; bins];
        for &x in v {
            let k = (((x - lo) / width) as usize).min(bins - 1);
            counts[k] += 1;
        }
        let mut pts = vec![(lo, 0.0)];
        for (k, &c) in counts.iter().enumerate() {
            let x0 = lo + k as f64 * width;
            pts.push((x0, c as f64));
            pts.push((x0 + width, c as f64));
        }
        pts.push((hi, 0.0));
        series.push(Series {
            name: format!("{name} ({} groups)", v.len()),
            points: pts,
        });
    }
    let axes = Axes::new(title, x_label, "groups", "");
    line_plot(path, &series, &axes, vlines)
        .map_err(|e| CliError::Failed(format!("cannot write {}: {e}", path.display())))
}
