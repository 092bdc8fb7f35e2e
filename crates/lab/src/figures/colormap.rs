//! A viridis-like perceptual colour map: nine viridis anchor colours interpolated in the
//! Oklab colour space, tabulated once.

use std::sync::OnceLock;

/// The rope's tension colours, slack (0) to the top of the scale: the plasma map without
/// its palest end, which would vanish on a light floor. The replay page uses the same stops
/// (`TENSION_STOPS` in `replay/viewer.js`; a test keeps the two equal).
pub const TENSION_STOPS: [(u8, u8, u8); 5] = [
    (13, 8, 135),
    (106, 0, 168),
    (177, 42, 144),
    (225, 100, 98),
    (246, 150, 40),
];

/// The colour of a tension `t_n` (N) on a scale from 0 to `max_n` (N; values beyond it take
/// the top colour), interpolated linearly in sRGB between [`TENSION_STOPS`] as the replay
/// page does.
pub fn tension_colour(t_n: f64, max_n: f64) -> (u8, u8, u8) {
    let u = if max_n > 0.0 && t_n.is_finite() {
        (t_n / max_n).clamp(0.0, 1.0)
    } else {
        0.0
    } * (TENSION_STOPS.len() - 1) as f64;
    let i = (u.floor() as usize).min(TENSION_STOPS.len() - 2);
    let (a, b, f) = (TENSION_STOPS[i], TENSION_STOPS[i + 1], u - i as f64);
    let mix = |x: u8, y: u8| (x as f64 + (y as f64 - x as f64) * f).round() as u8;
    (mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Grey used for cells without data.
pub(crate) const NO_DATA: (u8, u8, u8) = (200, 200, 200);

/// Viridis at t = 0, 1/8, ..., 1 (sRGB).
const ANCHORS: [(u8, u8, u8); 9] = [
    (0x44, 0x01, 0x54),
    (0x47, 0x2d, 0x7b),
    (0x3b, 0x52, 0x8b),
    (0x2c, 0x72, 0x8e),
    (0x21, 0x91, 0x8c),
    (0x28, 0xae, 0x80),
    (0x5e, 0xc9, 0x62),
    (0xad, 0xdc, 0x30),
    (0xfd, 0xe7, 0x25),
];

const LUT_SIZE: usize = 1024;

fn lut() -> &'static [(u8, u8, u8)] {
    static LUT: OnceLock<Vec<(u8, u8, u8)>> = OnceLock::new();
    LUT.get_or_init(|| {
        let labs: Vec<[f64; 3]> = ANCHORS.iter().map(|&c| srgb_to_oklab(c)).collect();
        (0..LUT_SIZE)
            .map(|i| {
                let t = i as f64 / (LUT_SIZE - 1) as f64 * (labs.len() - 1) as f64;
                let k = (t.floor() as usize).min(labs.len() - 2);
                let f = t - k as f64;
                let (a, b) = (labs[k], labs[k + 1]);
                oklab_to_srgb([
                    a[0] + (b[0] - a[0]) * f,
                    a[1] + (b[1] - a[1]) * f,
                    a[2] + (b[2] - a[2]) * f,
                ])
            })
            .collect()
    })
}

/// The colour of `t` in `[0, 1]` (clamped) on the viridis-like map, dark purple at 0 through
/// teal to yellow at 1, as sRGB. NaN gives the light grey used for "no data".
pub fn viridis(t: f64) -> (u8, u8, u8) {
    if t.is_nan() {
        return NO_DATA;
    }
    let lut = lut();
    let i = (t.clamp(0.0, 1.0) * (LUT_SIZE - 1) as f64).round() as usize;
    lut[i]
}

fn to_linear(c: u8) -> f64 {
    let c = c as f64 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn from_linear(c: f64) -> u8 {
    let c = c.clamp(0.0, 1.0);
    let s = if c <= 0.0031308 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0).round().clamp(0.0, 255.0) as u8
}

fn srgb_to_oklab((r, g, b): (u8, u8, u8)) -> [f64; 3] {
    let (r, g, b) = (to_linear(r), to_linear(g), to_linear(b));
    let l = (0.412_221_470_8 * r + 0.536_332_536_3 * g + 0.051_445_992_9 * b).cbrt();
    let m = (0.211_903_498_2 * r + 0.680_699_545_1 * g + 0.107_396_956_6 * b).cbrt();
    let s = (0.088_302_461_9 * r + 0.281_718_837_6 * g + 0.629_978_700_5 * b).cbrt();
    [
        0.210_454_255_3 * l + 0.793_617_785_0 * m - 0.004_072_046_8 * s,
        1.977_998_495_1 * l - 2.428_592_205_0 * m + 0.450_593_709_9 * s,
        0.025_904_037_1 * l + 0.782_771_766_2 * m - 0.808_675_766_0 * s,
    ]
}

fn oklab_to_srgb([lum, a, b]: [f64; 3]) -> (u8, u8, u8) {
    let l = lum + 0.396_337_777_4 * a + 0.215_803_757_3 * b;
    let m = lum - 0.105_561_345_8 * a - 0.063_854_172_8 * b;
    let s = lum - 0.089_484_177_5 * a - 1.291_485_548_0 * b;
    let (l, m, s) = (l * l * l, m * m * m, s * s * s);
    (
        from_linear(4.076_741_662_1 * l - 3.307_711_591_3 * m + 0.230_969_929_2 * s),
        from_linear(-1.268_438_004_6 * l + 2.609_757_401_1 * m - 0.341_319_396_5 * s),
        from_linear(-0.004_196_086_3 * l - 0.703_418_614_7 * m + 1.707_614_701_0 * s),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn anchors_round_trip_and_ends() {
        for &c in &ANCHORS {
            let back = oklab_to_srgb(srgb_to_oklab(c));
            assert!((back.0 as i32 - c.0 as i32).abs() <= 1, "{c:?} -> {back:?}");
            assert!((back.1 as i32 - c.1 as i32).abs() <= 1, "{c:?} -> {back:?}");
            assert!((back.2 as i32 - c.2 as i32).abs() <= 1, "{c:?} -> {back:?}");
        }
        let near = |a: (u8, u8, u8), b: (u8, u8, u8)| {
            (a.0 as i32 - b.0 as i32).abs() <= 1
                && (a.1 as i32 - b.1 as i32).abs() <= 1
                && (a.2 as i32 - b.2 as i32).abs() <= 1
        };
        assert!(near(viridis(0.0), ANCHORS[0]));
        assert!(near(viridis(1.0), ANCHORS[8]));
        assert!(near(viridis(0.5), ANCHORS[4]));
        assert_eq!(viridis(f64::NAN), NO_DATA);
    }

    #[test]
    fn lightness_increases() {
        let mut prev = -1.0;
        for i in 0..=100 {
            let l = srgb_to_oklab(viridis(i as f64 / 100.0))[0];
            assert!(l > prev - 1e-3, "lightness not monotone at {i}");
            prev = l;
        }
    }
}
