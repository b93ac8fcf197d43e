//! `Simulation`: owns the SPH matter of a scene and its step.
//!
//! One SPH step is a short list of named stages (SWIFT's order), with the hooks of the
//! physics packages the materials need ([`physics`]: strength, damage) between them:
//! `kick_drift → after_drift → neighbours → density → eos → before_forces → forces →
//! after_forces → vote → kick → after_kick` (the evaluation, from neighbours to vote, also
//! runs alone when particles are added or woken). Only what the scene needs runs: summation
//! density only when the deck asks for it (else ρ is integrated by continuity), artificial
//! viscosity only when α or β is non-zero, dh/dt only with variable h, no strength or damage
//! stage for fluids. Each stage is timed for `breakup bench` and `summary.json`.
//!
//! The step of a whole scene is the stepper's ([`stepper`]): the packages of a scene
//! ([`package`]: the SPH matter [`Hydro`], the rigid side) prepare, vote and hook around this
//! step.

use crate::material::strength::StrengthParams;
use crate::material::Material;
use crate::sph::compatible::{self, KickRates, PairWork};
use crate::sph::equations::ForceOptions;
use crate::sph::integrator::{self, HalfStep};
use crate::sph::kernel::Kernel;
use crate::sph::neighbors::NeighborList;
use crate::sph::solid::SolidOptions;
use crate::sph::stress;
use crate::sph::switches;
use crate::sph::timestep::{Criterion, DtVote, TimestepOptions};
use crate::sph::verlet::VerletList;
use crate::sph::walls::{self, Walls};
use crate::sph::Particles;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::time::Instant;

mod error;
mod evaluate;
pub mod limiter;
pub mod package;
mod particle_set;
pub mod physics;
mod state;
pub mod stepper;
pub use error::SimError;
pub use limiter::{Limiter, RigidCriterion};
pub use package::{Hydro, Package, Taken, Vote};
use physics::{Models, Physics};
pub use state::SimState;

/// How density is obtained (`sph.density`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DensityMode {
    /// Equation (6) of the paper: ρ_i = Σ_j m_j W_ij, recomputed from positions every step.
    Summation,
    /// Continuity equation dρ/dt = Σ_j m_j v_ij·∇W_ij, integrated: free surfaces keep their
    /// density, which solids need. Default.
    #[default]
    Continuity,
}

/// Solver options assembled from the deck.
#[derive(Clone, Copy, Debug)]
pub struct SphOptions {
    /// Smoothing kernel.
    pub kernel: Kernel,
    /// Density by summation or continuity.
    pub density: DensityMode,
    /// Viscosity and variable h.
    pub forces: ForceOptions,
    /// Time-step coefficients.
    pub timestep: TimestepOptions,
    /// Velocity-gradient correction and artificial stress (solids only).
    pub solid: SolidOptions,
    /// Rigid planar walls (mirror ghosts, [`crate::sph::walls`]).
    pub walls: Walls,
    /// Compatible energy ([`crate::sph::compatible`]), fluids only.
    pub compatible_energy: bool,
}

/// Wall time spent in each stage, s.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct StageTimers {
    /// Sorting by cell and building neighbour lists.
    pub neighbours: f64,
    /// Summation density.
    pub density: f64,
    /// Equation of state.
    pub eos: f64,
    /// Pair forces (momentum, energy, continuity).
    pub forces: f64,
    /// Kicks, drift and the time-step vote.
    pub integration: f64,
}

/// Smallest allowed step as a fraction of the first step.
pub const DT_COLLAPSE_FRACTION: f64 = 1e-4;

/// The state of a running scene.
#[derive(Clone, Debug)]
pub struct Simulation<const D: usize> {
    /// Active SPH particles.
    pub particles: Particles<D>,
    /// Material table indexed by `Particles::material`.
    pub materials: Vec<Material>,
    /// Solver options.
    pub options: SphOptions,
    /// Simulated time, s.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// The last step taken that was not cut short to land on an output, s (0 before the first):
    /// the base of the growth limit.
    pub last_dt: f64,
    /// The first step taken, s (the reference of the collapse check).
    pub first_dt: f64,
    /// The particles' vote for the next step.
    pub next_vote: DtVote,
    /// How many steps each criterion limited.
    pub dt_counts: BTreeMap<Criterion, u64>,
    /// Stage timers.
    pub timers: StageTimers,
    half: HalfStep<D>,
    /// The Verlet list the exact `neighbors` are filtered from each evaluation.
    verlet: VerletList<D>,
    neighbors: NeighborList,
    /// With variable h and summation density: h_i = η_i (m_i/ρ_i)^(1/D), η_i fixed at t = 0.
    eta: Vec<f64>,
    /// α_i of the time-dependent viscosity ([`crate::sph::switches`]), in slot order; empty
    /// when the switch is off.
    alpha: Vec<f64>,
    /// The pair work of the last evaluation (compatible energy; empty otherwise).
    work: PairWork<D>,
    /// The solid pair loop's buffers, kept between evaluations (no allocation per step).
    solid_work: crate::sph::solid_pairs::SolidWork<D>,
    /// The first kick's energy rates E0 + dt E1 (compatible energy; empty otherwise).
    kick_rates: KickRates,
    /// Strength and damage constants per material.
    models: Models,
    /// The packages of the SPH step beyond hydrodynamics that the materials need (strength,
    /// damage; none for fluids), in hook order ([`physics`]).
    physics: Vec<&'static dyn Physics<D>>,
    /// Work done on fixed particles so far, J (trapezoidal in time).
    pub boundary_work: f64,
}

impl<const D: usize> Simulation<D> {
    /// Assembles the simulation (materials resolved, strength fields allocated) without
    /// evaluating any derivative.
    fn build(
        mut particles: Particles<D>,
        materials: Vec<Material>,
        options: SphOptions,
    ) -> Result<Self, SimError> {
        let models = Models::resolve(&materials, &mut particles)?;
        let physics = physics::packages(&models);
        let mut sim = Simulation {
            particles,
            materials,
            options,
            time: 0.0,
            step: 0,
            last_dt: 0.0,
            first_dt: 0.0,
            next_vote: DtVote::unlimited(Criterion::Cfl),
            dt_counts: BTreeMap::new(),
            timers: StageTimers::default(),
            half: HalfStep::default(),
            verlet: VerletList::default(),
            neighbors: NeighborList::default(),
            eta: Vec::new(),
            alpha: Vec::new(),
            work: PairWork::default(),
            solid_work: Default::default(),
            kick_rates: KickRates::default(),
            models,
            physics,
            boundary_work: 0.0,
        };
        if sim.options.forces.viscosity.time_dependent.is_some() {
            sim.alpha = vec![sim.options.forces.viscosity.alpha; sim.particles.len()];
        }
        if sim.adaptive_h() {
            let p = &sim.particles;
            sim.eta = (0..p.len())
                .map(|i| p.h[i] / (p.m[i] / p.rho[i]).powf(1.0 / D as f64))
                .collect();
        }
        Ok(sim)
    }

    /// Builds the simulation and evaluates the derivatives at t = 0.
    pub fn new(
        particles: Particles<D>,
        materials: Vec<Material>,
        options: SphOptions,
    ) -> Result<Self, SimError> {
        let mut sim = Self::build(particles, materials, options)?;
        sim.evaluate();
        sim.refresh_kick_rates();
        sim.check_physical()?;
        Ok(sim)
    }

    /// Builds of the Verlet neighbour list so far (by this process).
    pub fn neighbour_builds(&self) -> u64 {
        self.verlet.builds
    }

    /// Number of directed neighbour pairs (r_ij < h_i + h_j) at the current positions, filtered
    /// from the Verlet list's candidates (a statistic: it builds a list).
    pub fn pairs(&self) -> usize {
        self.verlet.exact(&self.particles).pairs()
    }

    /// Σ over fixed particles of m de/dt, W: the power the moving matter delivers to them.
    fn boundary_power(&self) -> f64 {
        let p = &self.particles;
        (0..p.len())
            .filter(|&i| p.fixed[i])
            .map(|i| p.m[i] * p.dedt[i])
            .sum()
    }

    /// True when a material has a damage model.
    pub fn has_damage(&self) -> bool {
        !self.models.damage.is_empty()
    }

    /// Strength constants per material (empty when the scene has no solid).
    pub fn strength_table(&self) -> &[Option<StrengthParams>] {
        &self.models.strength
    }

    /// The step the next call to [`Simulation::step`] takes when it must not pass `t_limit`.
    pub fn propose_dt(&self, t_limit: f64) -> DtVote {
        let mut vote = self.next_vote;
        if self.last_dt > 0.0 {
            let grown = self.options.timestep.max_growth * self.last_dt;
            if grown < vote.dt {
                vote.dt = grown;
                vote.criterion = Criterion::Growth;
            }
        }
        let remaining = t_limit - self.time;
        if remaining <= vote.dt {
            vote.dt = remaining;
            vote.criterion = Criterion::Output;
        }
        vote
    }

    /// Takes one step that does not pass `t_limit`, and returns the vote that set it.
    pub fn step(&mut self, t_limit: f64) -> Result<DtVote, SimError> {
        let vote = self.propose_dt(t_limit);
        let dt = vote.dt;
        if vote.criterion != Criterion::Output {
            if self.first_dt == 0.0 {
                self.first_dt = dt;
            }
            let floor = DT_COLLAPSE_FRACTION * self.first_dt;
            if !(dt >= floor) {
                return Err(SimError::TimestepCollapse {
                    step: self.step,
                    time: self.time,
                    dt,
                    floor,
                    criterion: vote.criterion.name(),
                    particle: vote.particle,
                    material: self.material_name(vote.material),
                });
            }
        }
        let integrate_density = self.options.density == DensityMode::Continuity;
        let integrate_h = self.options.forces.variable_h && self.options.forces.integrate_h;
        let t0 = Instant::now();
        let compat = self.options.compatible_energy;
        if compat {
            // The first kick's compatible rate ([`compatible`]).
            let r = &self.kick_rates;
            for (i, de) in self.particles.dedt.iter_mut().enumerate() {
                *de = r.e0[i] + dt * r.e1[i];
            }
        }
        integrator::kick_drift(
            &mut self.particles,
            &mut self.half,
            dt,
            integrate_density,
            integrate_h,
        );
        if !self.options.walls.is_empty() {
            walls::reflect(&mut self.particles, &mut self.half.v, &self.options.walls);
        }
        for ph in &self.physics {
            ph.after_drift(&mut self.particles, &self.models);
        }
        self.timers.integration += t0.elapsed().as_secs_f64();
        let power_before = self.boundary_power();
        self.evaluate();
        self.boundary_work += 0.5 * (power_before + self.boundary_power()) * dt;
        let t1 = Instant::now();
        if compat {
            self.particles.dedt =
                compatible::second_kick_rate(&self.work, &self.particles, &self.half.v, dt);
        }
        integrator::kick(
            &mut self.particles,
            &self.half,
            dt,
            integrate_density,
            integrate_h,
        );
        for ph in &self.physics {
            ph.after_kick(&mut self.particles, &self.models, dt);
        }
        self.refresh_kick_rates();
        if let Some(td) = &self.options.forces.viscosity.time_dependent {
            let alpha_max = self.options.forces.viscosity.alpha;
            switches::advance_alpha(&mut self.alpha, &self.particles, alpha_max, td, dt);
        }
        self.timers.integration += t1.elapsed().as_secs_f64();
        self.time = if vote.criterion == Criterion::Output {
            t_limit
        } else {
            self.time + dt
        };
        self.step += 1;
        // A step cut short to land on an output says nothing of the stable step: the growth
        // limit keeps counting from the last full one (else an output a hair after another
        // would leave a 1e-16 s step that the next steps cannot grow back from).
        if vote.criterion != Criterion::Output {
            self.last_dt = dt;
        }
        *self.dt_counts.entry(vote.criterion).or_insert(0) += 1;
        self.check_physical()?;
        Ok(vote)
    }

    /// Steps until `t_limit` is reached.
    pub fn advance_to(&mut self, t_limit: f64) -> Result<(), SimError> {
        while self.time < t_limit {
            self.step(t_limit)?;
        }
        Ok(())
    }

    /// Kinetic, internal and total energy, J.
    pub fn energy(&self) -> Energy {
        let p = &self.particles;
        let kinetic = p.kinetic_energy();
        let internal = p.internal_energy();
        let elastic = p.stress.as_ref().map_or(0.0, |st| {
            stress::elastic_energy(st, &p.m, &p.rho, &p.material, &self.models.strength)
        });
        Energy {
            kinetic,
            internal,
            elastic,
            boundary_work: self.boundary_work,
            total: kinetic + internal + self.boundary_work,
        }
    }
}

/// An energy budget, J (per unit area in 1D, per unit length in 2D).
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub struct Energy {
    /// Σ ½ m v².
    pub kinetic: f64,
    /// Σ m e.
    pub internal: f64,
    /// Σ (m/ρ) S:S/(4G), the deviatoric elastic energy: a part of `internal` (the energy
    /// equation carries the deviatoric work), reported for information.
    pub elastic: f64,
    /// Work done on fixed particles (walls, clamps, ghost layers), J.
    pub boundary_work: f64,
    /// kinetic + internal + boundary work.
    pub total: f64,
}
