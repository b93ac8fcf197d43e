//! The wake side of [`super::RigidSide`] (rigid → SPH, module doc of [`super`], **Wake** and
//! **Patches**): predictions, whole wakes, patch wakes held by rings of boundary particles.

use super::*;

impl<const D: usize> RigidSide<D> {
    /// The earliest predicted meeting of `body` with any other body within `window` at two
    /// kernel supports (of its particles, `h`, and of woken matter): (time, closing speed,
    /// other body).
    pub(super) fn nearest_body_hit(
        &self,
        body: BodyId,
        window: f64,
        h: f64,
    ) -> Option<(f64, f64, BodyId)> {
        let c = self.bodies.as_ref()?;
        let (v, _) = c.world.velocity(body)?;
        let target = 2.0 * (h + h.max(c.h()));
        let shapes = c.world.shapes(body);
        nearest_hit(&c.world, &shapes, &v, &[body], window, target)
            .map(|(hit, other)| (hit.toi, hit.closing_speed, other))
    }

    /// Wakes the frozen fragments that are predicted to hit other matter fast enough (module
    /// doc); `sph_dt` is the coming SPH step (None in rigid-only time). True when one woke.
    pub(super) fn wake_frozen(
        &mut self,
        sim: &mut Simulation<D>,
        sph_dt: Option<f64>,
    ) -> Result<bool, SimError> {
        let Some(o) = self.options else {
            return Ok(false);
        };
        let Some(c) = self.bodies.as_ref() else {
            return Ok(false);
        };
        let cfl = sim.options.timestep.cfl;
        // Fragment index → (largest closing speed, contact point of that arrival).
        let mut wake: BTreeMap<usize, (f64, Option<Point3<f64>>)> = BTreeMap::new();
        let mut note = |k: usize, closing: f64, point: Option<Point3<f64>>| {
            let e = wake.entry(k).or_insert((f64::NEG_INFINITY, None));
            if closing > e.0 {
                *e = (closing, point);
            }
        };
        let p = &sim.particles;
        let active: Vec<usize> = (0..p.len()).filter(|&i| !p.fixed[i]).collect();
        let set = CandidateSet::of(p, &active);
        let cand = set.view();
        let frozen_body: BTreeMap<usize, usize> = self
            .state
            .frozen
            .iter()
            .enumerate()
            .map(|(k, f)| (f.body, k))
            .collect();
        for (k, f) in self.state.frozen.iter().enumerate() {
            let b = BodyId(f.body);
            let Some((vb, wb)) = c.world.velocity(b) else {
                continue;
            };
            let Some(com) = c.world.com(b) else { continue };
            let motion = RigidMotion { com, v: vb, w: wb };
            // Against active SPH matter, with the coming SPH step's look-ahead.
            if let (Some(dt), false) = (sph_dt, active.is_empty()) {
                let horizon = o.lookahead_steps * dt;
                let shapes = c.world.shapes(b);
                let fast = predict(
                    &shapes,
                    &motion,
                    &cand,
                    u32::MAX,
                    horizon,
                    ArrivalRule {
                        min_closing: f.wake_speed,
                        ..ArrivalRule::ANY
                    },
                );
                if let Some(hit) = fast {
                    note(k, hit.closing_speed, Some(hit.point));
                }
            }
            // Against other bodies: guard = the look-ahead at the step the pair would take.
            let closing_max = vb.norm() + f.c_max;
            let dt_est = cfl * f.h_max / (f.c_max + closing_max).max(f64::MIN_POSITIVE);
            let guard = o.lookahead_steps * sph_dt.unwrap_or(0.0).max(dt_est);
            if let Some((t, closing, other)) = self.nearest_body_hit(b, 1.5 * guard, f.h_max) {
                if t <= 1.5 * guard && closing >= f.wake_speed {
                    let mine = contact_point(&c.world, b, other);
                    note(k, closing, mine);
                    if let Some(&j) = frozen_body.get(&other.0) {
                        note(j, closing, contact_point(&c.world, other, b));
                    }
                }
            }
        }
        if wake.is_empty() {
            return Ok(false);
        }
        // Wake in descending index order so that the remaining indices stay valid.
        for (&k, &(closing, point)) in wake.iter().rev() {
            let f = self.state.frozen.remove(k);
            self.wake_one(sim, f, closing, point)?;
        }
        Ok(true)
    }

    /// Removes the boundary particles that hold `body`'s patches (they are copies of its
    /// stored particles) from the solver and the boundary set.
    fn detach(&mut self, sim: &mut Simulation<D>, body: BodyId) {
        let Some(c) = self.bodies.as_mut() else {
            return;
        };
        let gone: std::collections::BTreeSet<u64> =
            c.boundary.remove_body(body).into_iter().collect();
        if gone.is_empty() {
            return;
        }
        let take: Vec<bool> = sim
            .particles
            .id
            .iter()
            .map(|id| gone.contains(id))
            .collect();
        sim.remove_particles(&take);
    }

    /// Brings a frozen fragment's particles back into SPH and retires its body: all of them,
    /// or with a `wake_radius` and a contact `point` only those within the radius of it
    /// ([`Self::wake_patch`]).
    pub(super) fn wake_one(
        &mut self,
        sim: &mut Simulation<D>,
        f: FrozenFragment<D>,
        closing: f64,
        point: Option<Point3<f64>>,
    ) -> Result<(), SimError> {
        self.detach(sim, BodyId(f.body));
        let Some(c) = self.bodies.as_mut() else {
            return Ok(());
        };
        let b = BodyId(f.body);
        let (Some(pose), Some((v, _)), Some((mass, l, kinetic))) = (
            c.world.pose(b),
            c.world.velocity(b),
            c.world.body_momenta(b),
        ) else {
            return Ok(());
        };
        let count = f.len();
        let wake_speed = f.wake_speed;
        let (particles, extra) = f.wake(&pose, &v, &l, kinetic);
        // A patch frozen onto the bodies that held it wakes whole (its rest has no store).
        let attached =
            (0..c.world.body_count()).any(|k| BodyId(k) != b && c.world.welded(b, BodyId(k)));
        c.world.retire(b);
        self.state.stats.energy_at_wake += extra;
        let radius = self.options.and_then(|o| o.wake_radius);
        if let (Some(point), Some(radius), false) = (point, radius, attached) {
            let near: Vec<bool> = particles
                .x
                .iter()
                .map(|x| (pad(x) - point.coords).norm() <= radius)
                .collect();
            let n_near = near.iter().filter(|&&t| t).count();
            if n_near > 0 && 2 * n_near < count {
                return self.wake_patch(sim, particles, &near, (b, mass, v, closing), wake_speed);
            }
        }
        self.state.stats.wakes += 1;
        self.state.events.push(HandoverEvent::at(
            EventKind::Wake,
            sim,
            b.0,
            count,
            (mass, v.norm(), closing),
        ));
        sim.insert_particles(particles)
    }

    /// Wakes the particles `near` of a woken fragment (`all`, in the world, its body retired)
    /// and freezes the rest again, each connected piece its own body held to the patch by a
    /// ring of boundary particles (module doc, **Patches**). `was`: the old body, its mass and
    /// velocity, the closing speed.
    fn wake_patch(
        &mut self,
        sim: &mut Simulation<D>,
        all: Particles<D>,
        near: &[bool],
        was: (BodyId, f64, Vector3<f64>, f64),
        wake_speed: f64,
    ) -> Result<(), SimError> {
        let Some(o) = self.options else {
            return Ok(());
        };
        let (old_body, mass, v, closing) = was;
        let mut rest = all;
        let patch = rest.split_off(near);
        let woken = patch.len();
        sim.insert_particles(patch)?;
        // The ring: stored particles within one kernel support of active matter.
        let h_max = rest.h.iter().copied().fold(0.0, f64::max);
        let ring = 2.0 * h_max;
        let grid = ActiveGrid::new(&sim.particles, ring);
        let groups = groups_within(&rest.x, &rest.h, &rest.m);
        let mut labels = groups.label.clone();
        let mut copies: Option<Particles<D>> = None;
        let mut held = Vec::new();
        for g in 0..groups.count as u32 {
            let mask: Vec<bool> = labels.iter().map(|&l| l == g).collect();
            let piece = rest.split_off(&mask);
            labels.retain(|&l| l != g);
            if piece.is_empty() {
                continue;
            }
            let idx: Vec<usize> = (0..piece.len()).collect();
            let Some(fit) = self.fit(&piece, &idx) else {
                continue;
            };
            let local: Vec<Point3<f64>> = (0..piece.len())
                .map(|i| Point3::from(pad(&piece.x[i]) - fit.com.coords))
                .collect();
            let sp: Vec<f64> = (0..piece.len())
                .map(|i| (piece.m[i] / piece.rho[i]).powf(1.0 / D as f64))
                .collect();
            let vol: Vec<f64> = (0..piece.len())
                .map(|i| piece.m[i] / piece.rho[i])
                .collect();
            let shape = fragment_collider(&local, &sp, &vol, D == 2);
            let Some(body) = self.add_fragment_body(sim, &o, &fit, shape) else {
                continue;
            };
            let in_ring: Vec<bool> = piece.x.iter().map(|x| grid.within(x, ring)).collect();
            let mut copy = piece.clone().split_off(&in_ring);
            if let Some(c) = self.bodies.as_mut() {
                let first = c
                    .next_id
                    .max(sim.particles.id.iter().copied().max().map_or(0, |m| m + 1));
                for k in 0..copy.len() {
                    copy.id[k] = first + k as u64;
                    copy.fixed[k] = true;
                    let r = pad(&copy.x[k]) - fit.com.coords;
                    c.boundary.push(copy.id[k], body, Point3::from(r));
                }
                c.next_id = first + copy.len() as u64;
            }
            held.push(copy.len());
            match copies.as_mut() {
                Some(all) => all.append(copy),
                None => copies = Some(copy),
            }
            let (frozen, heat) = FrozenFragment::freeze(body.0, piece, &fit, sim.time, wake_speed);
            self.state.stats.heat_at_freeze += heat;
            self.state.frozen.push(frozen);
        }
        self.state.stats.patch_wakes += 1;
        self.state.events.push(HandoverEvent::at(
            EventKind::PatchWake,
            sim,
            old_body.0,
            woken,
            (mass, v.norm(), closing),
        ));
        match copies {
            Some(c) => sim.insert_particles(c),
            None => Ok(()),
        }
    }
}

/// The point of `target`'s colliders nearest to the centre of mass of `from`: where a body
/// meeting it will strike (the centre of a patch wake).
fn contact_point(world: &RigidWorld, target: BodyId, from: BodyId) -> Option<Point3<f64>> {
    let c = world.com(from)?;
    let q = rapier3d_f64::math::Vector::new(c.x, c.y, c.z);
    world
        .shapes(target)
        .iter()
        .map(|(shape, pose)| {
            let proj = shape.project_point(&(*pose).into(), q, true);
            Point3::new(proj.point.x, proj.point.y, proj.point.z)
        })
        .min_by(|a, b| {
            let da = (a.coords - Vector3::new(c.x, c.y, c.z)).norm();
            let db = (b.coords - Vector3::new(c.x, c.y, c.z)).norm();
            da.total_cmp(&db)
        })
}

/// The active (not fixed) particles of a set hashed on a grid, for "is any within r of x".
struct ActiveGrid<const D: usize> {
    cell: f64,
    map: std::collections::HashMap<[i64; D], Vec<Vector<D>>>,
}

impl<const D: usize> ActiveGrid<D> {
    fn new(p: &Particles<D>, cell: f64) -> Self {
        let mut map: std::collections::HashMap<[i64; D], Vec<Vector<D>>> = Default::default();
        let cell = cell.max(f64::MIN_POSITIVE);
        for i in (0..p.len()).filter(|&i| !p.fixed[i]) {
            let key = std::array::from_fn(|d| (p.x[i][d] / cell).floor() as i64);
            map.entry(key).or_default().push(p.x[i]);
        }
        ActiveGrid { cell, map }
    }

    /// True when an active particle lies within `r` (at most the cell size) of `x`.
    fn within(&self, x: &Vector<D>, r: f64) -> bool {
        let base: [i64; D] = std::array::from_fn(|d| (x[d] / self.cell).floor() as i64);
        let n = 3usize.pow(D as u32);
        (0..n).any(|k| {
            let mut key = base;
            let mut rem = k;
            for v in key.iter_mut() {
                *v += (rem % 3) as i64 - 1;
                rem /= 3;
            }
            self.map
                .get(&key)
                .is_some_and(|pts| pts.iter().any(|y| (y - x).norm() <= r))
        })
    }
}

/// The wake rule's candidates (positions and velocities padded to 3D, h, ids, and a zero tag:
/// no particle here is a component's own woken matter) of the particles `idx`, owned, so that
/// [`CandidateSet::view`] lends them to [`crate::coupling::wake::predict`].
pub(super) struct CandidateSet {
    x: Vec<Point3<f64>>,
    v: Vec<Vector3<f64>>,
    h: Vec<f64>,
    id: Vec<u64>,
    tag: Vec<u32>,
}

impl CandidateSet {
    pub(super) fn of<const D: usize>(p: &Particles<D>, idx: &[usize]) -> Self {
        Self {
            x: idx.iter().map(|&i| pad(&p.x[i]).into()).collect(),
            v: idx.iter().map(|&i| pad(&p.v[i])).collect(),
            h: idx.iter().map(|&i| p.h[i]).collect(),
            id: idx.iter().map(|&i| p.id[i]).collect(),
            tag: vec![0; idx.len()],
        }
    }

    pub(super) fn view(&self) -> Candidates<'_> {
        Candidates {
            x: &self.x,
            v: &self.v,
            h: &self.h,
            id: &self.id,
            tag: &self.tag,
        }
    }
}
