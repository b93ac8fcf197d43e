//! The driver's side of a scene with rigid matter (a `[satellite]`, a `[handover]` or both):
//! the snapshot frame of every particle (frozen ones at their bodies' poses)
//! with the `rigid/…` datasets, `ledger.csv`, and the rigid and handover parts of
//! `summary.json`. Without either section every function here reduces to the plain SPH path
//! (no rigid world is built).

use super::frame;
use crate::coupling::handover::{HandoverEvent, HandoverStats};
use crate::coupling::ledger::{ledger_csv, LedgerDrift};
use crate::coupling::{Bodies, BodyRows, RigidSide, WakeEvent};
use crate::io::atomic::write_atomic;
use crate::io::snapshot::{FieldData, Frame};
use crate::io::IoError;
use crate::sim::Simulation;
use serde::Serialize;
use std::path::Path;

/// The snapshot frame of a run: every particle in id order (frozen ones at their bodies'
/// poses, with a `frozen_body` dataset: the body index plus one, 0 for SPH particles) and the
/// bodies' `rigid/…` datasets.
pub(super) fn run_frame<const D: usize>(
    sim: &Simulation<D>,
    hybrid: Option<&RigidSide<D>>,
    fields: Option<&[String]>,
    rho0: &[f64],
) -> Frame {
    let sph_only = || {
        frame(
            &sim.particles,
            sim.time,
            sim.step,
            fields,
            rho0,
            sim.strength_table(),
        )
    };
    let Some(h) = hybrid else {
        return sph_only();
    };
    let mut f = if h.state.frozen.is_empty() && !h.freezes() {
        sph_only()
    } else {
        let (all, tag) = h.all_particles(sim);
        let mut f = frame(&all, sim.time, sim.step, fields, rho0, sim.strength_table());
        let mut order: Vec<usize> = (0..all.len()).collect();
        order.sort_by_key(|&i| all.id[i]);
        f.fields.push((
            "frozen_body".into(),
            FieldData::U32(order.iter().map(|&i| tag[i]).collect()),
        ));
        f
    };
    if let Some(c) = &h.bodies {
        f.fields.extend(rigid_fields(c.body_rows()));
    }
    f
}

/// The `rigid/…` datasets of a snapshot, one row per body: `id`, `name`, `active` (0 once
/// retired) and the columns of [`BodyRows::COLUMNS`].
fn rigid_fields(rows: BodyRows) -> Vec<(String, FieldData)> {
    let m = rows.id.len();
    let mut out = vec![
        ("rigid/id".to_string(), FieldData::U64(rows.id)),
        ("rigid/name".to_string(), FieldData::Str(rows.name)),
        ("rigid/active".to_string(), FieldData::U32(rows.active)),
    ];
    for (name, w, data) in rows.columns {
        let shape = if w == 1 { vec![m] } else { vec![m, w] };
        out.push((format!("rigid/{name}"), FieldData::F64 { data, shape }));
    }
    out
}

/// Appends the present state to the ledger and writes `ledger.csv` (atomically) into `dir`.
pub(super) fn write_ledger<const D: usize>(
    h: &mut RigidSide<D>,
    sim: &Simulation<D>,
    dir: Option<&Path>,
) -> Result<(), IoError> {
    h.record(sim);
    match dir {
        Some(d) => write_ledger_file(h, d),
        None => Ok(()),
    }
}

/// Writes `ledger.csv` (atomically) into `dir` from the rows so far.
pub(super) fn write_ledger_file<const D: usize>(
    h: &RigidSide<D>,
    dir: &Path,
) -> Result<(), IoError> {
    write_atomic(
        &dir.join("ledger.csv"),
        ledger_csv(&h.state.ledger).as_bytes(),
    )
}

/// The rigid part of `summary.json`.
#[derive(Clone, Debug, Serialize)]
pub struct RigidSummary {
    /// Bodies in the rigid world.
    pub bodies: usize,
    /// Wakes, in order.
    pub wakes: Vec<WakeEvent>,
    /// Active particles woken from components.
    pub woken_particles: usize,
    /// Particles the whole satellite would need at the wake spacing.
    pub whole_satellite_particles: f64,
    /// Boundary particles.
    pub boundary_particles: usize,
    /// Σ impulse given to the bodies through boundary particles, N s.
    pub impulse: [f64; 3],
    /// Linear momentum of the rigid bodies at the end, kg m/s.
    pub rigid_momentum: [f64; 3],
    /// Mass of woken patch particles also still counted in their bodies, kg.
    pub double_counted_mass: f64,
    /// Joints broken, by name.
    pub joint_breaks: Vec<String>,
}

/// The rigid summary of a coupling.
pub(super) fn rigid_summary(c: &Bodies) -> RigidSummary {
    let t = c.world.totals(&nalgebra::Point3::origin());
    let k = &c.components;
    RigidSummary {
        bodies: c.world.body_count(),
        wakes: k.events.clone(),
        woken_particles: k.woken_particles(),
        whole_satellite_particles: k.whole_satellite_particles(),
        boundary_particles: c.boundary.len(),
        impulse: c.impulse.into(),
        rigid_momentum: t.linear_momentum.into(),
        double_counted_mass: k.woken_mass,
        joint_breaks: c.joint_breaks.iter().map(|j| j.name.clone()).collect(),
    }
}

/// The handover part of `summary.json`.
#[derive(Clone, Debug, Serialize)]
pub struct HandoverSummary {
    /// Counters (freezes, wakes, SPH and rigid-only steps, particle-steps, energy moved).
    pub stats: HandoverStats,
    /// Largest relative drift of each conserved total over `ledger.csv`.
    pub drift: LedgerDrift,
    /// Fragments frozen at the end.
    pub frozen_fragments: usize,
    /// Particles in them.
    pub frozen_particles: usize,
    /// The first `EVENTS_IN_SUMMARY` freezes and wakes (all of them are counted in `stats`).
    pub events: Vec<HandoverEvent>,
}

/// Freeze and wake events listed in `summary.json` at most.
pub const EVENTS_IN_SUMMARY: usize = 200;

/// The handover summary.
pub(super) fn handover_summary<const D: usize>(h: &RigidSide<D>) -> HandoverSummary {
    HandoverSummary {
        stats: h.state.stats.clone(),
        drift: h.drift(),
        frozen_fragments: h.state.frozen.len(),
        frozen_particles: h.frozen_particles(),
        events: h
            .state
            .events
            .iter()
            .take(EVENTS_IN_SUMMARY)
            .cloned()
            .collect(),
    }
}
