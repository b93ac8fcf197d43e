//! The start of a [`Run`](super::Run): at t = 0 from the scene (the simulation, the rigid side
//! when the scene has rigid matter, the driver's state with the first `series.csv` row), or
//! from a `checkpoint.h5`, checked against the deck (its hash, output times, materials) and
//! against the snapshots a restart keeps.

use super::run::DriverState;
use super::{restart_error, series_row, to_vec, RunError};
use crate::coupling::RigidSide;
use crate::deck::Scene;
use crate::io::checkpoint::read_checkpoint;
use crate::io::checkpoint_check::{check_driver, check_materials, DriverFacts};
use crate::io::series::SeriesRow;
use crate::io::snapshot::Frame;
use crate::sim::Simulation;
use std::collections::BTreeMap;
use std::path::Path;

/// Checks the snapshots a restart keeps (`file`, read with its checksums) against the
/// checkpoint's `series` rows: at least as many frames, the i-th at the i-th row's time.
pub(super) fn kept_snapshots_match(
    path: &Path,
    file: &Path,
    frames: &[Frame],
    series: &[SeriesRow],
) -> Result<(), RunError> {
    if frames.len() < series.len() {
        return Err(restart_error(
            path,
            format!(
                "{} holds {} snapshots, fewer than the checkpoint's {}",
                file.display(),
                frames.len(),
                series.len()
            ),
        ));
    }
    for (i, (f, row)) in frames.iter().zip(series).enumerate() {
        if f.time.to_bits() != row.time_s.to_bits() {
            return Err(restart_error(
                path,
                format!(
                    "{} output {i} is at t = {} s, but the checkpoint's series row {i} at {} s",
                    file.display(),
                    f.time,
                    row.time_s
                ),
            ));
        }
    }
    Ok(())
}

/// A run at t = 0: the scene's particles, with a rigid side when it has a satellite or a
/// `[handover]` (or `ledger`: then only its conservation ledger).
pub(super) type Started<const D: usize> = (Simulation<D>, DriverState, Option<RigidSide<D>>);

pub(super) fn fresh<const D: usize>(scene: &Scene, ledger: bool) -> Result<Started<D>, RunError> {
    let sim = Simulation::new(
        scene.particles::<D>()?,
        scene.materials.clone(),
        scene.sph_options(),
    )?;
    let ds = DriverState {
        outputs_done: 0,
        series: vec![series_row(&sim, None)],
        e0: sim.energy(),
        p0: to_vec(sim.particles.momentum()),
        dt_min: None,
        limiter: None,
        rigid_counts: BTreeMap::new(),
        wall_before: 0.0,
        particle_steps: 0,
        final_time: None,
    };
    let coupling = match &scene.satellite {
        Some(s) => Some(s.bodies(&scene.materials, scene.body_count() as u32)?),
        None => None,
    };
    let rigid = match (coupling, scene.handover) {
        (None, None) if !ledger => None,
        (c, o) => Some(RigidSide::new(o, c, &sim)),
    };
    Ok((sim, ds, rigid))
}

pub(super) fn restore<const D: usize>(
    scene: &Scene,
    path: &Path,
    hash: u64,
    ledger: bool,
) -> Result<Started<D>, RunError> {
    let ck = read_checkpoint::<D>(path)?;
    if ck.deck_hash != hash {
        return Err(restart_error(
            path,
            format!(
                "it was written for another deck than {}",
                scene.file.display()
            ),
        ));
    }
    let ds: DriverState = serde_json::from_str(&ck.driver_json)
        .map_err(|e| restart_error(path, format!("its driver state is unreadable: {e}")))?;
    let series_times: Vec<f64> = ds.series.iter().map(|r| r.time_s).collect();
    check_driver(
        path,
        &DriverFacts {
            outputs_done: ds.outputs_done,
            series_times: &series_times,
            output_times: &scene.output_times,
            time: ck.state.time,
        },
    )?;
    let vote_material = ck.state.next_vote.material;
    check_materials(
        path,
        &ck.particles.material,
        vote_material,
        scene.materials.len(),
    )?;
    let sim = Simulation::restore(
        ck.particles,
        scene.materials.clone(),
        scene.sph_options(),
        ck.state,
    )?;
    let coupling = match &scene.satellite {
        Some(s) => Some(s.bodies(&scene.materials, scene.body_count() as u32)?),
        None => None,
    };
    let rigid = match (coupling, scene.handover, ck.rigid.as_deref()) {
        (None, None, None) if !ledger => None,
        (None, None, None) => Some(RigidSide::new(None, None, &sim)),
        (c, o, Some(bytes)) => Some(
            RigidSide::load(o, c, &sim, bytes).map_err(|e| restart_error(path, e.to_string()))?,
        ),
        (_, _, None) => {
            return Err(restart_error(
                path,
                "it holds no rigid world, but the deck has rigid matter",
            ))
        }
    };
    Ok((sim, ds, rigid))
}
