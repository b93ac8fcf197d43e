//! `Simulation`: owns the matter of a scene and its step loop.
//!
//! One step is a short list of named stages (SWIFT's order):
//! `kick_drift → sort_and_neighbours → density → eos → forces → kick → vote`.
//! Only what the scene needs runs: summation density only when the deck asks for it (else ρ is
//! integrated by continuity), artificial viscosity only when α or β is non-zero, dh/dt only with
//! variable h. Each stage is timed for `breakup bench` and `summary.json`.

use crate::material::strength::StrengthParams;
use crate::material::Material;
use crate::sph::compatible::{self, KickRates, PairWork};
use crate::sph::equations::{self, ForceOptions};
use crate::sph::integrator::{self, HalfStep};
use crate::sph::kernel::{
    CubicSpline, Kernel, KernelShape, QuinticSpline, WendlandC2, WendlandC4, WendlandC6,
};
use crate::sph::neighbors::NeighborList;
use crate::sph::solid::{self, SolidOptions};
use crate::sph::stress::{self, StressFields};
use crate::sph::switches::{self, ViscosityScale};
use crate::sph::timestep::{self, Criterion, DtVote, TimestepOptions};
use crate::sph::verlet::VerletList;
use crate::sph::walls::{self, Walls};
use crate::sph::Particles;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::time::Instant;

pub mod limiter;
pub mod package;
mod particle_set;
mod state;
pub mod stepper;
pub use limiter::{Limiter, RigidCriterion};
pub use package::{Hydro, Package, Taken, Vote};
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

/// A run that cannot go on.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SimError {
    /// A material's strength constants are unusable.
    #[error("material `{material}`: {message}")]
    Material {
        /// Material name.
        material: String,
        /// What is wrong.
        message: String,
    },
    /// A field became non-finite or a density non-positive.
    #[error("non-physical state at step {step} (t = {time:.6e} s): particle {particle} of material `{material}` has {field} = {value}")]
    NonPhysical {
        /// Step number.
        step: u64,
        /// Simulated time, s.
        time: f64,
        /// Particle id.
        particle: u64,
        /// Material name.
        material: String,
        /// Field name.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The time step fell below the allowed fraction of its first value.
    #[error("time step collapsed at step {step} (t = {time:.6e} s): dt = {dt:.3e} s < {floor:.3e} s, limited by {criterion} at particle {particle} of material `{material}`")]
    TimestepCollapse {
        /// Step number.
        step: u64,
        /// Simulated time, s.
        time: f64,
        /// The step, s.
        dt: f64,
        /// The floor it fell below, s.
        floor: f64,
        /// Limiting criterion.
        criterion: &'static str,
        /// Limiting particle id.
        particle: u64,
        /// Its material.
        material: String,
    },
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
    /// The first kick's energy rates E0 + dt E1 (compatible energy; empty otherwise).
    kick_rates: KickRates,
    /// Strength constants per material (`None` for fluids); empty when no material has strength.
    strength: Vec<Option<StrengthParams>>,
    /// Work done on fixed particles so far, J (trapezoidal in time).
    pub boundary_work: f64,
    /// Damage constants per material (empty when no material has a damage model).
    damage: Vec<Option<crate::material::damage::Damage>>,
}

impl<const D: usize> Simulation<D> {
    /// Assembles the simulation (materials resolved, strength fields allocated) without
    /// evaluating any derivative.
    fn build(
        mut particles: Particles<D>,
        materials: Vec<Material>,
        options: SphOptions,
    ) -> Result<Self, SimError> {
        let mut strength = Vec::new();
        for m in &materials {
            let s = match &m.strength {
                Some(s) => Some(s.resolve(m).map_err(|e| SimError::Material {
                    material: m.name.clone(),
                    message: e.to_string(),
                })?),
                None => None,
            };
            strength.push(s);
        }
        let mut damage = Vec::new();
        for m in &materials {
            damage.push(match &m.damage {
                Some(d) => Some(d.resolve(m).map_err(|e| SimError::Material {
                    material: m.name.clone(),
                    message: e.to_string(),
                })?),
                None => None,
            });
        }
        if damage.iter().all(Option::is_none) {
            damage.clear();
        }
        if strength.iter().any(Option::is_some) {
            if particles.stress.is_none() {
                let spacing = (0..particles.len())
                    .map(|i| {
                        let rho0 = materials[particles.material[i] as usize].rho0;
                        (particles.m[i] / rho0).powf(1.0 / D as f64)
                    })
                    .collect();
                particles.stress = Some(StressFields::new(spacing));
            }
            let unseeded = particles
                .stress
                .as_ref()
                .is_some_and(|st| st.flaws.is_none());
            if unseeded && crate::sph::fracture::needs_flaws(&damage) {
                let p = &particles;
                let volume: Vec<f64> = (0..p.len()).map(|i| p.m[i] / p.rho[i]).collect();
                let flaws =
                    crate::sph::fracture::seed_flaws(&p.id, &p.material, &volume, &damage, 0);
                if let Some(st) = particles.stress.as_mut() {
                    st.flaws = Some(flaws);
                }
            }
        } else {
            strength.clear();
            particles.stress = None;
        }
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
            kick_rates: KickRates::default(),
            strength,
            boundary_work: 0.0,
            damage,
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

    fn evaluate(&mut self) {
        match self.options.kernel {
            Kernel::CubicSpline => self.evaluate_with::<CubicSpline>(),
            Kernel::WendlandC2 => self.evaluate_with::<WendlandC2>(),
            Kernel::WendlandC4 => self.evaluate_with::<WendlandC4>(),
            Kernel::WendlandC6 => self.evaluate_with::<WendlandC6>(),
            Kernel::QuinticSpline => self.evaluate_with::<QuinticSpline>(),
        }
    }

    /// Neighbours, density, EOS and forces at the current positions.
    fn evaluate_with<K: KernelShape>(&mut self) {
        let t0 = Instant::now();
        // The Verlet list is rebuilt (and the particles sorted by cell) only when it no longer
        // holds every pair ([`VerletList`]). The exact list is filtered from it for the gather
        // loops (summation density, the fluid forces); the solid loop skips the candidates
        // beyond the support itself, with the same test, at no extra pass over memory.
        let perm = if self.verlet.holds(&self.particles) {
            None
        } else {
            self.verlet.rebuild(&mut self.particles)
        };
        if let Some(perm) = &perm {
            self.half.permute(perm);
            crate::sph::particles::apply(&mut self.alpha, perm);
        }
        let gather =
            self.options.density == DensityMode::Summation || self.particles.stress.is_none();
        if gather {
            self.neighbors = self.verlet.exact(&self.particles);
        }
        let t1 = Instant::now();
        if self.options.density == DensityMode::Summation {
            equations::summation_density::<D, K>(&mut self.particles, &self.neighbors);
            if !self.options.walls.is_empty() {
                walls::add_ghost_density::<D, K>(
                    &mut self.particles,
                    &self.neighbors,
                    &self.options.walls,
                );
            }
            if self.adaptive_h() {
                self.update_h_from_density(perm.as_deref());
            }
        }
        let t2 = Instant::now();
        equations::update_eos(&mut self.particles, &self.materials);
        let t3 = Instant::now();
        let wall_list = self.options.walls;
        let scale = self.viscosity_scale::<K>(gather);
        let mut work = if self.options.compatible_energy {
            let maps = walls::ghost_velocity_maps::<D>(&wall_list);
            self.work.reset(self.particles.len(), maps);
            Some(&mut self.work)
        } else {
            None
        };
        match self.particles.stress.take() {
            None => {
                equations::forces_scaled::<D, K>(
                    &mut self.particles,
                    &self.neighbors,
                    &self.options.forces,
                    &scale,
                    work.as_deref_mut(),
                );
                if !wall_list.is_empty() {
                    let g = walls::GhostOptions {
                        forces: &self.options.forces,
                        solid: &self.options.solid,
                        scale: &scale,
                    };
                    walls::add_ghost_forces::<D, K>(
                        &mut self.particles,
                        None,
                        &self.neighbors,
                        &g,
                        &wall_list,
                        work,
                    );
                }
            }
            Some(mut st) => {
                let p = &mut self.particles;
                stress::add_shear_to_sound_speed(&mut p.c, &p.rho, &p.material, &self.strength);
                let nl = if gather {
                    &self.neighbors
                } else {
                    self.verlet.candidates()
                };
                solid::solid_forces_scaled::<D, K>(
                    p,
                    &mut st,
                    nl,
                    &self.options.forces,
                    &self.options.solid,
                    &scale,
                );
                if !wall_list.is_empty() {
                    walls::add_ghost_forces::<D, K>(
                        p,
                        Some(&mut st),
                        nl,
                        &walls::GhostOptions {
                            forces: &self.options.forces,
                            solid: &self.options.solid,
                            scale: &scale,
                        },
                        &wall_list,
                        None,
                    );
                }
                stress::update_stress_rates(&mut st, &p.material, &self.strength);
                p.stress = Some(st);
            }
        }
        let t4 = Instant::now();
        self.next_vote = timestep::vote(
            &self.particles,
            &self.options.timestep,
            &self.options.forces.viscosity,
        );
        self.timers.neighbours += (t1 - t0).as_secs_f64();
        self.timers.density += (t2 - t1).as_secs_f64();
        self.timers.eos += (t3 - t2).as_secs_f64();
        self.timers.forces += (t4 - t3).as_secs_f64();
        self.timers.integration += t4.elapsed().as_secs_f64();
    }

    /// The viscosity switches' factors for this evaluation (identity when both are off).
    /// Balsara's f needs the strength fields out of the particles (called before the forces).
    fn viscosity_scale<K: KernelShape>(&self, gather: bool) -> ViscosityScale {
        let visc = &self.options.forces.viscosity;
        let mut scale = ViscosityScale::default();
        if visc.balsara {
            let nl = if gather {
                &self.neighbors
            } else {
                self.verlet.candidates()
            };
            scale.balsara = switches::balsara_factors::<D, K>(&self.particles, nl);
        }
        if visc.time_dependent.is_some() && visc.alpha > 0.0 {
            scale.alpha = self.alpha.iter().map(|a| a / visc.alpha).collect();
        }
        scale
    }

    /// E0 and E1 of the next first kick from the last evaluation (compatible energy only).
    pub(crate) fn refresh_kick_rates(&mut self) {
        if self.options.compatible_energy {
            self.kick_rates = compatible::kick_rates(&self.work, &self.particles);
        }
    }

    /// Σ over fixed particles of m de/dt, W: the power the moving matter delivers to them.
    fn boundary_power(&self) -> f64 {
        let p = &self.particles;
        (0..p.len())
            .filter(|&i| p.fixed[i])
            .map(|i| p.m[i] * p.dedt[i])
            .sum()
    }

    /// Radial return of the deviatoric stress (no-op without strength).
    fn plastic_return(&mut self, accumulate: bool) {
        let p = &mut self.particles;
        if let Some(st) = p.stress.as_mut() {
            let ctx = stress::ReturnCtx {
                material: &p.material,
                e: &p.e,
                p: &p.p,
                strength: &self.strength,
                damage: &self.damage,
            };
            stress::plastic_return(st, &ctx, accumulate);
        }
    }

    /// Grady–Kipp tensile damage over the step just taken (no-op without flaws).
    fn grow_tensile_damage(&mut self, dt: f64) {
        let p = &mut self.particles;
        if let Some(st) = p.stress.as_mut() {
            let ctx = crate::sph::fracture::FractureCtx {
                material: &p.material,
                p: &p.p,
                c: &p.c,
                rho: &p.rho,
                h: &p.h,
                strength: &self.strength,
                damage: &self.damage,
            };
            crate::sph::fracture::grow_damage(st, &ctx, dt);
        }
    }

    /// True when a material has a damage model.
    pub fn has_damage(&self) -> bool {
        !self.damage.is_empty()
    }

    /// Strength constants per material (empty when the scene has no solid).
    pub fn strength_table(&self) -> &[Option<StrengthParams>] {
        &self.strength
    }

    /// Variable h with summation density ties h to the density (Monaghan 2005 §4.1) instead of
    /// integrating dh/dt, so that h and ρ cannot drift apart.
    fn adaptive_h(&self) -> bool {
        self.options.forces.variable_h && self.options.density == DensityMode::Summation
    }

    /// h_i = η_i (m_i/ρ_i)^(1/D), using the density just summed with the previous h (one fixed-
    /// point iteration per step). `perm` is the reordering applied this step, if any.
    fn update_h_from_density(&mut self, perm: Option<&[u32]>) {
        if let Some(perm) = perm {
            crate::sph::particles::apply(&mut self.eta, perm);
        }
        let p = &mut self.particles;
        let inv_d = 1.0 / D as f64;
        for i in 0..p.len() {
            if !p.fixed[i] {
                p.h[i] = self.eta[i] * (p.m[i] / p.rho[i]).powf(inv_d);
            }
        }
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
        self.plastic_return(false);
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
        self.plastic_return(true);
        self.grow_tensile_damage(dt);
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

    fn material_name(&self, m: u32) -> String {
        self.materials
            .get(m as usize)
            .map(|m| m.name.clone())
            .unwrap_or_else(|| "-".into())
    }

    /// Stops on the first (lowest slot) particle with a non-finite field or ρ ≤ 0.
    fn check_physical(&self) -> Result<(), SimError> {
        let p = &self.particles;
        let bad = (0..p.len()).find_map(|i| {
            let fields: [(&'static str, f64); 4] = [
                ("density", p.rho[i]),
                ("internal_energy", p.e[i]),
                ("pressure", p.p[i]),
                ("smoothing_length", p.h[i]),
            ];
            for (name, v) in fields {
                if !v.is_finite() || (name == "density" && v <= 0.0) {
                    return Some((i, name, v));
                }
            }
            for k in 0..D {
                if !p.x[i][k].is_finite() {
                    return Some((i, "position", p.x[i][k]));
                }
                if !p.v[i][k].is_finite() {
                    return Some((i, "velocity", p.v[i][k]));
                }
            }
            None
        });
        match bad {
            None => Ok(()),
            Some((i, field, value)) => Err(SimError::NonPhysical {
                step: self.step,
                time: self.time,
                particle: p.id[i],
                material: self.material_name(p.material[i]),
                field,
                value,
            }),
        }
    }

    /// Kinetic, internal and total energy, J.
    pub fn energy(&self) -> Energy {
        let p = &self.particles;
        let kinetic = p.kinetic_energy();
        let internal = p.internal_energy();
        let elastic = p.stress.as_ref().map_or(0.0, |st| {
            stress::elastic_energy(st, &p.m, &p.rho, &p.material, &self.strength)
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
