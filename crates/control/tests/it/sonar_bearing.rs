//! `signals::nearest_echo_bearing` on arbitrary sonar rings: it never panics, answers `None`
//! exactly when nothing echoes, and otherwise points in (−π, π] no further from the nearest
//! transducer than the echoes within the band reach.

use control::signals::nearest_echo_bearing;
use control::Observation;
use proptest::prelude::*;
use std::f64::consts::{PI, TAU};

fn ring() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(
        prop_oneof![
            3 => 0.0..5.0f64,
            1 => Just(f64::INFINITY),
        ],
        1..24,
    )
}

proptest! {
    #[test]
    fn the_bearing_is_none_only_without_echoes_and_points_near_the_nearest(
        sonar in ring(),
        band in 0.0..1.0f64,
    ) {
        let obs = Observation { sonar_m: sonar.clone(), ..Default::default() };
        let bearing = nearest_echo_bearing(&obs, band);
        let nearest = sonar
            .iter()
            .enumerate()
            .filter(|(_, r)| r.is_finite())
            .min_by(|a, b| a.1.total_cmp(b.1));
        match (bearing, nearest) {
            (None, None) => {}
            (Some(b), Some((k, _))) => {
                prop_assert!(b.is_finite() && b > -PI - 1e-12 && b <= PI + 1e-12, "{b}");
                // The mean of a run of neighbours round the nearest transducer, each within
                // the band of it: at most (run − 1)/2 transducer spacings from the nearest,
                // and the run is no longer than the transducers within the band. A lone
                // echo in its band is aimed at exactly.
                let r0 = sonar[k];
                let step = TAU / sonar.len() as f64;
                let in_band = sonar.iter().filter(|&&r| r <= r0 + band).count();
                let off = ((b - k as f64 * step + PI).rem_euclid(TAU) - PI).abs();
                prop_assert!(
                    off <= (in_band as f64 - 1.0) / 2.0 * step + 1e-9,
                    "{off} rad off with {in_band} in the band"
                );
            }
            (b, n) => prop_assert!(false, "bearing {b:?} with nearest {n:?}"),
        }
    }
}
