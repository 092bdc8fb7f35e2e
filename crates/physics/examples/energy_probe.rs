//! Where an undriven rope's energy comes from (issue 15): the rig of `tests/stability.rs`'s
//! `an_undriven_stretched_rope_never_gains_energy_and_never_trips_the_check` (a 2 m path
//! bent 90°, a rope 1 % shorter held by two fixed anchors, a frictionless floor, 5 s), run
//! under variants of the solver, printing one JSON line per variant: the energy at the
//! start, J, the largest rise of kinetic + elastic energy in one step, J, when, and which
//! of the two terms rose.
//!
//! `cargo run --release -p physics --example energy_probe [SEGMENT_M ...]`

use physics::*;

/// Kinetic energy, J, and the segments' elastic energy ½·(EA/L)·(ℓ − L)², J.
fn energies(w: &World) -> (f64, f64) {
    (
        w.kinetic_energy(),
        w.rope_elastic_energy(RopeId::from_index(0)),
    )
}

fn rig(seg: f64, params: SolverParams) -> World {
    let mut b = WorldBuilder::new().params(params);
    let path = vec![DVec2::ZERO, DVec2::new(1.0, 0.0), DVec2::new(1.0, 1.0)];
    let n = (2.0 / seg).round() as usize;
    let pa = b.add_puller(PullerDef::new(path[0], Drive::Fixed));
    let pb = b.add_puller(PullerDef::new(path[2], Drive::Fixed));
    let mut r = RopeDef::new(path, n).with_ends(RopeEnd::Puller(pa), RopeEnd::Puller(pb));
    r.length = Some(2.0 / 1.01);
    r.floor_friction = 0.0;
    b.add_rope(r);
    b.build().expect("a valid rig")
}

fn main() {
    let segs: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().expect("a segment length in m"))
        .collect();
    let segs = if segs.is_empty() {
        vec![0.01, 0.02, 0.04, 0.1]
    } else {
        segs
    };
    let d = SolverParams::default();
    let variants: Vec<(&str, SolverParams)> = vec![
        ("defaults", d),
        (
            "drift sweep on",
            SolverParams {
                rope_drift_projection: true,
                ..d
            },
        ),
        ("64 substeps", SolverParams { substeps: 64, ..d }),
        (
            "damping time 4.17 ms",
            SolverParams {
                rope_damping_time: 1.0 / 240.0,
                ..d
            },
        ),
        (
            "no damping",
            SolverParams {
                rope_damping_time: 0.0,
                ..d
            },
        ),
        (
            "segment contact",
            d.with_rope_model(RopeModelOptions::SEGMENTS),
        ),
        (
            "friction outside the solve",
            d.with_rope_model(RopeModelOptions::OUTSIDE_FRICTION),
        ),
    ];
    for &seg in &segs {
        for (name, params) in &variants {
            let mut w = rig(seg, *params);
            let (k0, e0) = energies(&w);
            let (mut k, mut e) = (k0, e0);
            let mut worst = (0.0f64, 0usize, 0.0f64, 0.0f64);
            let mut error = None;
            let mut lowest = k0 + e0;
            for step in 0..300 {
                if let Err(err) = w.step() {
                    error = Some(err.to_string());
                    break;
                }
                let (k1, e1) = energies(&w);
                let rise = (k1 + e1) - (k + e);
                if rise > worst.0 {
                    worst = (rise, step, k1 - k, e1 - e);
                }
                lowest = lowest.min(k1 + e1);
                (k, e) = (k1, e1);
            }
            println!(
                "{{\"segment_m\": {seg}, \"variant\": \"{name}\", \"energy_start_j\": {:.6}, \
                 \"energy_lowest_j\": {lowest:.6}, \"energy_end_j\": {:.6}, \
                 \"largest_rise_j\": {:.6}, \"rise_step\": {}, \"rise_kinetic_j\": {:.6}, \
                 \"rise_elastic_j\": {:.6}, \"error\": {}}}",
                k0 + e0,
                k + e,
                worst.0,
                worst.1,
                worst.2,
                worst.3,
                error.map_or("null".to_string(), |e| format!("\"{e}\""))
            );
        }
    }
}
