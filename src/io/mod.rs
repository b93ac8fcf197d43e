//! Files: atomic writes, HDF5 snapshots.
pub mod atomic;
pub mod snapshot;
