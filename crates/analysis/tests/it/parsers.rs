//! The text parsers never panic, and accept exactly what they document.

use analysis::boxes::{parse_boxes, parse_poses, MAX_SIDE, MIN_SIDE};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn box_parser_never_panics(text in "\\PC{0,40}") {
        let _ = parse_boxes(&text);
    }

    #[test]
    fn box_parser_never_panics_on_near_misses(text in "[0-9x,.eE+\\- ]{0,30}") {
        if let Ok(boxes) = parse_boxes(&text) {
            for b in boxes {
                prop_assert!(b.length.is_finite() && (MIN_SIDE..=MAX_SIDE).contains(&b.length));
                prop_assert!(b.width.is_finite() && (MIN_SIDE..=MAX_SIDE).contains(&b.width));
            }
        }
    }

    #[test]
    fn pose_parser_never_panics(text in "[0-9,;.eE+\\-a-z ]{0,40}") {
        if let Ok(poses) = parse_poses(&text) {
            for p in poses {
                prop_assert!(p.position.is_finite() && p.heading.is_finite());
            }
        }
    }

    #[test]
    fn boxes_round_trip(dims in prop::collection::vec((0.01f64..100.0, 0.01f64..100.0), 1..6)) {
        let text: Vec<String> = dims.iter().map(|(l, w)| format!("{l}x{w}")).collect();
        let parsed = parse_boxes(&text.join(",")).unwrap();
        prop_assert_eq!(parsed.len(), dims.len());
        for (b, (l, w)) in parsed.iter().zip(&dims) {
            prop_assert_eq!(b.length, *l);
            prop_assert_eq!(b.width, *w);
        }
    }
}

#[test]
fn documented_refusals() {
    for bad in [
        "", "1x", "x1", "1x1,", "1x0", "0x1", "-1x1", "1xinf", "1xnan", "1x1e9", "1x1x1", "a x b",
    ] {
        assert!(parse_boxes(bad).is_err(), "`{bad}` was accepted");
    }
    for bad in [
        "", "1,2", "1,2,3,4", "1,2,3;", "a,b,c", "1,2,inf", "1e9,0,0",
    ] {
        assert!(parse_poses(bad).is_err(), "`{bad}` was accepted");
    }
    assert_eq!(
        parse_poses("0,0,90").unwrap()[0].heading,
        std::f64::consts::FRAC_PI_2
    );
}
