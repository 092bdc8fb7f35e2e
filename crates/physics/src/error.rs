//! Errors: invalid input when building a world, numerical trouble when stepping it.

use serde::Serialize;

/// Why a world could not be built. Each names the offending field and the reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BuildError {
    /// A parameter is out of its valid range (or not finite).
    #[error("{field}: {reason}")]
    Invalid {
        /// Dotted path of the field, e.g. `bodies[2].floor_friction.kinetic_coeff`.
        field: String,
        /// What is wrong with it.
        reason: String,
    },
}

pub(crate) fn invalid(field: impl Into<String>, reason: impl Into<String>) -> BuildError {
    BuildError::Invalid {
        field: field.into(),
        reason: reason.into(),
    }
}

/// Which simulated thing went wrong.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Entity {
    /// A rigid body, by index.
    Body(usize),
    /// A rope particle: rope index and node index within the rope.
    Particle {
        /// Rope index.
        rope: usize,
        /// Node index, 0 at the rope's start.
        node: usize,
    },
    /// A puller, by index.
    Puller(usize),
}

impl std::fmt::Display for Entity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Entity::Body(i) => write!(f, "body {i}"),
            Entity::Particle { rope, node } => write!(f, "rope {rope} particle {node}"),
            Entity::Puller(i) => write!(f, "puller {i}"),
        }
    }
}

/// Numerical trouble detected at the end of a step. The world's state is left as it was at
/// the end of the failed step (for inspection); stepping it further is not meaningful.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    /// A position or velocity became NaN or infinite.
    #[error("non-finite state of {entity} at t = {time} s")]
    NonFinite {
        /// What went wrong.
        entity: Entity,
        /// Simulated time at the end of the failed step, s.
        time: f64,
    },
    /// A speed exceeded the configured limit ([`crate::SolverParams::max_speed`] or
    /// `max_angular_speed`): the solve is exploding.
    #[error("{entity} exploded at t = {time} s: speed {speed} exceeds {limit}")]
    Exploded {
        /// What went wrong.
        entity: Entity,
        /// Simulated time at the end of the failed step, s.
        time: f64,
        /// The offending speed, m/s (rad/s for an angular speed).
        speed: f64,
        /// The limit, same unit.
        limit: f64,
    },
}
