//! Whether the debris field is final ([`RigidSide::final_field`]): no SPH matter is active and
//! no two bodies of the rigid world can ever meet at a closing speed at which one of them
//! would wake. The rest of the flight changes nothing a debris catalogue holds.
//!
//! Each body is bounded by a sphere about its centre of mass, of radius R the farthest corner
//! of its collider box from that centre: whatever it does about its centre, the body stays in
//! the sphere, and the centre moves on a straight line (no field acts on free debris). Two
//! bodies a, b with relative position r = c_b − c_a and velocity u = v_b − v_a
//! - are *slow* when |u| + |ω_a| R_a + |ω_b| R_b, the largest relative speed of any two of
//!   their points, is below the smaller of their wake speeds: a contact of theirs is a rapier
//!   contact, never a wake;
//! - else *never meet* when the closest approach of their centres, |r + u t*| with
//!   t* = max(0, −r·u/|u|²), is more than R_a + R_b.
//!
//! The field is final when every pair of bodies that are not parts of one weld is slow or
//! never meets. The test is conservative (a sphere holds a long body loosely, so a final field
//! may be declared a little later than it is), never early. The pair that failed last is
//! tried first at the next call, so that a field far from final costs one pair per check and a
//! final one the full n²/2 once.

use super::*;

/// Why the debris field is not final yet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NotFinal {
    /// Active SPH particles remain.
    ActiveParticles(usize),
    /// There is no rigid side (a scene without `[handover]` or bodies).
    NoRigidWorld,
    /// Bodies `a` and `b` may still meet, at a relative speed up to `speed` m/s, at or above
    /// `wake_speed`.
    Meeting {
        /// One body (index).
        a: usize,
        /// The other.
        b: usize,
        /// Bound of their relative speed, m/s.
        speed: f64,
        /// The smaller of their wake speeds, m/s.
        wake_speed: f64,
    },
}

/// A body's bounding sphere and motion.
#[derive(Clone, Copy, Debug)]
struct Ball {
    body: usize,
    centre: Vector3<f64>,
    radius: f64,
    v: Vector3<f64>,
    spin: f64,
    wake_speed: f64,
}

/// Whether two bodies can still meet fast enough to wake one (module doc).
fn may_meet(a: &Ball, b: &Ball) -> Option<(f64, f64)> {
    let u = b.v - a.v;
    let speed = u.norm() + a.spin * a.radius + b.spin * b.radius;
    let wake = a.wake_speed.min(b.wake_speed);
    if speed < wake {
        return None;
    }
    let r = b.centre - a.centre;
    let uu = u.norm_squared();
    let t = if uu > 0.0 {
        (-r.dot(&u) / uu).max(0.0)
    } else {
        0.0
    };
    let closest = (r + u * t).norm();
    (closest <= a.radius + b.radius).then_some((speed, wake))
}

impl<const D: usize> RigidSide<D> {
    /// `Ok(())` when the debris field is final (module doc), else why not.
    pub fn final_field(&mut self, sim: &Simulation<D>) -> Result<(), NotFinal> {
        let active = sim.active_particles();
        if active > 0 {
            return Err(NotFinal::ActiveParticles(active));
        }
        let c = self.bodies.as_ref().ok_or(NotFinal::NoRigidWorld)?;
        let balls = self.balls(c);
        let welded = |a: &Ball, b: &Ball| c.world.welded(BodyId(a.body), BodyId(b.body));
        let pair = |i: usize, j: usize| -> Option<NotFinal> {
            let (a, b) = (&balls[i], &balls[j]);
            if welded(a, b) {
                return None;
            }
            may_meet(a, b).map(|(speed, wake_speed)| NotFinal::Meeting {
                a: a.body,
                b: b.body,
                speed,
                wake_speed,
            })
        };
        let index: BTreeMap<usize, usize> =
            balls.iter().enumerate().map(|(i, b)| (b.body, i)).collect();
        if let Some((a, b)) = self.last_meeting {
            if let (Some(&i), Some(&j)) = (index.get(&a), index.get(&b)) {
                if let Some(why) = pair(i, j) {
                    return Err(why);
                }
            }
        }
        for i in 0..balls.len() {
            for j in i + 1..balls.len() {
                if let Some(why) = pair(i, j) {
                    self.last_meeting = Some((balls[i].body, balls[j].body));
                    return Err(why);
                }
            }
        }
        self.last_meeting = None;
        Ok(())
    }

    /// The bounding sphere, motion and wake speed of every body in the world. A frozen
    /// fragment's wake speed is its own, a satellite component's its link's; a body that is
    /// neither counts as waking on any contact (0).
    fn balls(&self, c: &Bodies) -> Vec<Ball> {
        let w = &c.world;
        let mut wake: BTreeMap<usize, f64> = c
            .components
            .links
            .iter()
            .map(|l| (l.body.0, l.wake_speed))
            .collect();
        wake.extend(self.state.frozen.iter().map(|f| (f.body, f.wake_speed)));
        (0..w.body_count())
            .filter_map(|k| {
                let id = BodyId(k);
                let (pose, com) = (w.pose(id)?, w.com(id)?);
                let (v, omega) = w.velocity(id)?;
                let (box_c, half) = w.local_box(id)?;
                let local_com = pose.inverse() * com;
                Some(Ball {
                    body: k,
                    centre: com.coords,
                    radius: (box_c - local_com).norm() + half.norm(),
                    v,
                    spin: omega.norm(),
                    wake_speed: wake.get(&k).copied().unwrap_or(0.0),
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ball(x: f64, vx: f64, radius: f64) -> Ball {
        Ball {
            body: 0,
            centre: Vector3::new(x, 0.0, 0.0),
            radius,
            v: Vector3::new(vx, 0.0, 0.0),
            spin: 0.0,
            wake_speed: 20.0,
        }
    }

    #[test]
    fn separating_disjoint_balls_never_meet_and_closing_ones_do() {
        // 1 m apart, radii 0.1 m: separating at 100 m/s they never meet; closing they do.
        assert_eq!(may_meet(&ball(0.0, 0.0, 0.1), &ball(1.0, 100.0, 0.1)), None);
        let m = may_meet(&ball(0.0, 0.0, 0.1), &ball(1.0, -100.0, 0.1));
        assert_eq!(m, Some((100.0, 20.0)));
        // Overlapping now, even while separating: not final yet.
        assert!(may_meet(&ball(0.0, 0.0, 0.1), &ball(0.15, 100.0, 0.1)).is_some());
    }

    #[test]
    fn a_pass_wide_of_the_other_never_meets_and_a_slow_meeting_is_no_wake() {
        let a = ball(0.0, 0.0, 0.1);
        let mut b = ball(1.0, -100.0, 0.1);
        b.centre.y = 0.25; // closest approach 0.25 m > 0.2 m
        assert_eq!(may_meet(&a, &b), None);
        b.centre.y = 0.15;
        assert!(may_meet(&a, &b).is_some());
        // The same meeting at 19 m/s (wake speed 20 m/s) is a rapier contact; spin counts.
        b.v.x = -19.0;
        assert_eq!(may_meet(&a, &b), None);
        b.spin = 20.0; // 19 + 20 x 0.1 = 21 m/s
        assert!(may_meet(&a, &b).is_some());
    }
}
