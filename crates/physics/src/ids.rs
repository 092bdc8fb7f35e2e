//! Typed handles of a world's bodies, pullers and ropes.
//!
//! A [`crate::WorldBuilder`] hands one out for each thing it is given; the [`crate::World`]
//! it builds takes them back in its methods, so a puller's handle cannot be passed where a
//! body's is wanted. A handle is the thing's position in the order things of its kind were
//! added (from 0), which is also its index in the [`crate::State`]'s and the
//! [`crate::Model`]'s arrays (`state.body_position[body.index()]`).

use serde::{Deserialize, Serialize};

macro_rules! id {
    ($(#[$doc:meta])* $name:ident, $what:literal) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
        #[serde(transparent)]
        pub struct $name(usize);

        impl $name {
            #[doc = concat!("The ", $what, " added `index`-th (from 0) to its builder.")]
            pub const fn from_index(index: usize) -> Self {
                Self(index)
            }

            #[doc = concat!("Its index in the state's and the model's ", $what, " arrays.")]
            pub const fn index(self) -> usize {
                self.0
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(f, concat!($what, " {}"), self.0)
            }
        }
    };
}

id!(
    /// A rigid body of a world (a box, a robot's chassis).
    BodyId,
    "body"
);
id!(
    /// A puller of a world: a point mass a rope end can be tied to, driven or fixed.
    PullerId,
    "puller"
);
id!(
    /// A rope of a world.
    RopeId,
    "rope"
);
