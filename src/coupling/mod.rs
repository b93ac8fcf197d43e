//! Coupling between the SPH particles and the (future) rigid world.
//!
//! So far only fragment detection exists ([`fragments`]): friends-of-friends clustering of
//! particles on the cell list, written into every snapshot and shared with
//! [`crate::analysis`]. The freeze/wake rules and the conservation ledger of
//! `../shared/DESIGN.md` will use the same fragments to decide which become rigid bodies.

pub mod fragments;

pub use fragments::{
    find_fragments, find_fragments_naive, FragmentError, FragmentOptions, Fragments,
};
