//! Corners at the end of a face seen nearly edge-on: generated scenes put Ben where one face
//! of the box nearest Bonnie lies at 8-12° to his rays, its returns 7-11 cm apart.

use control::perception::{ben_target, perceive};
use control::{Observation, Scan};

/// A scan from the origin (x ahead, y left) of the axis-aligned rectangle
/// `[x0, x1] × [y0, y1]`, 0.5° between rays across 270°, each range perturbed by a fixed
/// pseudo-random error of at most `noise_m`, m (reported as the scan's σ).
fn scan_of_rect(x0: f64, x1: f64, y0: f64, y1: f64, noise_m: f64) -> Scan {
    let step = 0.5f64.to_radians();
    let n = 541;
    let start = -0.5 * step * (n - 1) as f64;
    let mut ranges = Vec::with_capacity(n);
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    for k in 0..n {
        let a = start + k as f64 * step;
        let d = [a.cos(), a.sin()];
        let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
        for (lo, hi, di) in [(x0, x1, d[0]), (y0, y1, d[1])] {
            if di.abs() < 1e-12 {
                if !(lo..=hi).contains(&0.0) {
                    t0 = f64::INFINITY;
                }
                continue;
            }
            let (a1, a2) = (lo / di, hi / di);
            t0 = t0.max(a1.min(a2));
            t1 = t1.min(a1.max(a2));
        }
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        let u = (state >> 11) as f64 / (1u64 << 53) as f64;
        ranges.push(if t0 <= t1 && t0 > 0.0 {
            t0 + noise_m * (2.0 * u - 1.0)
        } else {
            f64::INFINITY
        });
    }
    Scan {
        start_rad: start,
        step_rad: step,
        marker: vec![0; n],
        ranges_m: ranges,
        noise_m,
    }
}

/// The near face x = 1.2 m faces the scanner; the side face y = −0.215 m runs away from it
/// at 10.1° to the rays at the corner, 6.1° at its far end (returns 7-14 cm apart). The
/// corner (1.2, −0.215) is found, its bisector pointing back towards the scanner's side, and
/// with the rope lying there it is Ben's target. (This synthetic face keeps enough returns
/// by the corner under the former fixed jump of max(8 cm, 4·r·Δφ) too; the scene where that
/// rule lost the corner, generated seed 6, binds since the adaptive rule.)
#[test]
fn a_corner_at_the_end_of_a_face_seen_edge_on_is_found() {
    let scan = scan_of_rect(1.2, 2.0, -0.5, -0.215, 0.01);
    let p = perceive(&scan);
    let corner = p
        .corners
        .iter()
        .find(|c| (c.at[0] - 1.2).hypot(c.at[1] + 0.215) < 0.03)
        .unwrap_or_else(|| panic!("no corner at (1.2, -0.215): {:?}", p.corners));
    // Out of the box: towards −x and +y.
    assert!(corner.out[0] < -0.5 && corner.out[1] > 0.5, "{corner:?}");
    let obs = Observation {
        scan: Some(scan),
        rope_seen_m: vec![[1.17, -0.19], [1.5, -0.19]],
        rope_noise_m: 0.01,
        ..Default::default()
    };
    let (target, partner_seen) = ben_target(&obs, 1).expect("a target");
    assert!(!partner_seen);
    assert!(
        (target.at[0] - 1.2).hypot(target.at[1] + 0.215) < 0.03,
        "{target:?}"
    );
}
