//! [`Run`]: one run of a scene, the single step loop of the program. It starts (t = 0) or
//! restores (a `checkpoint.h5`), advances to a time calling an observer after every step,
//! writes an output (snapshot, `series.csv` row, `ledger.csv`) and a checkpoint, and finishes
//! with the `summary.json` figures. `breakup run` ([`super::run_scene`]), `breakup sweep`
//! (through [`super::run_deck`]), the validation cases and the tests all step through it.

use super::coupled::{run_frame, write_ledger, write_ledger_file};
use super::start::{fresh, kept_snapshots_match, restore};
use super::{series_row_with, DtLimiter, RunError, RunOptions};
use crate::coupling::RigidSide;
use crate::deck::Scene;
use crate::io::checkpoint::{deck_hash, write_checkpoint};
use crate::io::outputs::RunOutputs;
use crate::io::progress::Progress;
use crate::io::series::SeriesRow;
use crate::io::snapshot::read_snapshots_verified;
use crate::io::IoError;
use crate::sim::{
    stepper, Energy, Hydro, Limiter, Package, RigidCriterion, Simulation, Taken, Vote,
};
use crate::sph::timestep::{Criterion, DtVote};
use crate::sph::Particles;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::Ordering;
use std::time::Instant;

/// What the driver itself carries through a checkpoint.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(super) struct DriverState {
    /// Entries of the scene's output times already written.
    pub outputs_done: usize,
    /// The `series.csv` rows written so far, one per snapshot (t = 0 first).
    pub series: Vec<SeriesRow>,
    /// Energy and momentum at t = 0.
    pub e0: Energy,
    pub p0: Vec<f64>,
    /// The smallest particle-limited step so far.
    pub dt_min: Option<DtLimiter>,
    /// The last SPH step not shortened for an output: (dt, criterion).
    pub limiter: Option<(f64, Limiter)>,
    /// Rigid-only steps limited by each criterion (absent from checkpoints of scenes without
    /// any).
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub rigid_counts: BTreeMap<RigidCriterion, u64>,
    /// Wall time of the step loop before this process, s.
    pub wall_before: f64,
    /// Σ over SPH steps of the particles stepped.
    #[serde(default)]
    pub particle_steps: u64,
    /// When the debris field was found final (`simulation.stop_when_final`), s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub final_time: Option<f64>,
}

/// Why [`Run::advance_to`] returned.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reached {
    /// The time asked for.
    Time,
    /// The step limit (`--max-steps`, `simulation.max_steps`) before it.
    StepLimit,
    /// `RunOptions::stop` was raised before it.
    Stopped,
    /// The debris field is final (`simulation.stop_when_final`): nothing left to happen.
    Final,
}

/// Where and when checkpoints are written.
struct Checkpoints {
    /// `<out>/checkpoint.h5`.
    path: PathBuf,
    /// The deck's file name and the hash of its text (a restart checks it).
    deck_name: String,
    hash: u64,
    /// Wall-clock interval, s.
    wall: f64,
    /// Simulated-time interval (None: after every snapshot), s, and the next time due.
    every: Option<f64>,
    next_time: Option<f64>,
    /// When the last one was written.
    last: Instant,
}

/// One run of a scene in dimension `D` (module doc).
pub struct Run<'s, const D: usize> {
    scene: &'s Scene,
    opts: RunOptions,
    /// The SPH matter (active particles) and the time.
    pub sim: Simulation<D>,
    /// The rigid side (satellite, frozen debris, ledger), when the scene has one.
    rigid: Option<RigidSide<D>>,
    ds: DriverState,
    writer: Option<RunOutputs>,
    out_dir: PathBuf,
    ck: Checkpoints,
    rho0: Vec<f64>,
    max_steps: u64,
    progress: Progress,
    start: Instant,
    /// The output folder's lock, held to the end of the run (None without outputs).
    _lock: Option<crate::io::lock::RunLock>,
}

impl<'s, const D: usize> Run<'s, D> {
    /// Starts `scene` at t = 0, or from `opts.restart`; with outputs, lays down the first
    /// snapshot (or the snapshots up to the checkpoint again).
    pub fn start(scene: &'s Scene, opts: &RunOptions) -> Result<Self, RunError> {
        let out_dir = opts
            .out_dir
            .clone()
            .unwrap_or_else(|| PathBuf::from("runs").join(&scene.name));
        let ck = Checkpoints {
            path: out_dir.join("checkpoint.h5"),
            deck_name: scene
                .file
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default(),
            hash: std::fs::read_to_string(&scene.file).map_or(0, |t| deck_hash(&t)),
            wall: scene.checkpoint_wall(),
            every: scene.checkpoint_interval(),
            next_time: None,
            last: Instant::now(),
        };
        // Before anything is allocated: a scene too large for the limit is refused.
        scene.check_memory(opts.memory_limit)?;
        // Before the set-up: a second run on this folder refuses at once.
        let lock = match opts.write_outputs {
            true => Some(crate::io::lock::RunLock::acquire(&out_dir, &scene.file)?),
            false => None,
        };
        let (sim, ds, rigid) = match &opts.restart {
            Some(path) => restore(scene, path, ck.hash, opts.ledger)?,
            None => fresh(scene, opts.ledger)?,
        };
        let mut run = Run {
            rho0: scene.materials.iter().map(|m| m.rho0).collect(),
            max_steps: opts.max_steps.or(scene.max_steps()).unwrap_or(u64::MAX),
            progress: Progress::new(opts.progress, scene.end_time()),
            ck,
            scene,
            opts: opts.clone(),
            sim,
            rigid,
            ds,
            writer: None,
            out_dir,
            start: Instant::now(),
            _lock: lock,
        };
        if opts.write_outputs {
            run.open_outputs()?;
            // A run killed before its first checkpoint interval restarts from t = 0.
            if opts.restart.is_none() {
                run.save()?;
            }
        }
        if let Some(flag) = &opts.in_setup {
            flag.store(false, Ordering::SeqCst);
        }
        run.ck.next_time = run.ck.every.map(|dt| run.sim.time + dt);
        run.ck.last = Instant::now();
        run.start = Instant::now();
        Ok(run)
    }

    /// Creates the output directory and writes the first snapshot, or, on a restart, the
    /// snapshots up to the checkpoint again (dropping what came after).
    fn open_outputs(&mut self) -> Result<(), RunError> {
        let dir = self.out_dir.clone();
        std::fs::create_dir_all(&dir).map_err(|source| IoError::Write {
            path: dir.clone(),
            source,
        })?;
        let mut w = RunOutputs::new(&dir, D, &self.ck.deck_name);
        match &self.opts.restart {
            None => {
                w.push(self.frame(), self.ds.series[0].clone())?;
                if let Some(h) = self.rigid.as_mut() {
                    write_ledger(h, &self.sim, Some(&dir))?;
                }
            }
            Some(path) => {
                let file = dir.join("snapshots.h5");
                let old = read_snapshots_verified(&file)?;
                kept_snapshots_match(path, &file, &old.frames, &self.ds.series)?;
                for (f, row) in old.frames.into_iter().zip(self.ds.series.iter()) {
                    w.push(f, row.clone())?;
                }
                if let Some(h) = self.rigid.as_ref() {
                    write_ledger_file(h, &dir)?;
                }
            }
        }
        self.writer = Some(w);
        Ok(())
    }

    /// The scene's output times not yet reached, s.
    pub fn outputs_ahead(&self) -> &'s [f64] {
        let t = &self.scene.output_times;
        &t[self.ds.outputs_done.min(t.len())..]
    }

    /// Steps until `t`, calling `observe` after every step (a wake, which takes no time,
    /// included); with outputs, a checkpoint is written every `output.checkpoint_wall` of wall
    /// time. A step error is returned as [`RunError::Sim`]; the run can still
    /// [`finish`](Self::finish) with it.
    pub fn advance_to(
        &mut self,
        t: f64,
        mut observe: impl FnMut(&Self),
    ) -> Result<Reached, RunError> {
        while self.sim.time < t {
            if self.sim.step >= self.max_steps {
                return Ok(Reached::StepLimit);
            }
            if self.stop_requested() {
                return Ok(Reached::Stopped);
            }
            let rigid_step = self.step(t)?;
            observe(self);
            if rigid_step && self.scene.stop_when_final() && self.field_is_final() {
                self.ds.final_time = Some(self.sim.time);
                return Ok(Reached::Final);
            }
            if self.writer.is_some() && self.ck.last.elapsed().as_secs_f64() >= self.ck.wall {
                self.checkpoint()?;
            }
        }
        Ok(Reached::Time)
    }

    /// Whether the debris field is final now (`coupling::RigidSide::final_field`).
    fn field_is_final(&mut self) -> bool {
        let sim = &self.sim;
        self.rigid
            .as_mut()
            .is_some_and(|h| h.final_field(sim).is_ok())
    }

    /// When the debris field was found final, s (`simulation.stop_when_final`).
    pub fn final_time(&self) -> Option<f64> {
        self.ds.final_time
    }

    fn stop_requested(&self) -> bool {
        let stop = self.opts.stop.as_ref();
        stop.is_some_and(|s| s.load(Ordering::Relaxed))
    }

    /// One step of the scene's packages that does not pass `t_limit` ([`stepper::step`]),
    /// counted by its limiter; true when it was a rigid-only step.
    fn step(&mut self, t_limit: f64) -> Result<bool, RunError> {
        let t = self.sim.time;
        let particles = self.sim.particles.len() as u64;
        let mut hydro = Hydro;
        let mut packages: Vec<&mut dyn Package<D>> = vec![&mut hydro];
        packages.extend(self.rigid.iter_mut().map(|r| r as &mut dyn Package<D>));
        let taken = stepper::step(&mut self.sim, &mut packages, t_limit)?;
        match taken {
            Taken::Woke => {}
            Taken::Step(Vote::Rigid { criterion, .. }) => {
                *self.ds.rigid_counts.entry(criterion).or_insert(0) += 1;
                self.progress
                    .update(self.sim.time, self.sim.step, self.ds.particle_steps);
            }
            Taken::Step(Vote::Sph(v)) => {
                self.ds.particle_steps += particles;
                // A step shortened to land on an output says little: keep the last other.
                if v.criterion != Criterion::Output {
                    self.ds.limiter = Some((v.dt, Limiter::Sph(v.criterion)));
                }
                self.progress
                    .update(self.sim.time, self.sim.step, self.ds.particle_steps);
                self.note_smallest(&v, t);
            }
        }
        Ok(taken.is_rigid())
    }

    /// Keeps the smallest particle-limited step of the run (`summary.json`'s `dt_min`).
    fn note_smallest(&mut self, v: &DtVote, t: f64) {
        let particle_vote = matches!(
            v.criterion,
            Criterion::Cfl | Criterion::Viscosity | Criterion::Acceleration
        );
        if particle_vote && self.ds.dt_min.as_ref().is_none_or(|m| v.dt < m.dt_s) {
            self.ds.dt_min = Some(DtLimiter {
                dt_s: v.dt,
                criterion: v.criterion.name().into(),
                particle: v.particle,
                material: self
                    .scene
                    .material_names
                    .get(v.material as usize)
                    .cloned()
                    .unwrap_or_default(),
                time_s: t,
            });
        }
    }

    /// Marks the next output time reached; with outputs, writes its snapshot, `series.csv` row
    /// and `ledger.csv`, and a checkpoint when one is due.
    pub fn write_output(&mut self) -> Result<(), RunError> {
        self.ds.outputs_done += 1;
        if self.writer.is_none() {
            return Ok(());
        }
        let row = series_row_with(&self.sim, self.ds.limiter.as_ref());
        let frame = self.frame();
        if let Some(w) = self.writer.as_mut() {
            w.push(frame, row.clone())?;
        }
        self.ds.series.push(row);
        if let Some(h) = self.rigid.as_mut() {
            write_ledger(h, &self.sim, Some(&self.out_dir))?;
        }
        let due = self.ck.next_time.is_none_or(|t| self.sim.time >= t);
        if due {
            if let Some(dt) = self.ck.every {
                self.ck.next_time = Some(self.sim.time + dt);
            }
            self.checkpoint()?;
        }
        Ok(())
    }

    /// Writes `checkpoint.h5` now (with outputs only): everything the next step reads.
    pub fn checkpoint(&mut self) -> Result<(), RunError> {
        if self.writer.is_none() {
            return Ok(());
        }
        let elapsed = self.start.elapsed().as_secs_f64();
        self.ds.wall_before += elapsed;
        let written = self.save();
        self.ds.wall_before -= elapsed;
        self.ck.last = Instant::now();
        written
    }

    fn save(&self) -> Result<(), RunError> {
        let invalid = |reason: String| IoError::Invalid {
            path: self.ck.path.clone(),
            reason,
        };
        let blob = match &self.rigid {
            Some(h) => Some(h.save().map_err(|e| invalid(e.to_string()))?),
            None => None,
        };
        let json = serde_json::to_string(&self.ds).map_err(|e| invalid(e.to_string()))?;
        write_checkpoint(
            &self.ck.path,
            &self.ck.deck_name,
            self.ck.hash,
            &self.sim.particles,
            &self.sim.state(),
            &json,
            blob.as_deref(),
        )?;
        Ok(())
    }

    /// The snapshot frame of the present state (frozen particles at their bodies' poses).
    fn frame(&self) -> crate::io::snapshot::Frame {
        let fields = self.scene.output_fields();
        run_frame(&self.sim, self.rigid.as_ref(), fields, &self.rho0)
    }

    /// Every particle, SPH and frozen (at its body's pose), in the order of the particles.
    pub fn all_particles(&self) -> Particles<D> {
        match &self.rigid {
            Some(h) => h.all_particles(&self.sim).0,
            None => self.sim.particles.clone(),
        }
    }

    /// The rigid side, when the scene has one.
    pub fn rigid(&self) -> Option<&RigidSide<D>> {
        self.rigid.as_ref()
    }

    /// Records the present state in the conservation ledger (a scene with a rigid side, or
    /// `RunOptions::ledger`) and returns its drifts so far.
    pub fn ledger_drift(&mut self) -> Option<crate::coupling::ledger::LedgerDrift> {
        let h = self.rigid.as_mut()?;
        h.record(&self.sim);
        Some(h.drift())
    }

    /// SPH steps taken (this process and the run it restarted) and Σ of the particles they
    /// stepped.
    pub fn sph_steps(&self) -> (u64, u64) {
        let steps = match &self.rigid {
            Some(h) => h.state.stats.sph_steps,
            None => self.sim.step,
        };
        (steps, self.ds.particle_steps)
    }

    /// The simulation, leaving the run (no summary, no last output).
    pub fn into_simulation(self) -> Simulation<D> {
        self.sim
    }

    /// Wall time of the step loop so far (with the run it restarted), s.
    pub fn wall_s(&self) -> f64 {
        self.ds.wall_before + self.start.elapsed().as_secs_f64()
    }

    /// Ends the run: with outputs, a last snapshot when `error` stopped it, a final checkpoint
    /// unless it failed, `summary.json` and the deck's frames. Returns the summary and the
    /// final state, or `error` (as [`RunError::Sim`]) or [`RunError::Interrupted`] once the
    /// outputs are written.
    pub fn finish(
        mut self,
        error: Option<crate::sim::SimError>,
        interrupted: bool,
    ) -> Result<(super::RunSummary, Simulation<D>), RunError> {
        self.progress.finish();
        let wall = self.start.elapsed().as_secs_f64();
        if let (true, Some(_)) = (self.writer.is_some(), &error) {
            let row = series_row_with(&self.sim, self.ds.limiter.as_ref());
            let frame = self.frame();
            if let Some(w) = self.writer.as_mut() {
                w.push(frame, row)?;
            }
        }
        if self.writer.is_some() && (interrupted || error.is_none()) {
            self.ds.wall_before += wall;
            self.save()?;
            self.ds.wall_before -= wall;
        }
        let mut summary = super::summary::build(&super::summary::Parts {
            scene: self.scene,
            sim: &self.sim,
            rigid: self.rigid.as_ref(),
            e0: self.ds.e0,
            p0: &self.ds.p0,
            wall_total: self.ds.wall_before + wall,
            particle_steps: self.ds.particle_steps,
            final_time: self.ds.final_time,
            rigid_counts: &self.ds.rigid_counts,
            dt_min: self.ds.dt_min.clone(),
            snapshots: self.writer.as_ref().map_or(0, |w| w.frames()),
            error: error.as_ref().map(|e| e.to_string()),
            interrupted,
            restarted_from: self.opts.restart.as_ref().map(|p| p.display().to_string()),
            out_dir: self
                .writer
                .as_ref()
                .map(|_| self.out_dir.display().to_string()),
        });
        let (energy, momentum) = (summary.energy_rel_error, summary.momentum_abs_error);
        let not_finite = !(energy.is_finite() && momentum.is_finite());
        if not_finite && error.is_none() && !interrupted {
            summary.error = Some(RunError::NotFinite { energy, momentum }.to_string());
        }
        if self.writer.is_some() {
            super::summary::write(&summary, &self.out_dir)?;
            if let (Some(times), None, false) = (self.scene.frames(), &error, interrupted) {
                super::summary::plot_frames(self.scene, &self.out_dir, times)?;
            }
        }
        if interrupted {
            return Err(RunError::Interrupted {
                time: self.sim.time,
                step: self.sim.step,
                checkpoint: self.ck.path.display().to_string(),
            });
        }
        match error {
            Some(e) => Err(e.into()),
            None if not_finite => Err(RunError::NotFinite { energy, momentum }),
            None => Ok((summary, self.sim)),
        }
    }
}
