//! The evaluation of a [`Simulation`] at the current positions, in stages (SWIFT's order):
//! neighbours (the Verlet list rebuilt, and the particles sorted by cell, only when it no
//! longer holds every pair), summation density (only when the deck asks for it), the equation
//! of state, the pair forces (the fluid loop, or the solid loop when the particles carry stress
//! fields) between the hooks of the step's physics packages ([`super::physics`]), and the
//! particles' time-step vote. Each stage is timed.

use super::{DensityMode, Simulation};
use crate::sph::compatible;
use crate::sph::equations;
use crate::sph::gradient::{Correction, FluidGradient};
use crate::sph::kernel::{
    CubicSpline, Kernel, KernelShape, QuinticSpline, WendlandC2, WendlandC4, WendlandC6,
};
use crate::sph::solid;
use crate::sph::switches::{self, ViscosityScale};
use crate::sph::timestep;
use crate::sph::walls;
use std::time::Instant;

impl<const D: usize> Simulation<D> {
    pub(super) fn evaluate(&mut self) {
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
        for ph in &self.physics {
            ph.before_forces(&mut self.particles, &self.models);
        }
        let none = Correction::none();
        match self.particles.stress.take() {
            None => {
                // The fluid loop's corrected gradient (`sph.fluid_gradient`) from the exact list.
                let corr = match self.options.forces.gradient {
                    FluidGradient::Corrected => {
                        Correction::compute::<K>(&self.particles, &self.neighbors, &wall_list)
                    }
                    FluidGradient::Kernel => Correction::none(),
                };
                equations::forces_scaled::<D, K>(
                    &mut self.particles,
                    &self.neighbors,
                    &self.options.forces,
                    &scale,
                    &corr,
                    work.as_deref_mut(),
                );
                if !wall_list.is_empty() {
                    let g = walls::GhostOptions {
                        forces: &self.options.forces,
                        solid: &self.options.solid,
                        scale: &scale,
                        gradient: &corr,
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
                let nl = if gather {
                    &self.neighbors
                } else {
                    self.verlet.candidates()
                };
                solid::solid_forces_in::<D, K>(
                    p,
                    &mut st,
                    nl,
                    &self.options.forces,
                    &self.options.solid,
                    &scale,
                    &mut self.solid_work,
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
                            gradient: &none,
                        },
                        &wall_list,
                        None,
                    );
                }
                p.stress = Some(st);
            }
        }
        for ph in &self.physics {
            ph.after_forces(&mut self.particles, &self.models);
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

    /// Variable h with summation density ties h to the density (Monaghan 2005 §4.1) instead of
    /// integrating dh/dt, so that h and ρ cannot drift apart.
    pub(super) fn adaptive_h(&self) -> bool {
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
}
