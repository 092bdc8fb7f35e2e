//! The potential descent: monotone, non-overlapping, ending in contact.

use analysis::boxes::{parse_boxes, parse_poses};
use analysis::contact::{sat_gap, MinimumKind};
use analysis::settle::{settle, SettleError, SettleOptions};
use geom::Pose;

fn poses_of(r: &analysis::settle::Settled) -> Vec<Pose> {
    r.final_poses.clone()
}

#[test]
fn two_boxes_with_a_gap_close_it_and_end_flush() {
    let b = parse_boxes("1.0x0.5,1.0x0.5").unwrap();
    let start = parse_poses("0,0,0;0.1,0.9,0").unwrap();
    let r = settle(&b, &start, &SettleOptions::default()).unwrap();
    assert!(r.converged);
    let p = poses_of(&r);
    let gap = sat_gap(&b[0].corners(&p[0]), &b[1].corners(&p[1]));
    assert!(gap.abs() < 1e-6, "gap {gap}");
    // Two equal boxes stacked flush and aligned: hull is a 1 × 1 square.
    assert!(
        (r.final_state.perimeter - 4.0).abs() < 1e-3,
        "{}",
        r.final_state.perimeter
    );
    assert_eq!(r.kind, MinimumKind::Flush);
}

#[test]
fn the_path_never_goes_up_and_never_overlaps() {
    let b = parse_boxes("1.0x0.5,0.8x0.4,0.6x0.6").unwrap();
    let start = parse_poses("0,0,0;-0.3,0.9,25;1.1,-0.2,70").unwrap();
    let r = settle(&b, &start, &SettleOptions::default()).unwrap();
    for w in r.path.windows(2) {
        assert!(w[1].perimeter <= w[0].perimeter, "perimeter rose");
    }
    assert!(r.final_state.perimeter < r.path[0].perimeter - 0.5);
    let p = poses_of(&r);
    for i in 0..3 {
        for j in i + 1..3 {
            let g = sat_gap(&b[i].corners(&p[i]), &b[j].corners(&p[j]));
            assert!(g > -1e-9, "boxes {i},{j} overlap by {}", -g);
        }
    }
    assert_eq!(r.final_state.poses[0].x, 0.0, "box 1 is held");
}

#[test]
fn an_overlapping_start_is_refused() {
    let b = parse_boxes("1.0x0.5,1.0x0.5").unwrap();
    let start = parse_poses("0,0,0;0.2,0.1,0").unwrap();
    assert!(matches!(
        settle(&b, &start, &SettleOptions::default()),
        Err(SettleError::Overlap { a: 1, b: 2, .. })
    ));
}
