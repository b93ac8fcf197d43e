//! The freeze side of [`super::RigidSide`] (SPH → rigid, module doc of [`super`], rules 1–4′):
//! the groups, their dwell and bound clocks, the rigid fit and the bodies.

use super::*;

impl<const D: usize> RigidSide<D> {
    /// Checks every fragment against the freeze criteria (module doc) and freezes those that
    /// have met them for the dwell time.
    pub(super) fn freeze_check(
        &mut self,
        sim: &mut Simulation<D>,
        o: &HandoverOptions,
    ) -> Result<(), SimError> {
        let p = &sim.particles;
        let n = p.len();
        if n == 0 {
            return Ok(());
        }
        let dt = sim.propose_dt(f64::INFINITY).dt;
        let horizon = (o.check_every as f64 + o.lookahead_steps) * dt;
        let (mut msum, mut vbar) = (0.0, Vector::<D>::zeros());
        for i in 0..n {
            msum += p.m[i];
            vbar += p.v[i] * p.m[i];
        }
        if msum > 0.0 {
            vbar /= msum;
        }
        // Groups isolated from each other: within reach of nothing outside, now or within T.
        let reach: Vec<f64> = (0..n)
            .map(|i| {
                let margin = o.isolation_margin.unwrap_or(p.h[i]);
                p.h[i] + 0.5 * margin + (p.v[i] - vbar).norm() * horizon
            })
            .collect();
        let groups = groups_within(&p.x, &reach, &p.m);
        // Fixed particles that are boundary rings of a live body (rule 5: attached groups).
        let ring_of: BTreeMap<u64, BodyId> = match self.bodies.as_ref() {
            Some(c) => (0..c.boundary.len())
                .filter(|&k| c.world.is_active(c.boundary.body[k]))
                .map(|k| (c.boundary.id[k], c.boundary.body[k]))
                .collect(),
            None => BTreeMap::new(),
        };
        let mut members: Vec<Vec<usize>> = vec![Vec::new(); groups.count];
        let mut blocked = vec![false; groups.count];
        let mut holders: Vec<Vec<BodyId>> = vec![Vec::new(); groups.count];
        let mut rings: Vec<Vec<usize>> = vec![Vec::new(); groups.count];
        for i in 0..n {
            let f = groups.label[i] as usize;
            members[f].push(i);
            if p.fixed[i] {
                match ring_of.get(&p.id[i]) {
                    Some(&b) => {
                        holders[f].push(b);
                        rings[f].push(i);
                    }
                    None => blocked[f] = true,
                }
            }
        }
        for h in &mut holders {
            h.sort_unstable();
            h.dedup();
        }
        let now = sim.time;
        let mut dwell = BTreeMap::new();
        let mut bound = BTreeMap::new();
        let mut ready = Vec::new();
        let mut loose: Vec<Vec<usize>> = vec![Vec::new(); groups.count];
        for (f, idx) in members.iter_mut().enumerate() {
            if blocked[f] {
                continue;
            }
            let held = !holders[f].is_empty();
            // Held groups: the largest deviation from the rigid fit of the whole group (rings
            // included), and its speed. The largest, not the rms: a few particles struck by
            // debris in a large patch barely move the rms. Loose debris passing is left out
            // (rule 5′, `loose.rs`).
            let ring_fit = if held {
                let held_fit = self.held_fit(p, o, idx);
                loose[f] = held_fit.loose;
                let out = &loose[f];
                idx.retain(|&i| !p.fixed[i] && !out.contains(&i));
                held_fit.deviation
            } else {
                None
            };
            if idx.len() < o.min_particles.max(1) {
                continue;
            }
            let fit = self.fit(p, idx);
            let Some(fit) = fit else { continue };
            let key = idx.iter().map(|&i| p.id[i]).min().unwrap_or(0);
            let allowed = o.rigid_tolerance * fit.velocity.norm() + o.rigid_floor;
            if held {
                // Rule 5: a patch held by rings freezes onto their bodies when every particle
                // moves rigidly with them (the fit of the whole group, rings included).
                let Some((dev, speed)) = ring_fit else {
                    continue;
                };
                if dev > o.rigid_tolerance * speed + o.rigid_floor {
                    continue;
                }
                if self.dwelt(&mut dwell, key, idx.len(), now, o.dwell) {
                    ready.push((f, fit));
                }
                continue;
            }
            // Rule 4″: a group in exact equilibrium has no transient to wait out and freezes
            // without the dwell (a target standing at rest in its initial state).
            if in_equilibrium(p, idx) {
                ready.push((f, fit));
                continue;
            }
            // Rule 4′: bound if it has not grown by a spacing in the time a spread at the
            // relative tolerance would take to grow it by one (the floor is for vibration,
            // which does not spread; it does not shorten the window). Its clock runs whether
            // or not the group looks rigid at a check (an oscillation passes through rest).
            let (rg, spacing) = spread(p, idx, &fit.com);
            let spread_rate = o.rigid_tolerance * fit.velocity.norm();
            let window = o.dwell.max(spacing / spread_rate.max(f64::MIN_POSITIVE));
            let (b_since, rg0) = match self.state.bound.get(&key) {
                Some(&(t, count, r0)) if count == idx.len() && rg - r0 <= spacing => (t, r0),
                _ => (now, rg),
            };
            bound.insert(key, (b_since, idx.len(), rg0));
            if fit.residual_rms > allowed {
                if now - b_since >= window && now > b_since {
                    ready.push((f, fit));
                }
                continue;
            }
            if self.dwelt(&mut dwell, key, idx.len(), now, o.dwell) {
                ready.push((f, fit));
            }
        }
        self.state.dwell = dwell;
        self.state.bound = bound;
        if ready.is_empty() {
            return Ok(());
        }
        let sets = Groups {
            label: groups.label,
            members,
            holders,
            rings,
            loose,
        };
        self.freeze(sim, o, &sets, ready, horizon)
    }

    /// Carries group `key`'s dwell clock (same particle count) into `dwell` at `now`: true
    /// once it has run for `dwell_time`.
    fn dwelt(
        &self,
        dwell: &mut BTreeMap<u64, (f64, usize)>,
        key: u64,
        count: usize,
        now: f64,
        dwell_time: f64,
    ) -> bool {
        let since = match self.state.dwell.get(&key) {
            Some(&(t, n)) if n == count => t,
            _ => now,
        };
        dwell.insert(key, (since, count));
        now - since >= dwell_time
    }

    /// The rigid fit of particles `idx` of `p`.
    pub(super) fn fit(&self, p: &Particles<D>, idx: &[usize]) -> Option<RigidFit> {
        let x: Vec<Vector3<f64>> = idx.iter().map(|&i| pad(&p.x[i])).collect();
        let v: Vec<Vector3<f64>> = idx.iter().map(|&i| pad(&p.v[i])).collect();
        let m: Vec<f64> = idx.iter().map(|&i| p.m[i]).collect();
        let s: Vec<f64> = idx
            .iter()
            .map(|&i| (p.m[i] / p.rho[i]).powf(1.0 / D as f64))
            .collect();
        fit_rigid(&x, &v, &m, &s)
    }

    /// Freezes the `ready` fragments (label, fit) that no body is predicted to meet.
    fn freeze(
        &mut self,
        sim: &mut Simulation<D>,
        o: &HandoverOptions,
        sets: &Groups,
        ready: Vec<(usize, RigidFit)>,
        horizon: f64,
    ) -> Result<(), SimError> {
        let two_d = D == 2;
        let mut take = vec![false; sim.particles.len()];
        let mut chosen = Vec::new();
        let mut copies: Option<Particles<D>> = None;
        for (f, fit) in ready {
            let p = &sim.particles;
            let idx = &sets.members[f];
            let local: Vec<Point3<f64>> = idx
                .iter()
                .map(|&i| Point3::from(pad(&p.x[i]) - fit.com.coords))
                .collect();
            let s: Vec<f64> = idx
                .iter()
                .map(|&i| (p.m[i] / p.rho[i]).powf(1.0 / D as f64))
                .collect();
            let vol: Vec<f64> = idx.iter().map(|&i| p.m[i] / p.rho[i]).collect();
            let shape = fragment_collider(&local, &s, &vol, two_d);
            let materials: Vec<u32> = idx.iter().map(|&i| p.material[i]).collect();
            let wake_speed = self.wake_speed_of(o, &materials);
            let h_max = idx.iter().map(|&i| p.h[i]).fold(0.0, f64::max);
            // A body predicted within two kernel supports in the look-ahead at a closing speed
            // that would wake the fragment keeps it in SPH. A slower meeting does not: it
            // would be a rapier contact, as the wake rule leaves it (a patch lying against
            // the frame or board next to it, at a few m/s, never froze, and its SPH steps
            // never ended).
            let passing = &sets.loose[f];
            if self.loose_would_wake(p, passing, shape.as_ref(), &fit, wake_speed, horizon) {
                continue;
            }
            if let Some(c) = self.bodies.as_ref() {
                let pose = Isometry3::from_parts(
                    Translation3::from(fit.com.coords),
                    UnitQuaternion::identity(),
                );
                let shapes = [(shape.as_ref(), pose)];
                let target = 2.0 * (h_max + h_max.max(c.h()));
                let skip = &sets.holders[f];
                let hit = nearest_hit(&c.world, &shapes, &fit.velocity, skip, horizon, target);
                if hit.is_some_and(|(h, _)| h.closing_speed >= wake_speed) {
                    continue;
                }
            }
            let Some(body) = self.add_fragment_body(sim, o, &fit, shape) else {
                continue;
            };
            let welded = self.weld_to_holders(body, &sets.holders[f]);
            // Loose debris passing (rule 5′) keeps meeting the patch at a ring of it.
            if let Some(ring) = self.loose_ring(&sim.particles, idx, passing, body, &fit) {
                match copies.as_mut() {
                    Some(all) => all.append(ring),
                    None => copies = Some(ring),
                }
            }
            // The rings' forces of the last step had the patch and the loose particles as
            // partners: their pending half impulse ½dt F (boundary.rs) and the patch's go to
            // the holders, or momentum would drift.
            loose::pending_on_holders(&mut sim.particles, idx, &sets.rings[f]);
            for &i in idx {
                take[i] = true;
            }
            chosen.push((f, fit, body, wake_speed, welded));
        }
        if chosen.is_empty() {
            return Ok(());
        }
        let taken_labels: Vec<u32> = (0..take.len())
            .filter(|&i| take[i])
            .map(|i| sets.label[i])
            .collect();
        let mut removed = sim.remove_particles(&take);
        let mut labels = taken_labels;
        for (f, fit, body, wake_speed, welded) in chosen {
            let mask: Vec<bool> = labels.iter().map(|&l| l as usize == f).collect();
            let part = removed.split_off(&mask);
            labels.retain(|&l| l as usize != f);
            let count = part.len();
            let (mut frozen, mut heat) =
                FrozenFragment::freeze(body.0, part, &fit, sim.time, wake_speed);
            if let Some(loss) = welded {
                // The weld's inelastic merge (relative motion within the rigidity tolerance)
                // is heat of the frozen particles too.
                for e in frozen.particles.e.iter_mut() {
                    *e += loss / fit.mass;
                }
                heat += loss;
                self.state.stats.attached_freezes += 1;
            }
            self.state.stats.freezes += 1;
            self.state.stats.heat_at_freeze += heat;
            self.state.events.push(HandoverEvent::at(
                if welded.is_some() {
                    EventKind::AttachedFreeze
                } else {
                    EventKind::Freeze
                },
                sim,
                body.0,
                count,
                (fit.mass, fit.velocity.norm(), 0.0),
            ));
            self.state.frozen.push(frozen);
        }
        match copies {
            Some(c) => sim.insert_particles(c),
            None => Ok(()),
        }
    }

    /// Welds a just-frozen patch's body to the bodies whose rings held it (fixed joints
    /// without threshold): the kinetic energy the merge takes, J, or `None` without holders.
    fn weld_to_holders(&mut self, body: BodyId, holders: &[BodyId]) -> Option<f64> {
        if holders.is_empty() {
            return None;
        }
        let c = self.bodies.as_mut()?;
        let ke = |w: &RigidWorld| {
            let t = w.totals(&Point3::origin());
            t.kinetic_translational + t.kinetic_rotational
        };
        let before = ke(&c.world);
        let name = c.world.body_name(body).unwrap_or("fragment").to_string();
        for (k, &h) in holders.iter().enumerate() {
            let (Some(ph), Some(pb)) = (c.world.pose(h), c.world.pose(body)) else {
                continue;
            };
            let joint = crate::rigid::JointDesc {
                name: format!("{name}-weld-{k}"),
                body1: h,
                body2: body,
                frame1: ph.inverse() * pb,
                frame2: Isometry3::identity(),
                kind: crate::rigid::JointKind::Fixed,
                max_force: None,
                max_torque: None,
            };
            if c.world.add_joint(joint).is_err() {
                continue;
            }
        }
        Some(before - ke(&c.world))
    }

    /// A dynamic body for a fragment fitted by `fit` with collider `shape` (body frame: the
    /// centre of mass at its origin, world axes), named `fragment-k`.
    pub(super) fn add_fragment_body(
        &mut self,
        sim: &Simulation<D>,
        o: &HandoverOptions,
        fit: &RigidFit,
        shape: rapier3d_f64::prelude::SharedShape,
    ) -> Option<BodyId> {
        let name_k = self.state.frozen_count;
        let c = self.world_mut(sim);
        let desc = BodyDesc {
            name: format!("fragment-{name_k}"),
            kind: BodyKind::Dynamic,
            pose: Isometry3::from_parts(
                Translation3::from(fit.com.coords),
                UnitQuaternion::identity(),
            ),
            linvel: fit.velocity,
            angvel: fit.omega,
            mass: fit.mass,
            local_com: Point3::origin(),
            inertia: fit.inertia,
            colliders: vec![ColliderDesc {
                // A point or a line of particles cannot carry a spin back into SPH: without
                // friction no contact gives it one.
                friction: if fit.degenerate { 0.0 } else { o.friction },
                restitution: o.restitution,
                ..ColliderDesc::new(shape, Isometry3::identity())
            }],
            assembly: 0,
        };
        let body = c.world.add_body(desc).ok()?;
        self.state.frozen_count += 1;
        Some(body)
    }
}

/// The groups of a freeze check: each particle's group label, and per group its members (the
/// active ones of a held group, loose debris left out), the bodies of its rings, the rings'
/// indices (rule 5) and the loose particles (rule 5′).
pub(super) struct Groups {
    label: Vec<u32>,
    members: Vec<Vec<usize>>,
    holders: Vec<Vec<BodyId>>,
    rings: Vec<Vec<usize>>,
    /// Loose particles passing a held group (rule 5′), which stay in SPH.
    loose: Vec<Vec<usize>>,
}

/// The rms distance of particles `idx` of `p` from `com` and their mean spacing, m.
fn spread<const D: usize>(p: &Particles<D>, idx: &[usize], com: &Point3<f64>) -> (f64, f64) {
    let (mut m, mut r2, mut s) = (0.0, 0.0, 0.0);
    for &i in idx {
        m += p.m[i];
        r2 += p.m[i] * (pad(&p.x[i]) - com.coords).norm_squared();
        s += (p.m[i] / p.rho[i]).powf(1.0 / D as f64);
    }
    let rg = if m > 0.0 { (r2 / m).sqrt() } else { 0.0 };
    (rg, s / idx.len().max(1) as f64)
}

/// True when particles `idx` of `p` are in exact equilibrium: every one moves with the first
/// one's velocity, bit for bit, and has no acceleration, no work, no compression and no stress
/// rate. The next steps then leave the group as it is (the solver is deterministic) until
/// other matter comes within reach, which rules 2 and 3 watch: a plate standing at rest in its
/// initial state (zero pressure at ρ0, no stress) is such a group, and debris in flight, whose
/// particles part and ring, never is. Rule 4″ of the module doc.
fn in_equilibrium<const D: usize>(p: &Particles<D>, idx: &[usize]) -> bool {
    let Some(&first) = idx.first() else {
        return false;
    };
    let v0 = p.v[first];
    let stress = p.stress.as_ref();
    idx.iter().all(|&i| {
        p.v[i] == v0
            && p.dvdt[i] == Vector::<D>::zeros()
            && p.dedt[i] == 0.0
            && p.drhodt[i] == 0.0
            && stress.is_none_or(|st| st.dsdt[i].iter().all(|&c| c == 0.0))
    })
}
