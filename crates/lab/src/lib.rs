//! cordon laboratory: figures.
//!
//! [`figures`] writes publication-quality plots (heat maps of potential slices, line plots,
//! scenes of box arrangements) as SVG or PNG, with an embedded font so PNG text renders on a
//! machine without any system font.

#![warn(missing_docs)]

pub mod figures;
pub mod replay;
pub mod scenario;
pub mod sim;
pub mod tightening;
