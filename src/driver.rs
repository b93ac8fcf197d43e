//! A run: deck → scene → simulation → outputs (`summary.json`, `snapshots.h5` with its
//! `snapshots.xdmf` index, `series.csv`, `checkpoint.h5`, PNG frames in `frames/`).
//!
//! [`Run`] is the one step loop: started or restored, advanced to a time (an observer sees
//! every step), an output or a checkpoint written, finished with the summary
//! (`summary.json`, [`RunSummary`]). [`run_scene`] advances it from one output time to the next; validation
//! cases advance it to their own sample times. When the simulation stops on a non-physical
//! state, what was computed is still written (a last snapshot and a `summary.json` carrying the
//! error) before the error is returned.

use crate::deck::{self, DeckError, Scene};
use crate::io::series::SeriesRow;
use crate::io::IoError;
use crate::sim::{Limiter, SimError, Simulation};
use crate::sph::timestep::DtVote;
use std::path::{Path, PathBuf};

mod coupled;
mod frame;
mod run;
mod start;
mod summary;
pub use crate::deck::scene::CHECKPOINT_WALL_S;
pub use coupled::{HandoverSummary, RigidSummary};
pub use frame::frame;
pub use run::{Reached, Run};
pub use summary::{DtLimiter, RunSummary};

/// Why a run failed.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The deck is invalid.
    #[error(transparent)]
    Deck(#[from] DeckError),
    /// The simulation stopped.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// An output could not be written.
    #[error(transparent)]
    Io(#[from] IoError),
    /// A checkpoint cannot be used for this deck.
    #[error("cannot restart from {path}: {reason}")]
    Restart {
        /// The checkpoint.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// The run reached its end but its energy or momentum error is not a finite number (NaN
    /// or infinite state somewhere): a failed run, whatever the fields look like.
    #[error("the run's conservation errors are not finite (energy error {energy}, momentum error {momentum} kg m/s): the state holds NaN or infinite values")]
    NotFinite {
        /// (E_end − E_0)/|E_0|.
        energy: f64,
        /// |P_end − P_0|.
        momentum: f64,
    },
    /// SIGINT or SIGTERM: a final checkpoint and an `interrupted` summary were written.
    #[error("interrupted at t = {time:.6e} s (step {step}); restart with --restart {checkpoint}")]
    Interrupted {
        /// Simulated time reached, s.
        time: f64,
        /// Step reached.
        step: u64,
        /// The checkpoint written.
        checkpoint: String,
    },
}

/// How to run.
#[derive(Clone, Debug, Default)]
pub struct RunOptions {
    /// Output directory (default `runs/<deck name>/`); None with `write_outputs = false`.
    pub out_dir: Option<PathBuf>,
    /// Write `summary.json` and `snapshots.h5` (validation runs may skip them).
    pub write_outputs: bool,
    /// Show progress on stderr (`breakup run` unless `--quiet`; off for tests and validation).
    pub progress: bool,
    /// Continue from this `checkpoint.h5` instead of starting at t = 0.
    pub restart: Option<PathBuf>,
    /// Set (by a signal handler) to stop: the run writes a checkpoint and returns `Interrupted`.
    pub stop: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    /// Raised by the caller while the run sets up (a signal handler ends the process at once
    /// while it is: there is nothing to save yet); [`Run::start`] lowers it once the t = 0
    /// checkpoint is written, from when `stop` is polled.
    pub in_setup: Option<std::sync::Arc<std::sync::atomic::AtomicBool>>,
    /// Stop after this many steps in all (overrides `simulation.max_steps`); a checkpoint is
    /// written there, so a later `restart` continues.
    pub max_steps: Option<u64>,
    /// Keep the conservation ledger ([`crate::coupling::ledger`]) even in a scene without
    /// rigid matter (validation compares drifts of SPH and hybrid runs).
    pub ledger: bool,
    /// The memory limit, bytes (`--memory-limit`; overrides the deck's
    /// `simulation.memory_limit` and the available memory), checked against the scene's
    /// estimate before anything is allocated.
    pub memory_limit: Option<u64>,
}

/// Loads, checks and runs a deck file.
pub fn run_deck(path: &Path, opts: &RunOptions) -> Result<RunSummary, RunError> {
    let (_, parsed) = deck::load(path)?;
    let scene = deck::build_scene(path, parsed)?;
    match scene.dimension() {
        1 => run_scene::<1>(&scene, opts).map(|r| r.0),
        2 => run_scene::<2>(&scene, opts).map(|r| r.0),
        _ => run_scene::<3>(&scene, opts).map(|r| r.0),
    }
}

fn to_vec<const D: usize>(v: crate::sph::Vector<D>) -> Vec<f64> {
    v.iter().copied().collect()
}

fn restart_error(path: &Path, reason: impl Into<String>) -> RunError {
    RunError::Restart {
        path: path.to_path_buf(),
        reason: reason.into(),
    }
}

/// Runs a checked scene in dimension `D` through a [`Run`]: to every output time in turn,
/// writing each output; returns the summary and the final state.
///
/// With outputs, a `checkpoint.h5` is written after every snapshot (or every
/// `output.checkpoint_interval` of simulated time), every `output.checkpoint_wall` of wall
/// time, at the end, and when `opts.stop` is raised; `opts.restart` continues from one bit for
/// bit.
pub fn run_scene<const D: usize>(
    scene: &Scene,
    opts: &RunOptions,
) -> Result<(RunSummary, Simulation<D>), RunError> {
    let mut run = Run::<D>::start(scene, opts)?;
    let (error, interrupted) = through_outputs(&mut run)?;
    run.finish(error, interrupted)
}

/// Advances `run` through its output times, writing each; returns the step error that stopped
/// it, if any, and whether it was stopped by a signal.
fn through_outputs<const D: usize>(
    run: &mut Run<'_, D>,
) -> Result<(Option<SimError>, bool), RunError> {
    for &t in run.outputs_ahead() {
        match run.advance_to(t, |_| {}) {
            Ok(Reached::Time) => run.write_output()?,
            Ok(Reached::Final) => {
                run.write_output()?;
                return Ok((None, false));
            }
            Ok(Reached::StepLimit) => return Ok((None, false)),
            Ok(Reached::Stopped) => return Ok((None, true)),
            Err(RunError::Sim(e)) => return Ok((Some(e), false)),
            Err(e) => return Err(e),
        }
    }
    Ok((None, false))
}

fn series_row_with<const D: usize>(
    sim: &Simulation<D>,
    limiter: Option<&(f64, Limiter)>,
) -> SeriesRow {
    let mut row = series_row(sim, None);
    if let Some((dt, limiter)) = limiter {
        row.dt_s = *dt;
        row.dt_limiter = limiter.name().to_string();
    }
    row
}

fn series_row<const D: usize>(sim: &Simulation<D>, limiter: Option<DtVote>) -> SeriesRow {
    let e = sim.energy();
    SeriesRow {
        time_s: sim.time,
        dt_s: limiter.map_or(0.0, |v| v.dt),
        dt_limiter: limiter.map_or("none", |v| v.criterion.name()).to_string(),
        kinetic_j: e.kinetic,
        internal_j: e.internal,
        elastic_j: e.elastic,
        total_j: e.total,
        momentum: to_vec(sim.particles.momentum()),
        particles: sim.particles.len(),
        // 0 without particles (all frozen): JSON has no NaN for the checkpoint's rows.
        max_pressure_pa: if sim.particles.is_empty() {
            0.0
        } else {
            sim.particles.p.iter().copied().fold(f64::NAN, f64::max)
        },
    }
}
