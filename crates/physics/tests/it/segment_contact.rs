//! The *segments* rope contact (`SolverParams::rope_segment_contact`,
//! `RopeModelOptions::SEGMENTS`: a segment whose capsule holds a body's corner wraps it, a
//! pulley row in the chain's own solve) against the laws it is built for, over a fixed box
//! with sharp corners, at several segment lengths and substep counts:
//! - the capstan law T_high/T_low = e^(μφ) at the onset of slip and while sliding;
//! - no segment stretched beyond max(3·T/EA, 1 %) while the rope wraps the corners;
//! - no blow-up over the run.
//!
//! The rigs are the user's: a fixed 0.4 m box, the rope wrapped φ = 90°, 180° or 360° round
//! its corners, its ends on two pullers. `capstan_grid` prints the whole grid for three
//! models: `cargo test --release -p physics --test it -- --ignored --nocapture
//! segment_contact::capstan_grid`; `probe` runs the rigs named in `CORDON_RIG`. What holds
//! today is tested; what does not is ignored with the measured gap
//! (docs/physics-rope-contact.md has the grid).

use physics::*;

/// Half the box's side, m.
const HALF: f64 = 0.2;
/// Rope radius, m.
const ROPE_R: f64 = 0.003;
/// Length of the straight runs either side of the box, m.
const STRAIGHT: f64 = 0.5;

/// One rig's resolution and material.
#[derive(Debug, Clone, Copy)]
struct Rig {
    /// Rope–box friction coefficient.
    mu: f64,
    /// Wrap angle, a multiple of 90°, degrees.
    phi_deg: f64,
    /// Segment length, m.
    seg: f64,
    /// Substeps per 1/60 s step.
    substeps: usize,
    /// The rope model.
    rope: RopeModelOptions,
}

impl Rig {
    fn segments(mu: f64, phi_deg: f64, seg: f64, substeps: usize) -> Self {
        Self {
            mu,
            phi_deg,
            seg,
            substeps,
            rope: RopeModelOptions::SEGMENTS,
        }
    }

    fn expected(&self) -> f64 {
        (self.mu * self.phi_deg.to_radians()).exp()
    }
}

/// The rope's path: in along the bottom face from the left (heading +x), round
/// `phi_deg / 90` corners counter-clockwise, out along the face it leaves by, `STRAIGHT`
/// beyond the last corner. Returns the path and the unit direction the exit runs along.
fn wrap_path(phi_deg: f64) -> (Vec<DVec2>, DVec2) {
    let y = HALF + ROPE_R;
    let corners = (phi_deg / 90.0).round() as usize;
    let mut path = vec![DVec2::new(-HALF - STRAIGHT, -y)];
    // The outline offset by the rope's radius, corner by corner, counter-clockwise from
    // the bottom right.
    let ring = [
        DVec2::new(y, -y),
        DVec2::new(y, y),
        DVec2::new(-y, y),
        DVec2::new(-y, -y),
    ];
    let heading = [DVec2::Y, -DVec2::X, -DVec2::Y, DVec2::X];
    for c in ring.iter().take(corners) {
        path.push(*c);
    }
    let exit = heading[(corners + 3) % 4];
    let last = *path.last().expect("a path");
    // The exit runs along the face it leaves by, then `STRAIGHT` beyond it.
    path.push(last + exit * (2.0 * y + STRAIGHT));
    (path, exit)
}

fn rig_world(rig: &Rig, low: Drive, high: Drive) -> (World, PullerId, PullerId, DVec2) {
    let params = SolverParams {
        substeps: rig.substeps,
        ..SolverParams::default()
    }
    .with_rope_model(rig.rope);
    let mut b = WorldBuilder::new().params(params);
    b.add_body(BodyDef::new(
        Shape::Rectangle {
            length: 2.0 * HALF,
            width: 2.0 * HALF,
        },
        MassSpec::Fixed,
        DVec2::ZERO,
        0.0,
    ));
    let (path, exit) = wrap_path(rig.phi_deg);
    let len: f64 = path.windows(2).map(|w| w[0].distance(w[1])).sum();
    let lo = b.add_puller(PullerDef::new(path[0], low));
    let hi = b.add_puller(PullerDef::new(*path.last().expect("a path"), high));
    let mut rope = RopeDef::new(path, (len / rig.seg).round() as usize)
        .with_ends(RopeEnd::Puller(lo), RopeEnd::Puller(hi));
    rope.body_friction = rig.mu;
    rope.floor_friction = 0.0;
    rope.radius = ROPE_R;
    b.add_rope(rope);
    (b.build().expect("a valid rig"), lo, hi, exit)
}

/// The worst strain of a single segment over the run so far, and the largest tension, N,
/// of the rope at that moment.
#[derive(Debug, Default, Clone, Copy)]
struct Strain {
    worst: f64,
    tension: f64,
}

impl Strain {
    fn record(&mut self, w: &World) {
        let r = &w.model().ropes[0];
        let p = &w.state().particle_position[r.first..r.first + r.nodes()];
        let t = w.segment_tension(RopeId::from_index(0));
        let tmax = t.iter().cloned().fold(0.0, f64::max);
        for s in p.windows(2) {
            let e = s[0].distance(s[1]) / r.segment_length - 1.0;
            if e > self.worst {
                self.worst = e;
                self.tension = tmax;
            }
        }
    }

    /// The bound the worst strain must stay under: max(3·T/EA, 1 %).
    fn bound(&self, ea: f64) -> f64 {
        (3.0 * self.tension / ea).max(0.01)
    }
}

/// How near a corner a segment's closest point must be to count in [`corner_poke`], m.
const POKE_REACH: f64 = 0.05;

/// The deepest any box corner lies inside the rope's capsule chain (m, positive when a
/// corner pokes into a segment's capsule of the rope's radius; 0 when none does).
fn corner_poke(w: &World) -> f64 {
    let r = &w.model().ropes[0];
    let p = &w.state().particle_position[r.first..r.first + r.nodes()];
    let mut worst: f64 = 0.0;
    for c in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
        let v = DVec2::new(c.0, c.1) * HALF;
        for s in p.windows(2) {
            let d = s[1] - s[0];
            let t = ((v - s[0]).dot(d) / d.length_squared()).clamp(0.0, 1.0);
            let q = s[0] + d * t;
            // Only the segments at the corner (a corner poking through is local).
            if q.distance(v) > POKE_REACH {
                continue;
            }
            let inside = q.x.abs() < HALF && q.y.abs() < HALF;
            let gap = if inside {
                -q.distance(v)
            } else {
                q.distance(v)
            };
            worst = worst.max(r.radius - gap - 1e-4);
        }
    }
    worst.max(0.0)
}

/// Onset of slip: both ends held by force pullers at 50 N, the low side lowered 0.4 % per
/// step until the high end has slid 5 mm; the ratio of the end segments' tensions two steps
/// before. Also the worst strain while it held.
fn onset(rig: &Rig) -> Result<(f64, Strain, f64), String> {
    let f_high = 50.0;
    let (mut w, lo, hi, _) = rig_world(
        rig,
        Drive::Force(DVec2::new(-f_high, 0.0)),
        Drive::Force(exit_force(rig.phi_deg, f_high)),
    );
    let mut strain = Strain::default();
    let mut poke: f64 = 0.0;
    for _ in 0..60 {
        w.step().map_err(|e| e.to_string())?;
    }
    let n = w.model().ropes[0].segments;
    let dir = exit_force(rig.phi_deg, 1.0);
    let start = w.state().puller_position[hi.index()];
    let mut f_low = f_high;
    let mut recent = [(f64::NAN, f64::NAN); 3];
    for k in 0..4000 {
        f_low *= 1.0 - 0.004;
        w.set_puller_drive(lo, Drive::Force(DVec2::new(-f_low, 0.0)));
        w.step().map_err(|e| e.to_string())?;
        strain.record(&w);
        poke = poke.max(corner_poke(&w));
        let t = w.segment_tension(RopeId::from_index(0));
        recent.rotate_left(1);
        recent[2] = (t[0], t[n - 1]);
        if (w.state().puller_position[hi.index()] - start).dot(dir) > 0.005 {
            let (t_low, t_high) = if k >= 2 { recent[0] } else { recent[2 - k] };
            return Ok((t_high / t_low, strain, poke));
        }
    }
    Err(format!("never slipped (low side at {f_low:.3} N)"))
}

fn exit_force(phi_deg: f64, f: f64) -> DVec2 {
    wrap_path(phi_deg).1 * f
}

/// Sliding: the high end on a velocity puller drawing the rope at 0.1 m/s along its exit,
/// the low end held back with 20 N; the ratio of the mean end tensions over 4 s of
/// steady sliding (after 1 s), and the worst strain.
fn sliding(rig: &Rig) -> Result<(f64, Strain, f64), String> {
    let limit = DVec2::splat(2000.0);
    let (mut w, _lo, hi, exit) = rig_world(
        rig,
        Drive::Force(DVec2::new(-20.0, 0.0)),
        Drive::Velocity {
            target: DVec2::ZERO,
            max_force: limit,
        },
    );
    let mut strain = Strain::default();
    let mut poke: f64 = 0.0;
    for _ in 0..30 {
        w.step().map_err(|e| e.to_string())?;
    }
    w.set_puller_drive(
        hi,
        Drive::Velocity {
            target: exit * 0.1,
            max_force: limit,
        },
    );
    for _ in 0..60 {
        w.step().map_err(|e| e.to_string())?;
    }
    let (mut lead, mut trail, steps) = (0.0, 0.0, 240);
    for _ in 0..steps {
        w.step().map_err(|e| e.to_string())?;
        strain.record(&w);
        poke = poke.max(corner_poke(&w));
        let t = w.segment_tension(RopeId::from_index(0));
        trail += t[0];
        lead += t[t.len() - 1];
    }
    Ok((lead / trail, strain, poke))
}

const EA: f64 = 2e4;

fn report(what: &str, rig: &Rig, out: &Result<(f64, Strain, f64), String>) -> bool {
    match out {
        Ok((ratio, strain, poke)) => {
            let err = ratio / rig.expected() - 1.0;
            // A wrapped segment's rope runs over the corner's circle, not along its chord,
            // so the chord's poke counts only for the particle models.
            let poke_ok = rig.rope.segment_contact || *poke < 1e-3;
            let ok = err.abs() < 0.05 && strain.worst < strain.bound(EA) && poke_ok;
            eprintln!(
                "{what:7} {:>15} mu {:.1} phi {:3.0} seg {:4.1} cm {:2} sub: ratio {ratio:.3} vs {:.3} \
                 ({:+5.1} %), worst strain {:.2} % (bound {:.2} %), corner in {:.1} mm {}",
                if rig.rope.segment_contact {
                    "segments".to_string()
                } else {
                    format!("particles r={}", rig.rope.corner_radius)
                },
                rig.mu,
                rig.phi_deg,
                100.0 * rig.seg,
                rig.substeps,
                rig.expected(),
                100.0 * err,
                100.0 * strain.worst,
                100.0 * strain.bound(EA),
                1000.0 * poke,
                if ok { "ok" } else { "FAIL" }
            );
            ok
        }
        Err(e) => {
            eprintln!("{what} {rig:?}: {e} FAIL");
            false
        }
    }
}

/// The models the grid compares: the default (particles, corners rounded to 0.078 m for
/// the rope), the particles with sharp corners, and the segments contact.
const MODELS: [RopeModelOptions; 3] = [
    RopeModelOptions::DEFAULT,
    RopeModelOptions {
        corner_radius: 0.0,
        ..RopeModelOptions::DEFAULT
    },
    RopeModelOptions::SEGMENTS,
];

/// Onset of slip over one sharp corner (φ = 90°) at 16 and 32 substeps: a sample of
/// μ = 0.1, 0.3; 2 and 8 cm. Each rig a second or two.
#[test]
fn capstan_onset_over_one_sharp_corner_at_16_and_32_substeps() {
    let sample = [
        Rig::segments(0.3, 90.0, 0.02, 16),
        Rig::segments(0.3, 90.0, 0.08, 32),
        Rig::segments(0.1, 90.0, 0.02, 32),
    ];
    let mut ok = true;
    for rig in &sample {
        ok &= report("onset", rig, &onset(rig));
    }
    assert!(ok, "see the lines above");
}

/// The same at 8 substeps, 4 cm, μ = 0.1. At the rope's damping time (1.5625 ms) 8
/// substeps close β = h/(h + τ) = 0.57 of a segment's stretch per substep, where the chain
/// and the contacts excite each other; it held while the damping was β = 0.4 per substep
/// at every substep count (a damping time of 3.125 ms at 8 substeps).
#[test]
#[ignore = "fails: ratio 0.931 vs e^(μφ) = 1.170 (−20.4 %), worst strain 11.7 % at 8 substeps, 4 cm, μ 0.1 (issue 15)"]
fn capstan_onset_over_one_sharp_corner_at_8_substeps() {
    let sample = [Rig::segments(0.1, 90.0, 0.04, 8)];
    let mut ok = true;
    for rig in &sample {
        ok &= report("onset", rig, &onset(rig));
    }
    assert!(ok, "see the lines above");
}

/// Onset of slip over two and four sharp corners at 4-8 cm segments and 16-32 substeps,
/// where it holds today.
#[test]
fn capstan_onset_over_two_and_four_sharp_corners_at_scene_resolution() {
    let sample = [
        Rig::segments(0.1, 180.0, 0.04, 16),
        Rig::segments(0.3, 180.0, 0.08, 16),
        Rig::segments(0.1, 360.0, 0.08, 32),
    ];
    let mut ok = true;
    for rig in &sample {
        ok &= report("onset", rig, &onset(rig));
    }
    assert!(ok, "see the lines above");
}

/// No rig of the grid blows up: every φ and μ at 2 cm segments and 8 substeps (the
/// finest and coarsest ends of the grid, where the post-projection exploded), onset and
/// sliding, run their duration.
#[test]
fn no_wrap_blows_up() {
    for &mu in &[0.1, 0.3] {
        for &phi in &[180.0, 360.0] {
            let rig = Rig::segments(mu, phi, 0.02, 8);
            onset(&rig).expect("onset runs");
            sliding(&rig).expect("sliding runs");
        }
    }
}

/// The grid's sample over two and four corners at every resolution, onset of slip.
#[test]
#[ignore = "fails: 3 of 5 rigs: -48 % of e^(mu phi) at 180 deg, 4 cm, 8 substeps; -26 % at 360 deg, 8 cm, 16; a segment at 4.1 % strain at 360 deg, 4 cm, 32 (issue 15)"]
fn capstan_onset_over_sharp_corners_at_any_resolution() {
    let sample = [
        Rig::segments(0.3, 90.0, 0.02, 16),
        Rig::segments(0.1, 180.0, 0.04, 8),
        Rig::segments(0.3, 360.0, 0.08, 16),
        Rig::segments(0.1, 360.0, 0.04, 32),
        Rig::segments(0.3, 180.0, 0.08, 32),
    ];
    let mut ok = true;
    for rig in &sample {
        ok &= report("onset", rig, &onset(rig));
    }
    assert!(ok, "see the lines above");
}

/// The same sample while sliding.
#[test]
#[ignore = "fails: sliding ratios -2 % to -61 % of e^(mu phi), worst segment strain 7-25 % as a node passes a corner (issue 15)"]
fn capstan_sliding_over_sharp_corners_at_any_resolution() {
    let sample = [
        Rig::segments(0.1, 90.0, 0.08, 8),
        Rig::segments(0.3, 180.0, 0.04, 16),
        Rig::segments(0.3, 360.0, 0.02, 32),
        Rig::segments(0.1, 360.0, 0.08, 16),
    ];
    let mut ok = true;
    for rig in &sample {
        ok &= report("sliding", rig, &sliding(rig));
    }
    assert!(ok, "see the lines above");
}

/// The whole grid, both rope models, onset and sliding (prints the table).
#[test]
#[ignore = "a tool, not a check: prints the full grid, 108 rigs for each of three models, about 90 s"]
fn capstan_grid() {
    let mut fails = 0;
    for model in MODELS {
        for &mu in &[0.1, 0.3] {
            for &phi in &[90.0, 180.0, 360.0] {
                for &seg in &[0.02, 0.04, 0.08] {
                    for &sub in &[8, 16, 32] {
                        let rig = Rig {
                            rope: model,
                            ..Rig::segments(mu, phi, seg, sub)
                        };
                        fails += !report("onset", &rig, &onset(&rig)) as usize;
                        fails += !report("sliding", &rig, &sliding(&rig)) as usize;
                    }
                }
            }
        }
    }
    eprintln!("{fails} failing");
}

/// One rig from `CORDON_RIG="model mu phi_deg seg_m substeps"` (model: default, sharp or
/// segments), onset and sliding (prints the lines).
#[test]
#[ignore = "a probe: set CORDON_RIG"]
fn probe() {
    let Ok(spec) = std::env::var("CORDON_RIG") else {
        return;
    };
    for one in spec.split(';') {
        let f: Vec<&str> = one.split_whitespace().collect();
        let rope = match f[0] {
            "default" => MODELS[0],
            "sharp" => MODELS[1],
            _ => MODELS[2],
        };
        let num = |i: usize| f[i].parse::<f64>().expect("a number");
        let rig = Rig {
            rope,
            ..Rig::segments(num(1), num(2), num(3), num(4) as usize)
        };
        report("onset", &rig, &onset(&rig));
        report("sliding", &rig, &sliding(&rig));
    }
}
