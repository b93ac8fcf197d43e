//! The conservation ledger of a [`RigidSide`] (`crate::coupling::ledger`): its origin and
//! scales at the start, and a row of mass, momenta and energies over SPH particles, frozen
//! fragments and rigid bodies at any time.

use super::RigidSide;
use crate::coupling::freeze::pad;
use crate::coupling::ledger::LedgerRow;
use crate::rigid::BodyId;
use crate::sim::Simulation;
use nalgebra::{Point3, Vector3};

impl<const D: usize> RigidSide<D> {
    /// The ledger's origin (the centre of mass at the start) and its momentum scales.
    pub(super) fn start_ledger(&mut self, sim: &Simulation<D>) {
        let p = &sim.particles;
        let (mut m, mut first) = (0.0, Vector3::zeros());
        for i in (0..p.len()).filter(|&i| !p.fixed[i]) {
            m += p.m[i];
            first += pad(&p.x[i]) * p.m[i];
        }
        if let Some(c) = &self.bodies {
            let t = c.world.totals(&Point3::origin());
            let x = c.world.center_of_mass();
            m += t.mass;
            first += x.coords * t.mass;
        }
        let x0 = if m > 0.0 { first / m } else { first };
        self.state.origin = x0.into();
        let (mut ps, mut ls) = (0.0, 0.0);
        for i in (0..p.len()).filter(|&i| !p.fixed[i]) {
            let v = pad(&p.v[i]).norm();
            ps += p.m[i] * v;
            ls += p.m[i] * (pad(&p.x[i]) - x0).norm() * v;
        }
        self.state.scales = (ps, ls);
    }

    /// The ledger row of the present state ([`crate::coupling::ledger`]).
    pub fn ledger_row(&self, sim: &Simulation<D>) -> LedgerRow {
        let x0 = Vector3::from(self.state.origin);
        let p = &sim.particles;
        let mut r = LedgerRow {
            time_s: sim.time,
            ..Default::default()
        };
        let (mut mom, mut ang) = (Vector3::zeros(), Vector3::zeros());
        for i in (0..p.len()).filter(|&i| !p.fixed[i]) {
            let v = pad(&p.v[i]);
            r.mass_kg += p.m[i];
            mom += v * p.m[i];
            ang += (pad(&p.x[i]) - x0).cross(&v) * p.m[i];
            r.kinetic_sph_j += 0.5 * p.m[i] * v.norm_squared();
            r.sph_particles += 1;
        }
        let energy = sim.energy();
        // Fixed particles (boundary copies, satellite walls) are not integrated.
        r.internal_j = (0..p.len())
            .filter(|&i| !p.fixed[i])
            .map(|i| p.m[i] * p.e[i])
            .sum();
        r.elastic_j = energy.elastic;
        r.boundary_work_j = energy.boundary_work;
        for f in &self.state.frozen {
            let q = &f.particles;
            r.internal_j += q.internal_energy();
            if let Some(st) = &q.stress {
                r.elastic_j += crate::sph::stress::elastic_energy(
                    st,
                    &q.m,
                    &q.rho,
                    &q.material,
                    sim.strength_table(),
                );
            }
        }
        r.frozen_particles = self.frozen_particles();
        if let Some(c) = &self.bodies {
            let t = c.world.totals(&Point3::from(x0));
            r.mass_kg += t.mass - c.components.woken_mass;
            mom += t.linear_momentum - c.components.woken_momentum;
            ang += t.angular_momentum
                - (c.components.woken_angular - x0.cross(&c.components.woken_momentum));
            r.rigid_translational_j = t.kinetic_translational;
            r.rigid_rotational_j = t.kinetic_rotational;
            r.rigid_bodies = (0..c.world.body_count())
                .filter(|&k| c.world.is_active(BodyId(k)))
                .count();
        }
        r.momentum = mom.into();
        r.angular_momentum = ang.into();
        r.moved_at_freeze_j = self.state.stats.heat_at_freeze;
        r.moved_at_wake_j = self.state.stats.energy_at_wake;
        r.total_j = r.kinetic_sph_j
            + r.internal_j
            + r.rigid_translational_j
            + r.rigid_rotational_j
            + r.boundary_work_j;
        r
    }

    /// Appends the present state to the ledger.
    pub fn record(&mut self, sim: &Simulation<D>) {
        let row = self.ledger_row(sim);
        self.state.ledger.push(row);
    }

    /// The largest drifts of the ledger so far.
    pub fn drift(&self) -> crate::coupling::ledger::LedgerDrift {
        crate::coupling::ledger::drift(&self.state.ledger, self.state.scales.0, self.state.scales.1)
    }
}
