//! The wrapping potential of Donald, Gariepy and Rus, section 3.
//!
//! A taut rope around a group of boxes pulls them to shorten the perimeter of their convex
//! hull, so that perimeter is the potential the binding minimises. This crate computes it:
//! - [`two_box`]: the paper's two-box contact parametrisation (p, θ), arrangement classes and
//!   their closed forms, the census of classes, and the two-box local minima;
//! - [`boxes`]: box dimensions and arrangements of N boxes, with validation;
//! - [`enumerate`]: Analyze-Config (Figure 5) for N boxes, exhaustive and parallel;
//! - [`settle`]: descent of the potential from a start arrangement (the "simulation path");
//! - [`slice`](mod@slice): two-dimensional slices of the three-box potential (Figures 6-8);
//! - [`contact`]: contact classification of arrangements (flush or jammed).
//!
//! Units: metres and radians inside; degrees only in the `_deg` fields of reports.

#![warn(missing_docs)]

pub mod boxes;
pub mod contact;
pub mod enumerate;
pub mod settle;
pub mod slice;
pub mod two_box;
