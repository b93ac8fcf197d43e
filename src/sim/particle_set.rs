//! The particle set of a [`Simulation`] changing mid-run: matter added (woken from a rigid
//! body), removed (frozen into one) or put back, with the strength fields, flaws and derivatives
//! that go with it.

use super::{SimError, Simulation};
use crate::sph::particles::NewParticle;
use crate::sph::stress::StressFields;
use crate::sph::timestep;
use crate::sph::Particles;

impl<const D: usize> Simulation<D> {
    /// Appends particles mid-run (matter woken from a rigid body, [`crate::coupling::wake`])
    /// with ids `first_id, first_id + 1, …` (the caller knows the ids in use, frozen matter's
    /// included): zeroed strength fields with their lattice spacing, h ratio η kept with
    /// variable h, then the derivatives are evaluated again so the next step's first kick sees
    /// them.
    pub fn add_particles(&mut self, new: &[NewParticle<D>], first_id: u64) -> Result<(), SimError> {
        if new.is_empty() {
            return Ok(());
        }
        let spacing: Vec<f64> = new
            .iter()
            .map(|q| (q.m / self.materials[q.material as usize].rho0).powf(1.0 / D as f64))
            .collect();
        for (k, (q, dx)) in new.iter().zip(&spacing).enumerate() {
            self.particles.push(*q);
            if let Some(id) = self.particles.id.last_mut() {
                *id = first_id + k as u64;
            }
            if self.adaptive_h() {
                self.eta.push(q.h / dx);
            }
            if !self.alpha.is_empty() {
                self.alpha.push(self.options.forces.viscosity.alpha);
            }
        }
        let old = self.particles.len() - new.len();
        if let Some(st) = self.particles.stress.as_mut() {
            st.extend_zeroed(&spacing);
        }
        self.seed_added_flaws(old);
        self.evaluate();
        self.refresh_kick_rates();
        self.check_physical()
    }

    /// Takes the particles where `take` is true (one flag per slot) out of the solver, every
    /// field with them: a fragment that freezes into a rigid body
    /// ([`crate::coupling::rigid_side`]). The rest keep their derivatives (a freezing fragment
    /// has no neighbour of other matter, so no remaining force changes); only the time-step
    /// vote is taken again without them.
    pub fn remove_particles(&mut self, take: &[bool]) -> Particles<D> {
        if take.len() != self.particles.len() || !take.iter().any(|&t| t) {
            return Particles {
                stress: self
                    .particles
                    .stress
                    .as_ref()
                    .map(|_| StressFields::new(Vec::new())),
                ..Default::default()
            };
        }
        let out = self.particles.split_off(take);
        if !self.eta.is_empty() {
            crate::sph::particles::split_by(&mut self.eta, take);
        }
        if !self.alpha.is_empty() {
            crate::sph::particles::split_by(&mut self.alpha, take);
        }
        if !self.kick_rates.e0.is_empty() {
            crate::sph::particles::split_by(&mut self.kick_rates.e0, take);
            crate::sph::particles::split_by(&mut self.kick_rates.e1, take);
        }
        self.next_vote = timestep::vote(
            &self.particles,
            &self.options.timestep,
            &self.options.forces.viscosity,
        );
        out
    }

    /// Puts particles taken out by [`remove_particles`](Self::remove_particles) back into the
    /// solver (a frozen fragment woken, ids and every field kept), then evaluates the
    /// derivatives so the next step's first kick sees them.
    pub fn insert_particles(&mut self, p: Particles<D>) -> Result<(), SimError> {
        if p.is_empty() {
            return Ok(());
        }
        if self.adaptive_h() {
            let inv_d = 1.0 / D as f64;
            self.eta
                .extend((0..p.len()).map(|i| p.h[i] / (p.m[i] / p.rho[i]).powf(inv_d)));
        }
        if !self.alpha.is_empty() {
            let alpha_max = self.options.forces.viscosity.alpha;
            self.alpha.extend(std::iter::repeat_n(alpha_max, p.len()));
        }
        self.particles.append(p);
        self.evaluate();
        self.refresh_kick_rates();
        self.check_physical()
    }

    /// Advances the clock by `dt` without an SPH step: the rigid world alone moved (no active
    /// particle, [`crate::coupling::rigid_side`]'s event-driven time). Not counted in `step`.
    pub fn advance_idle(&mut self, dt: f64, t_limit: f64) {
        self.time = if self.time + dt >= t_limit {
            t_limit
        } else {
            self.time + dt
        };
    }

    /// Number of particles that are integrated (not fixed).
    pub fn active_particles(&self) -> usize {
        self.particles.fixed.iter().filter(|&&f| !f).count()
    }

    /// Flaws for the particles in slots `old..` (just added), drawn from a stream of their own
    /// (keyed by the first new particle's id) so that no two additions share flaws.
    fn seed_added_flaws(&mut self, old: usize) {
        let p = &mut self.particles;
        let Some(st) = p.stress.as_mut() else {
            return;
        };
        let Some(flaws) = st.flaws.as_mut() else {
            return;
        };
        let volume: Vec<f64> = (old..p.id.len()).map(|i| p.m[i] / p.rho[i]).collect();
        let stream = 1 + p.id[old];
        let added = crate::sph::fracture::seed_flaws(
            &p.id[old..],
            &p.material[old..],
            &volume,
            &self.models.damage,
            stream,
        );
        flaws.count[old..].copy_from_slice(&added.count);
        flaws.eps_min[old..].copy_from_slice(&added.eps_min);
        flaws.eps_max[old..].copy_from_slice(&added.eps_max);
    }
}
