//! Geometry on the ground floor: shapes and axes ([`shape`]), where a point lies in a shape
//! ([`region`]) and the particle lattice of a shape ([`lattice`]). It depends on nothing but
//! [`crate::units`]; [`crate::deck`] lays its bodies with it and [`crate::coupling`] its woken
//! satellite components, so that neither imports the other.

pub mod lattice;
pub mod region;
pub mod shape;

pub use lattice::Lattice;
pub use region::{classify, Region};
pub use shape::{bounds, check, Axis, Shape};
