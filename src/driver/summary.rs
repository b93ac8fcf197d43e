//! `summary.json`: the figures of a finished run ([`RunSummary`]) and the step that limited it
//! most ([`DtLimiter`]), gathered when a [`super::Run`] finishes, and the deck's PNG frames.

use super::coupled::{handover_summary, rigid_summary};
use super::{to_vec, HandoverSummary, RigidSummary};
use crate::coupling::RigidSide;
use crate::deck::Scene;
use crate::io::atomic::write_atomic;
use crate::io::{plot, IoError};
use crate::sim::{Energy, Limiter, RigidCriterion, Simulation, StageTimers};
use crate::sph::timestep::Criterion;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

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
    /// When the debris field was found final and the run stopped (`simulation.stop_when_final`),
    /// s; absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub final_field_time_s: Option<f64>,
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

/// What a finished run hands to [`build`].
pub(super) struct Parts<'a, const D: usize> {
    pub scene: &'a Scene,
    pub sim: &'a Simulation<D>,
    pub rigid: Option<&'a RigidSide<D>>,
    /// Energy and momentum at t = 0.
    pub e0: Energy,
    pub p0: &'a [f64],
    /// Wall time of the step loop with the run restarted from, s.
    pub wall_total: f64,
    pub particle_steps: u64,
    pub final_time: Option<f64>,
    pub rigid_counts: &'a BTreeMap<RigidCriterion, u64>,
    pub dt_min: Option<DtLimiter>,
    pub snapshots: usize,
    pub error: Option<String>,
    pub interrupted: bool,
    pub restarted_from: Option<String>,
    pub out_dir: Option<String>,
}

/// The summary of a finished run.
pub(super) fn build<const D: usize>(r: &Parts<'_, D>) -> RunSummary {
    let (scene, sim) = (r.scene, r.sim);
    let e1 = sim.energy();
    let p0 = crate::sph::Vector::<D>::from_column_slice(r.p0);
    let p1 = sim.particles.momentum();
    RunSummary {
        deck: scene.file.display().to_string(),
        name: scene.name.clone(),
        dimension: D,
        particles: sim.particles.len(),
        steps: sim.step,
        end_time_s: sim.time,
        wall_s: r.wall_total,
        particle_steps_per_s: if r.wall_total > 0.0 {
            r.particle_steps as f64 / r.wall_total
        } else {
            0.0
        },
        energy_rel_error: (e1.total - r.e0.total) / r.e0.total.abs().max(f64::MIN_POSITIVE),
        momentum_abs_error: (p1 - p0).norm(),
        dt_limiter_counts: dt_limiter_counts(&sim.dt_counts, r.rigid_counts),
        dt_min: r.dt_min.clone(),
        energy_initial: r.e0,
        energy_final: e1,
        momentum_initial: to_vec(p0),
        momentum_final: to_vec(p1),
        stage_wall_s: sim.timers,
        threads: rayon::current_num_threads(),
        snapshots: r.snapshots,
        error: r.error.clone(),
        interrupted: r.interrupted,
        restarted_from: r.restarted_from.clone(),
        strength: models(scene, |m| m.strength.as_ref().map(strength_name)),
        damage: models(scene, |m| m.damage.as_ref().map(|d| d.name())),
        artificial_stress: scene.artificial_stress().map(|a| (a.epsilon, a.n)),
        corrected_gradient: scene.corrected_gradient(),
        out_dir: r.out_dir.clone(),
        rigid: r.rigid.and_then(|h| h.bodies.as_ref()).map(rigid_summary),
        handover: r.rigid.filter(|h| h.freezes()).map(handover_summary),
        sph_particle_steps: r.particle_steps,
        final_field_time_s: r.final_time,
        neighbour_builds: sim.neighbour_builds(),
    }
}

/// Material name → model name, for the materials that have one.
fn models(
    scene: &Scene,
    model: impl Fn(&crate::material::Material) -> Option<&'static str>,
) -> BTreeMap<String, String> {
    let named = scene.material_names.iter().zip(&scene.materials);
    named
        .filter_map(|(n, m)| model(m).map(|s| (n.clone(), s.to_string())))
        .collect()
}

fn strength_name(s: &crate::material::strength::Strength) -> &'static str {
    use crate::material::strength::Strength;
    match s {
        Strength::ElasticPlastic(_) => "elastic_plastic",
        Strength::JohnsonCook(_) => "johnson_cook",
        Strength::Elastic(_) => "elastic",
    }
}

/// `summary.json`'s `dt_limiter_counts`: SPH and rigid-only steps by criterion name.
fn dt_limiter_counts(
    sph: &BTreeMap<Criterion, u64>,
    rigid: &BTreeMap<RigidCriterion, u64>,
) -> BTreeMap<String, u64> {
    let sph = sph.iter().map(|(k, v)| (Limiter::Sph(*k), *v));
    let rigid = rigid.iter().map(|(k, v)| (Limiter::Rigid(*k), *v));
    sph.chain(rigid)
        .map(|(k, v)| (k.name().to_string(), v))
        .collect()
}

/// Writes `summary.json` (atomically) into `dir`.
pub(super) fn write(summary: &RunSummary, dir: &Path) -> Result<(), IoError> {
    let path = dir.join("summary.json");
    let json = serde_json::to_vec_pretty(summary).map_err(|e| IoError::Invalid {
        path: path.clone(),
        reason: e.to_string(),
    })?;
    write_atomic(&path, &json)
}

/// Draws the deck's PNG frames at `times` from the snapshots in `dir`.
pub(super) fn plot_frames(scene: &Scene, dir: &Path, times: &[f64]) -> Result<(), IoError> {
    let colour = plot::ColourBy::parse(scene.frame_field());
    let window = scene.frame_window().map(|(x, y)| plot::Window { x, y });
    plot::plot_run(dir, &colour, Some(times), window, &scene.material_names).map(|_| ())
}
