//! A run: deck → scene → simulation → outputs (`summary.json`, `snapshots.h5` with its
//! `snapshots.xdmf` index, `series.csv`, PNG frames in `frames/`).
//!
//! The driver steps the simulation from one output time to the next and writes each output
//! through [`crate::io::outputs`]; the deck's `frames` are drawn from the snapshots at the end. When the simulation stops on a non-physical state, what was computed
//! is still written (a last snapshot and a `summary.json` carrying the error) before the error is
//! returned.

use crate::deck::{self, DeckError, Scene};
use crate::io::atomic::write_atomic;
use crate::io::checkpoint::{deck_hash, read_checkpoint, write_checkpoint};
use crate::io::outputs::RunOutputs;
use crate::io::progress::Progress;
use crate::io::series::SeriesRow;
use crate::io::snapshot::read_snapshots;

use crate::io::{plot, IoError};
use crate::sim::{Energy, SimError, Simulation};
use crate::sph::timestep::{Criterion, DtVote};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::Instant;

mod coupled;
mod frame;
mod summary;
use coupled::{
    handover_summary, rigid_summary, run_frame, step_once, write_ledger, write_ledger_file,
};
pub use coupled::{HandoverSummary, RigidSummary};
pub use frame::frame;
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
    /// Stop after this many steps in all (overrides `simulation.max_steps`); a checkpoint is
    /// written there, so a later `restart` continues.
    pub max_steps: Option<u64>,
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

/// What the driver itself carries through a checkpoint.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct DriverState {
    /// Entries of the scene's output times already written.
    outputs_done: usize,
    /// The `series.csv` rows written so far, one per snapshot (t = 0 first).
    series: Vec<SeriesRow>,
    /// Energy and momentum at t = 0.
    e0: Energy,
    p0: Vec<f64>,
    /// The smallest particle-limited step so far.
    dt_min: Option<DtLimiter>,
    /// The last step not shortened for an output: (dt, criterion).
    limiter: Option<(f64, String)>,
    /// Wall time of the step loop before this process, s.
    wall_before: f64,
    /// Σ over SPH steps of the particles stepped.
    #[serde(default)]
    particle_steps: u64,
}

/// Default wall-clock interval between checkpoints, s.
pub const CHECKPOINT_WALL_S: f64 = 300.0;

fn restart_error(path: &Path, reason: impl Into<String>) -> RunError {
    RunError::Restart {
        path: path.to_path_buf(),
        reason: reason.into(),
    }
}

/// Runs a checked scene in dimension `D`; returns the summary and the final state.
///
/// With outputs, a `checkpoint.h5` is written after every snapshot (or every
/// `output.checkpoint_interval` of simulated time), every `output.checkpoint_wall` of wall
/// time (default 300 s), at the end, and when `opts.stop` is raised; `opts.restart` continues
/// from one bit for bit.
pub fn run_scene<const D: usize>(
    scene: &Scene,
    opts: &RunOptions,
) -> Result<(RunSummary, Simulation<D>), RunError> {
    let out_dir = opts
        .out_dir
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(&scene.name));
    let fields = scene.deck.output.fields.as_deref();
    let rho0: Vec<f64> = scene.materials.iter().map(|m| m.rho0).collect();
    let hash = std::fs::read_to_string(&scene.file).map_or(0, |t| deck_hash(&t));
    let deck_name = scene
        .file
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    let (mut sim, mut ds, rigid_blob) = match &opts.restart {
        Some(path) => {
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
            let sim = Simulation::restore(
                ck.particles,
                scene.materials.clone(),
                scene.sph_options(),
                ck.state,
            )?;
            (sim, ds, ck.rigid)
        }
        None => {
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
                wall_before: 0.0,
                particle_steps: 0,
            };
            (sim, ds, None)
        }
    };
    let coupling = match &scene.satellite {
        Some(s) => Some(s.coupling(&scene.materials, scene.deck.bodies.len() as u32)?),
        None => None,
    };
    let mut hybrid = match (coupling, scene.handover, &opts.restart) {
        (None, None, _) => None,
        (c, o, None) => Some(crate::coupling::Handover::new(o, c, &sim)),
        (c, o, Some(path)) => {
            let bytes = rigid_blob.as_deref().ok_or_else(|| {
                restart_error(
                    path,
                    "it holds no rigid world, but the deck has rigid matter",
                )
            })?;
            let h = crate::coupling::Handover::load(o, c, &sim, bytes)
                .map_err(|e| restart_error(path, e))?;
            Some(h)
        }
    };
    let mut writer = if opts.write_outputs {
        std::fs::create_dir_all(&out_dir).map_err(|source| IoError::Write {
            path: out_dir.clone(),
            source,
        })?;
        let mut w = RunOutputs::new(&out_dir, D, &deck_name);
        match &opts.restart {
            None => {
                w.push(
                    run_frame(&sim, hybrid.as_ref(), fields, &rho0),
                    ds.series[0].clone(),
                )?;
                if let Some(h) = hybrid.as_mut() {
                    write_ledger(h, &sim, Some(&out_dir))?;
                }
            }
            Some(path) => {
                // Lay the outputs down again up to the checkpoint, dropping what came after.
                let old = read_snapshots(&out_dir.join("snapshots.h5"))?;
                if old.frames.len() < ds.series.len() {
                    return Err(restart_error(
                        path,
                        format!(
                            "{} holds {} snapshots, fewer than the checkpoint's {}",
                            out_dir.join("snapshots.h5").display(),
                            old.frames.len(),
                            ds.series.len()
                        ),
                    ));
                }
                for (f, row) in old.frames.into_iter().zip(ds.series.iter()) {
                    w.push(f, row.clone())?;
                }
                if let Some(h) = hybrid.as_ref() {
                    write_ledger_file(h, &out_dir)?;
                }
            }
        }
        Some(w)
    } else {
        None
    };
    let e0 = ds.e0;
    let p0 = crate::sph::Vector::<D>::from_column_slice(&ds.p0);
    let max_steps = opts
        .max_steps
        .or(scene.deck.simulation.max_steps)
        .unwrap_or(u64::MAX);
    let ck_path = out_dir.join("checkpoint.h5");
    let ck_wall = scene
        .deck
        .output
        .checkpoint_wall
        .unwrap_or(CHECKPOINT_WALL_S);
    let ck_every = scene.deck.output.checkpoint_interval;
    let mut next_ck_time = ck_every.map(|dt| sim.time + dt);
    let save = |sim: &Simulation<D>,
                ds: &DriverState,
                hybrid: Option<&crate::coupling::Handover<D>>|
     -> Result<(), RunError> {
        let blob = match hybrid {
            Some(h) => Some(h.save().map_err(|reason| IoError::Invalid {
                path: ck_path.clone(),
                reason,
            })?),
            None => None,
        };
        let json = serde_json::to_string(ds).map_err(|e| IoError::Invalid {
            path: ck_path.clone(),
            reason: e.to_string(),
        })?;
        write_checkpoint(
            &ck_path,
            &deck_name,
            hash,
            &sim.particles,
            &sim.state(),
            &json,
            blob.as_deref(),
        )?;
        Ok(())
    };
    let start = Instant::now();
    let mut last_ck = Instant::now();
    let mut error = None;
    let mut interrupted = false;
    let end_time = scene.deck.simulation.end_time;
    let mut progress = Progress::new(opts.progress, end_time, sim.particles.len());
    let stop = || {
        opts.stop
            .as_ref()
            .is_some_and(|s| s.load(Ordering::Relaxed))
    };
    'outer: for &t_out in &scene.output_times[ds.outputs_done.min(scene.output_times.len())..] {
        while sim.time < t_out {
            if sim.step >= max_steps {
                break 'outer;
            }
            if stop() {
                interrupted = true;
                break 'outer;
            }
            let t = sim.time;
            let stepped_particles = sim.particles.len() as u64;
            match step_once(&mut sim, hybrid.as_mut(), t_out) {
                Err(e) => {
                    error = Some(e);
                    break 'outer;
                }
                Ok(crate::coupling::Stepped::Rigid(_)) => progress.update(sim.time, sim.step),
                Ok(crate::coupling::Stepped::Woke) => {}
                Ok(crate::coupling::Stepped::Sph(v)) => {
                    ds.particle_steps += stepped_particles;
                    // A step shortened to land on an output says little: keep the last other.
                    if v.criterion != Criterion::Output {
                        ds.limiter = Some((v.dt, v.criterion.name().to_string()));
                    }
                    progress.update(sim.time, sim.step);
                    let particle_vote = matches!(
                        v.criterion,
                        Criterion::Cfl | Criterion::Viscosity | Criterion::Acceleration
                    );
                    if particle_vote && ds.dt_min.as_ref().is_none_or(|m| v.dt < m.dt_s) {
                        ds.dt_min = Some(DtLimiter {
                            dt_s: v.dt,
                            criterion: v.criterion.name().into(),
                            particle: v.particle,
                            material: scene
                                .material_names
                                .get(v.material as usize)
                                .cloned()
                                .unwrap_or_default(),
                            time_s: t,
                        });
                    }
                }
            }
            if writer.is_some() && last_ck.elapsed().as_secs_f64() >= ck_wall {
                ds.wall_before += start.elapsed().as_secs_f64();
                save(&sim, &ds, hybrid.as_ref())?;
                ds.wall_before -= start.elapsed().as_secs_f64();
                last_ck = Instant::now();
            }
        }
        ds.outputs_done += 1;
        if let Some(w) = writer.as_mut() {
            let row = series_row_with(&sim, ds.limiter.as_ref());
            w.push(run_frame(&sim, hybrid.as_ref(), fields, &rho0), row.clone())?;
            ds.series.push(row);
            if let Some(h) = hybrid.as_mut() {
                write_ledger(h, &sim, Some(&out_dir))?;
            }
            let due = match next_ck_time {
                None => true,
                Some(t) => sim.time >= t,
            };
            if due {
                if let Some(dt) = ck_every {
                    next_ck_time = Some(sim.time + dt);
                }
                ds.wall_before += start.elapsed().as_secs_f64();
                save(&sim, &ds, hybrid.as_ref())?;
                ds.wall_before -= start.elapsed().as_secs_f64();
                last_ck = Instant::now();
            }
        }
    }
    progress.finish();
    let wall = start.elapsed().as_secs_f64();
    if let (Some(w), Some(_)) = (writer.as_mut(), &error) {
        let row = series_row_with(&sim, ds.limiter.as_ref());
        w.push(run_frame(&sim, hybrid.as_ref(), fields, &rho0), row)?;
    }
    if writer.is_some() && (interrupted || error.is_none()) {
        ds.wall_before += wall;
        save(&sim, &ds, hybrid.as_ref())?;
        ds.wall_before -= wall;
    }
    let e1 = sim.energy();
    let p1 = sim.particles.momentum();
    let n = sim.particles.len();
    let wall_total = ds.wall_before + wall;
    let summary = RunSummary {
        deck: scene.file.display().to_string(),
        name: scene.name.clone(),
        dimension: D,
        particles: n,
        steps: sim.step,
        end_time_s: sim.time,
        wall_s: wall_total,
        particle_steps_per_s: if wall_total > 0.0 {
            ds.particle_steps as f64 / wall_total
        } else {
            0.0
        },
        energy_rel_error: (e1.total - e0.total) / e0.total.abs().max(f64::MIN_POSITIVE),
        momentum_abs_error: (p1 - p0).norm(),
        dt_limiter_counts: sim
            .dt_counts
            .iter()
            .map(|(k, v)| (k.name().to_string(), *v))
            .collect(),
        dt_min: ds.dt_min.clone(),
        energy_initial: e0,
        energy_final: e1,
        momentum_initial: to_vec(p0),
        momentum_final: to_vec(p1),
        stage_wall_s: sim.timers,
        threads: rayon::current_num_threads(),
        snapshots: writer.as_ref().map_or(0, |w| w.frames()),
        error: error.as_ref().map(|e| e.to_string()),
        interrupted,
        restarted_from: opts.restart.as_ref().map(|p| p.display().to_string()),
        strength: scene
            .material_names
            .iter()
            .zip(&scene.materials)
            .filter_map(|(n, m)| {
                m.strength
                    .as_ref()
                    .map(|s| (n.clone(), strength_name(s).to_string()))
            })
            .collect(),
        damage: scene
            .material_names
            .iter()
            .zip(&scene.materials)
            .filter_map(|(n, m)| m.damage.as_ref().map(|d| (n.clone(), d.name().to_string())))
            .collect(),
        artificial_stress: scene.deck.sph.artificial_stress.map(|a| (a.epsilon, a.n)),
        corrected_gradient: scene.deck.sph.corrected_gradient,
        out_dir: writer.as_ref().map(|_| out_dir.display().to_string()),
        rigid: hybrid
            .as_ref()
            .and_then(|h| h.coupling.as_ref())
            .map(rigid_summary),
        handover: hybrid
            .as_ref()
            .filter(|h| h.freezes())
            .map(handover_summary),
        sph_particle_steps: ds.particle_steps,
        neighbour_builds: sim.neighbour_builds(),
    };
    if writer.is_some() {
        let path = out_dir.join("summary.json");
        let json = serde_json::to_vec_pretty(&summary).map_err(|e| IoError::Invalid {
            path: path.clone(),
            reason: e.to_string(),
        })?;
        write_atomic(&path, &json)?;
        if let (Some(times), None, false) = (&scene.deck.output.frames, &error, interrupted) {
            let field = scene
                .deck
                .output
                .frame_field
                .as_deref()
                .unwrap_or("material");
            let colour = plot::ColourBy::parse(field);
            let window = scene
                .deck
                .output
                .frame_window
                .as_ref()
                .map(|w| plot::Window {
                    x: [w.x[0], w.x[1]],
                    y: [w.y[0], w.y[1]],
                });
            plot::plot_run(
                &out_dir,
                &colour,
                Some(times),
                window,
                &scene.material_names,
            )?;
        }
    }
    if interrupted {
        return Err(RunError::Interrupted {
            time: sim.time,
            step: sim.step,
            checkpoint: ck_path.display().to_string(),
        });
    }
    match error {
        Some(e) => Err(e.into()),
        None => Ok((summary, sim)),
    }
}

fn strength_name(s: &crate::material::strength::Strength) -> &'static str {
    use crate::material::strength::Strength;
    match s {
        Strength::ElasticPlastic(_) => "elastic_plastic",
        Strength::JohnsonCook(_) => "johnson_cook",
        Strength::Elastic(_) => "elastic",
    }
}

fn series_row_with<const D: usize>(
    sim: &Simulation<D>,
    limiter: Option<&(f64, String)>,
) -> SeriesRow {
    let mut row = series_row(sim, None);
    if let Some((dt, name)) = limiter {
        row.dt_s = *dt;
        row.dt_limiter = name.clone();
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
