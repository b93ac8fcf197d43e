//! Rigid-only time (module doc of [`super`], **Event-driven time**): with no active SPH
//! particle the rigid world alone advances, in steps that end at the next output, short of the
//! earliest predicted wake, into slow contacts in short steps, and within the rotation and
//! swing bounds of every body. The vote and its criteria ([`RigidCriterion`]).

use super::*;

/// A rigid-only step and what set it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct RigidVote {
    /// The step, s.
    pub dt: f64,
    /// What set it.
    pub criterion: RigidCriterion,
}

impl RigidVote {
    /// Takes `dt` with its criterion when it is shorter (`f64::min`'s result, a NaN ignored).
    fn lower(&mut self, dt: f64, criterion: RigidCriterion) {
        if dt < self.dt {
            *self = RigidVote { dt, criterion };
        }
    }
}

impl<const D: usize> RigidSide<D> {
    /// True when the rigid world alone advances: freezing is on, no particle is active and
    /// the world exists.
    pub(super) fn rigid_only(&self, sim: &Simulation<D>) -> bool {
        self.freezes() && self.bodies.is_some() && sim.active_particles() == 0
    }

    /// The rigid-only step that does not pass `t_limit` (module doc), `None` outside
    /// rigid-only time.
    pub(super) fn rigid_vote(&self, sim: &Simulation<D>, t_limit: f64) -> Option<RigidVote> {
        let o = self.options?;
        let c = self.bodies.as_ref()?;
        if sim.active_particles() > 0 {
            return None;
        }
        let mut vote = RigidVote {
            dt: t_limit - sim.time,
            criterion: RigidCriterion::Output,
        };
        self.rotation_bounds(c, &o, &mut vote);
        self.meeting_bounds(c, &o, sim.options.timestep.cfl, &mut vote);
        let remaining = t_limit - sim.time;
        vote.dt = vote.dt.max(f64::MIN_POSITIVE);
        if remaining < vote.dt {
            vote = RigidVote {
                dt: remaining,
                criterion: RigidCriterion::Output,
            };
        }
        Some(vote)
    }

    /// Rotation bounds of a rigid-only step (module doc): `max_rotation` in 3D, and the swing
    /// of every active body's extremities.
    fn rotation_bounds(&self, c: &Bodies, o: &HandoverOptions, vote: &mut RigidVote) {
        let w = &c.world;
        let h_of: BTreeMap<usize, f64> = self
            .state
            .frozen
            .iter()
            .map(|f| (f.body, f.h_max))
            .collect();
        for k in (0..w.body_count()).filter(|&k| w.is_active(BodyId(k))) {
            // A welded body swings about its weld's centre of mass.
            let (Some((_, a)), Some(com)) = (w.velocity(BodyId(k)), w.weld_center(BodyId(k)))
            else {
                continue;
            };
            let spin = a.norm();
            if spin == 0.0 {
                continue;
            }
            if D == 3 {
                vote.lower(o.max_rotation / spin, RigidCriterion::Rotation);
            }
            let com = rapier3d_f64::math::Vector::new(com.x, com.y, com.z);
            let extent = w
                .shapes(BodyId(k))
                .iter()
                .map(|(shape, pose)| {
                    let b = shape.compute_aabb(&(*pose).into());
                    (b.center() - com).length() + b.half_extents().length()
                })
                .fold(0.0, f64::max);
            let h = h_of.get(&k).copied().unwrap_or(c.h());
            if extent > 0.0 && h > 0.0 {
                vote.lower(h / (spin * extent), RigidCriterion::Swing);
            }
        }
    }

    /// Next meeting of a frozen fragment with any body: stop short of it by its guard (a fast
    /// one wakes there; a slow contact is stepped onto by rapier in short steps).
    fn meeting_bounds(&self, c: &Bodies, o: &HandoverOptions, cfl: f64, vote: &mut RigidVote) {
        for f in &self.state.frozen {
            let b = BodyId(f.body);
            let Some((vb, _)) = c.world.velocity(b) else {
                continue;
            };
            let closing_max = vb.norm() + f.c_max;
            let dt_est = cfl * f.h_max / (f.c_max + closing_max).max(f64::MIN_POSITIVE);
            let guard = o.lookahead_steps * dt_est;
            if let Some((t, closing, _)) = self.nearest_body_hit(b, vote.dt, f.h_max) {
                let (step, criterion) = if closing >= f.wake_speed {
                    (t - guard, RigidCriterion::NextWake)
                } else {
                    // Slow contact: rapier needs steps short against the approach.
                    (
                        t.max(0.1 * f.h_max / closing.abs().max(1e-3)),
                        RigidCriterion::SlowContact,
                    )
                };
                vote.lower(step.max(dt_est), criterion);
            }
        }
    }
}
