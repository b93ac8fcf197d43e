//! The rigid side as a package of the step ([`crate::sim::Package`]): wakes before the votes,
//! its rigid-only vote, the rigid world moved before the step (with the rings' first force in
//! a coupled step) and the rings' impulse, the counters and the freeze check after it.

use super::*;
use crate::sim::{Package, Vote};

impl<const D: usize> Package<D> for RigidSide<D> {
    fn name(&self) -> &'static str {
        "rigid"
    }

    /// In rigid-only time, the frozen fragments due to wake (true when one woke); else the
    /// frozen fragments predicted to meet SPH matter within the look-ahead of the coming SPH
    /// step (true when one woke), then the satellite's components (their wakes do not end the
    /// step: the SPH step goes on with the woken matter).
    fn prepare(&mut self, sim: &mut Simulation<D>, t_limit: f64) -> Result<bool, SimError> {
        if self.rigid_only(sim) {
            return self.wake_frozen(sim, None);
        }
        if !self.state.frozen.is_empty() {
            let dt = sim.propose_dt(t_limit).dt;
            if self.wake_frozen(sim, Some(dt))? {
                return Ok(true);
            }
        }
        self.stepped = sim.particles.len() as u64;
        if let Some(c) = self.bodies.as_mut() {
            c.wake_components(sim)?;
        }
        Ok(false)
    }

    fn vote(&self, sim: &Simulation<D>, t_limit: f64) -> Option<Vote> {
        self.rigid_vote(sim, t_limit).map(|v| Vote::Rigid {
            dt: v.dt,
            criterion: v.criterion,
        })
    }

    fn before_step(&mut self, sim: &mut Simulation<D>, vote: &Vote) -> Result<(), SimError> {
        let Some(c) = self.bodies.as_mut() else {
            return Ok(());
        };
        match *vote {
            Vote::Sph(v) => c.before_sph_step(sim, v.dt),
            Vote::Rigid { dt, .. } => c.step_world(dt),
        }
        Ok(())
    }

    fn after_step(&mut self, sim: &mut Simulation<D>, vote: &Vote) -> Result<(), SimError> {
        match *vote {
            Vote::Sph(v) => {
                if let Some(c) = self.bodies.as_mut() {
                    c.after_sph_step(sim, v.dt);
                }
                self.state.stats.sph_steps += 1;
                self.state.stats.sph_particle_steps += self.stepped;
                if let Some(o) = self.options {
                    self.state.since_check += 1;
                    if self.state.since_check >= o.check_every {
                        self.state.since_check = 0;
                        self.freeze_check(sim, &o)?;
                    }
                }
            }
            Vote::Rigid { dt, .. } => {
                let s = &mut self.state.stats;
                s.rigid_only_steps += 1;
                s.rigid_only_time += dt;
                s.largest_rigid_step = s.largest_rigid_step.max(dt);
            }
        }
        Ok(())
    }
}
