//! The SPH solver for active particles: data, kernel, neighbours, equations, time step, integrator.
pub mod compatible;
pub mod conductivity;
pub mod equations;
pub mod fracture;
pub mod gradient;
pub mod integrator;
pub mod kernel;
pub mod neighbors;
pub mod pairs;
pub mod particles;
pub mod solid;
pub mod solid_pairs;
pub mod stress;
pub mod switches;
pub mod timestep;
pub mod verlet;
pub mod viscosity;
pub mod walls;

pub use kernel::Kernel;

/// The shortest range a cheap per-particle pass (a kick, an EOS call, a stress update) is split
/// at across threads: below it the pass runs on the calling thread, since waking another thread
/// costs about as much as a few thousand such particles (two threads were no faster than one
/// on MAGI Figure 5 while every pass was split: `validation/magi/README.md`). Pair loops and
/// the neighbour search split by their own chunks.
pub const PAR_MIN_LEN: usize = 4096;
pub use particles::{Particles, Vector};
