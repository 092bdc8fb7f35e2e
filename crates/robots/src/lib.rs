//! cordon's robots in the planar world: the B14 and Pioneer models ([`model`]), their sensors
//! ([`sense`]), the drive mapping and the runner ([`rig`]) and the skills run as tasks with
//! their success measured in the world ([`tasks`]). The scenes are scenario files, loaded by
//! `lab::scenario` into a [`Rig`].
//!
//! Controllers live in the `control` crate, which cannot see the world; this crate is the
//! only bridge, and it hands each controller nothing but its own observation.

#![warn(missing_docs)]

pub mod battery;
pub mod metrics;
pub mod model;
pub mod plan;
pub mod rig;
pub mod sense;
pub mod tasks;
pub mod testing;

pub use model::{RobotKind, RobotSpec};
pub use rig::{drive_for, Rig, Robot, RunEnd};
