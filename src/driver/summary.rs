//! `summary.json`: the figures of a finished run ([`RunSummary`]) and the step that limited it
//! most ([`DtLimiter`]).

use super::{HandoverSummary, RigidSummary};
use crate::sim::{Energy, StageTimers};
use serde::Serialize;
use std::collections::BTreeMap;

/// The figures of a finished run, written as `summary.json`.
#[derive(Clone, Debug, Serialize)]
pub struct RunSummary {
    /// Deck file.
    pub deck: String,
    /// Run name.
    pub name: String,
    /// Spatial dimension.
    pub dimension: usize,
    /// Particle count.
    pub particles: usize,
    /// Steps taken.
    pub steps: u64,
    /// Simulated end time reached, s.
    pub end_time_s: f64,
    /// Wall time of the step loop, s.
    pub wall_s: f64,
    /// particles × steps / wall_s.
    pub particle_steps_per_s: f64,
    /// (E_end − E_0) / |E_0|, total (kinetic + internal) energy.
    pub energy_rel_error: f64,
    /// |P_end − P_0|, kg m/s (per unit area in 1D, per unit length in 2D).
    pub momentum_abs_error: f64,
    /// Steps limited by each criterion.
    pub dt_limiter_counts: BTreeMap<String, u64>,
    /// The smallest particle-limited step of the run and what set it.
    pub dt_min: Option<DtLimiter>,
    /// Initial energy budget.
    pub energy_initial: Energy,
    /// Final energy budget.
    pub energy_final: Energy,
    /// Σ m v at t = 0.
    pub momentum_initial: Vec<f64>,
    /// Σ m v at the end.
    pub momentum_final: Vec<f64>,
    /// Wall time per stage, s.
    pub stage_wall_s: StageTimers,
    /// Threads used.
    pub threads: usize,
    /// Snapshots written.
    pub snapshots: usize,
    /// The error that stopped the run, if any.
    pub error: Option<String>,
    /// True when SIGINT/SIGTERM stopped the run (a checkpoint was written).
    pub interrupted: bool,
    /// The checkpoint this run continued from, if any.
    pub restarted_from: Option<String>,
    /// Strength model of each material that has one (`elastic_plastic`, `johnson_cook`, `elastic`).
    pub strength: BTreeMap<String, String>,
    /// Damage model of each material that has one.
    pub damage: BTreeMap<String, String>,
    /// Artificial stress (ε, n), when on.
    pub artificial_stress: Option<(f64, f64)>,
    /// Kernel-gradient correction of the velocity gradient.
    pub corrected_gradient: bool,
    /// Output directory, if outputs were written.
    pub out_dir: Option<String>,
    /// Rigid bodies and wakes (absent without rigid matter).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rigid: Option<RigidSummary>,
    /// Freezes, wakes, rigid-only steps and ledger drifts (absent without `[handover]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub handover: Option<HandoverSummary>,
    /// Σ over SPH steps of the particles stepped (this process and the run it restarted).
    pub sph_particle_steps: u64,
    /// Builds of the Verlet neighbour list by this process ([`crate::sph::verlet`]): the steps
    /// that searched and sorted, against `steps` that only filtered.
    pub neighbour_builds: u64,
}

/// A time step and the particle, material and criterion that set it.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct DtLimiter {
    /// The step, s.
    pub dt_s: f64,
    /// Criterion (`cfl`, `viscosity`, `acceleration`).
    pub criterion: String,
    /// Particle id.
    pub particle: u64,
    /// Material name.
    pub material: String,
    /// Simulated time of the step, s.
    pub time_s: f64,
}
