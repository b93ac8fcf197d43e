//! The SPH solver for active particles: data, kernel, neighbours, equations, time step, integrator.
pub mod equations;
pub mod fracture;
pub mod integrator;
pub mod kernel;
pub mod neighbors;
pub mod pairs;
pub mod particles;
pub mod solid;
pub mod stress;
pub mod timestep;
pub mod verlet;
pub mod viscosity;

pub use kernel::Kernel;
pub use particles::{Particles, Vector};
