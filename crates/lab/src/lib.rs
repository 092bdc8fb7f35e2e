//! cordon laboratory: scenarios, runs, figures and replays.
//!
//! [`scenario`] reads and validates scenario files; [`sim`] runs one; [`tightening`] is the
//! lasso-against-settle experiment; [`figures`] writes publication-quality plots (heat maps
//! of potential slices, line plots, scenes of box arrangements) as SVG or PNG, with an
//! embedded font so PNG text renders on a machine without any system font; [`replay`] writes
//! self-contained HTML replays; [`atomic`] writes every output through a temporary file
//! beside it, all of a command's outputs or none.

#![warn(missing_docs)]

pub mod atomic;
pub mod binding;
pub mod figures;
pub mod replay;
pub mod scenario;
pub mod sim;
pub mod stats;
pub mod tightening;
