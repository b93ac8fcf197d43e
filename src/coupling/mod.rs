//! Coupling between the SPH particles and the rigid world.
//!
//! - [`rigid_side`]: [`RigidSide`], the rigid-side package of the step: the rapier world with
//!   its rings and the satellite's components ([`bodies`]), the frozen store, the freeze and
//!   wake rules of debris and event-driven rigid-only time; [`handover`]: the settings, events
//!   and counters of those rules.
//! - [`fragments`]: friends-of-friends clustering of particles on the cell list, written into
//!   every snapshot and shared with [`crate::analysis`] and the freeze rule.
//! - [`wake`]: the wake rule (rigid → SPH; `docs/architecture.md`): contact prediction, the
//!   wake speed, and the lattice patch a component wakes into; [`components`]: a satellite's
//!   dormant components woken by it.
//! - [`boundary`]: the boundary particles that attach a patch to its rigid body (body motion
//!   imposed on them; their SPH forces summed into the body's wrench).
//! - [`freeze`]: the rigid fit of a fragment's particles and its collider (SPH → rigid);
//!   [`frozen`]: a frozen fragment's particles stored in its body frame, and woken again;
//!   [`toi`]: time of impact between bodies; [`ledger`]: the conservation ledger.

pub mod bodies;
pub mod boundary;
pub mod components;
pub mod error;
pub mod fragments;
pub mod freeze;
pub mod frozen;
pub mod handover;
pub mod ledger;
pub mod rigid_side;
pub mod toi;
pub mod wake;

pub use bodies::{Bodies, BodyRows};
pub use boundary::BoundarySet;
pub use components::{Components, CouplingLink, LinkWake, WakeEvent};
pub use error::CouplingError;
pub use fragments::{
    find_fragments, find_fragments_naive, FragmentError, FragmentOptions, Fragments,
};
pub use handover::{EventKind, HandoverEvent, HandoverOptions, HandoverStats};
pub use rigid_side::{NotFinal, RigidSide};
pub use wake::{yield_wake_speed, WakeOptions};
