//! The handover rules' settings and records (deck `[handover]`, `summary.json`'s
//! `handover`): [`HandoverOptions`], the events and counters of freezes and wakes, and the state
//! of the frozen store that a checkpoint carries. The rules themselves are the rigid side's
//! ([`super::rigid_side`], module doc there).

use super::frozen::FrozenFragment;
use super::ledger::LedgerRow;
use crate::sim::Simulation;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Settings of the handover (deck `[handover]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandoverOptions {
    /// Freeze criteria must hold this long, s. Default 0.5 µs (≈ 50 SPH steps at 0.1 mm).
    pub dwell: f64,
    /// SPH steps between freeze checks. Default 10.
    pub check_every: u64,
    /// Isolation margin beyond 2h, m; `None`: the particle's own h (isolation at 3h).
    pub isolation_margin: Option<f64>,
    /// Relative rigidity tolerance (of |V|). Default 0.005: a fragment frozen with a non-rigid
    /// spread of 5 % of 7 km/s stops spreading for the whole flight (the two-plates check lost
    /// 39 % of the rear plate's moving mass at 0.05; validation/handover/README.md).
    pub rigid_tolerance: f64,
    /// Absolute rigidity floor, m/s. Default 2 m/s.
    pub rigid_floor: f64,
    /// Wake speed of frozen fragments, m/s; `None`: per fragment, the smallest Y/(ρ0 c0) of
    /// its materials (0 when one has no yield stress).
    pub wake_speed: Option<f64>,
    /// Look-ahead of the wake predictions in SPH steps. Default 5.
    pub lookahead_steps: f64,
    /// Smallest fragment that freezes, particles. Default 1 (every piece, so that no debris
    /// particle keeps the SPH solver running).
    pub min_particles: usize,
    /// Largest rotation of any body in one rigid-only step in 3D, rad. Default 0.1.
    pub max_rotation: f64,
    /// Friction coefficient of frozen fragments' colliders. Default 0.5.
    pub friction: f64,
    /// Restitution of frozen fragments' colliders. Default 0.
    pub restitution: f64,
    /// Radius of the patch a frozen fragment wakes about the contact point, m (module doc,
    /// **Patches**); `None` (default): it wakes whole.
    pub wake_radius: Option<f64>,
}

impl Default for HandoverOptions {
    fn default() -> Self {
        HandoverOptions {
            dwell: 0.5e-6,
            check_every: 10,
            isolation_margin: None,
            rigid_tolerance: 0.005,
            rigid_floor: 2.0,
            wake_speed: None,
            lookahead_steps: 5.0,
            min_particles: 1,
            max_rotation: 0.1,
            friction: 0.5,
            restitution: 0.0,
            wake_radius: None,
        }
    }
}

/// What happened to a fragment (written as its [`name`](EventKind::name) in `summary.json`
/// and in checkpoints).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    /// It froze into a rigid body of its own (rules 1–4″).
    Freeze,
    /// A patch held by rings froze onto its holders' bodies (rule 5).
    AttachedFreeze,
    /// It woke whole.
    Wake,
    /// A patch of it woke about a contact point; the rest froze again (**Patches**).
    PatchWake,
}

impl EventKind {
    /// Every kind.
    pub const ALL: [EventKind; 4] = [
        EventKind::Freeze,
        EventKind::AttachedFreeze,
        EventKind::Wake,
        EventKind::PatchWake,
    ];

    /// Lower-case name, as in `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Freeze => "freeze",
            EventKind::AttachedFreeze => "attached_freeze",
            EventKind::Wake => "wake",
            EventKind::PatchWake => "patch_wake",
        }
    }
}

crate::sim::limiter::serde_by_name!(EventKind, "a handover event kind");

/// What happened to a fragment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HandoverEvent {
    /// Freeze or wake, and how.
    pub kind: EventKind,
    /// Simulated time, s.
    pub time: f64,
    /// SPH steps so far.
    pub step: u64,
    /// The rigid body (index).
    pub body: usize,
    /// Its particles.
    pub particles: usize,
    /// Its mass, kg.
    pub mass: f64,
    /// Its speed, m/s.
    pub speed: f64,
    /// At a wake: the closing speed of the predicted contact, m/s (0 at a freeze).
    pub closing_speed: f64,
}

impl HandoverEvent {
    /// An event of `kind` now: `body`, its `particles` and (mass, speed, closing speed).
    pub(super) fn at<const D: usize>(
        kind: EventKind,
        sim: &Simulation<D>,
        body: usize,
        particles: usize,
        (mass, speed, closing_speed): (f64, f64, f64),
    ) -> Self {
        HandoverEvent {
            kind,
            time: sim.time,
            step: sim.step,
            body,
            particles,
            mass,
            speed,
            closing_speed,
        }
    }
}

/// Counters of a run's handover (`summary.json`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct HandoverStats {
    /// Freezes.
    pub freezes: u64,
    /// Wakes of frozen fragments.
    pub wakes: u64,
    /// SPH steps.
    pub sph_steps: u64,
    /// Σ over SPH steps of the particles stepped.
    pub sph_particle_steps: u64,
    /// Rigid-only steps (no active SPH particle).
    pub rigid_only_steps: u64,
    /// Simulated time spent in rigid-only steps, s.
    pub rigid_only_time: f64,
    /// Largest rigid-only step, s.
    pub largest_rigid_step: f64,
    /// Kinetic energy turned into heat at freezes, J.
    pub heat_at_freeze: f64,
    /// Kinetic energy the woken particles carried beyond their bodies', J.
    pub energy_at_wake: f64,
    /// Wakes of a patch of a frozen fragment (the rest frozen again).
    pub patch_wakes: u64,
    /// Freezes of patches held by rings onto their holders (rule 5).
    #[serde(default)]
    pub attached_freezes: u64,
}

/// The state of the handover that a checkpoint carries beside the rigid world.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct HandoverState<const D: usize> {
    /// Frozen fragments.
    pub frozen: Vec<FrozenFragment<D>>,
    /// Events so far.
    pub events: Vec<HandoverEvent>,
    /// Counters.
    pub stats: HandoverStats,
    /// Ledger rows so far.
    pub ledger: Vec<LedgerRow>,
    /// X₀ of the ledger.
    pub origin: [f64; 3],
    /// Momentum scales of the ledger's start (Σ m|v|, Σ m|x − X₀||v|).
    pub scales: (f64, f64),
    /// Dwell clocks: smallest particle id → (quiet since, particle count).
    pub dwell: BTreeMap<u64, (f64, usize)>,
    /// Clocks of groups that are not rigid but may be bound (module doc, rule 4′): smallest
    /// particle id → (since, particle count, rms radius then).
    pub bound: BTreeMap<u64, (f64, usize, f64)>,
    /// SPH steps since the last freeze check.
    pub since_check: u64,
    /// Fragments frozen so far (names bodies).
    pub frozen_count: u64,
}
