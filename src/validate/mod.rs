//! Validation: exact solutions and comparators.
pub mod exact;
