//! The embedded font: DejaVu Sans (Bitstream Vera license, `assets/fonts/LICENSE`), registered
//! once with plotters' `ab_glyph` text renderer so PNG output needs no system font.

use plotters::style::{register_font, FontStyle};
use std::sync::Once;

/// The font family written to SVG `font-family` and registered for the bitmap renderer.
pub(crate) const FAMILY: &str = "DejaVu Sans, sans-serif";

static DEJAVU_SANS: &[u8] = include_bytes!("../../../../assets/fonts/DejaVuSans.ttf");

static REGISTER: Once = Once::new();

/// Registers the embedded font under [`FAMILY`] and the generic names plotters falls back to.
/// Idempotent and thread-safe.
pub(crate) fn ensure_registered() {
    REGISTER.call_once(|| {
        for name in [FAMILY, "sans-serif", "serif", "monospace", "DejaVu Sans"] {
            // The bytes are a valid TrueType font checked by the tests; a failure here would
            // surface as a font error when drawing text.
            let _ = register_font(name, FontStyle::Normal, DEJAVU_SANS);
        }
    });
}
