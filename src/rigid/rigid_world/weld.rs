//! Welds: the bodies (parts) joined by intact fixed joints move as one rapier body.
//!
//! **Why.** A fixed joint is a rigid connection until it breaks. rapier's impulse joints hold it
//! only approximately: each substep's joint impulses act at the two bodies' own anchors, which
//! the joint's position error sets apart, so a tumbling jointed satellite's angular momentum
//! drifted by 1.2e-5 in 2 s (and the error shrinks only with the substep). Here the parts of a
//! weld are one rapier body with all their colliders and their combined mass properties: the
//! weld rotates with the momentum-conserving update of a single body (angular momentum to
//! round-off), costs one body instead of twelve, and has no joint solver error at all.
//!
//! **Joint loads.** What a fixed joint carries follows from Newton–Euler on the parts beyond it.
//! Over a step, the momentum (and the angular momentum about a fixed point O) of the parts on
//! the child side S of a joint change by the external impulses on S plus the joint's impulse:
//! J = Σ_S (Δp_q − J_ext,q), H = Σ_S (ΔL_q,O − H_ext,q,O), so the joint's force is |J|/dt and its
//! torque |H − x_a × J|/dt about the anchor x_a. The external impulses are the wrenches set on
//! the parts, gravity, the impulses applied between steps (the SPH boundary wrench) and rapier's
//! contact impulses on the parts' colliders (normal impulses at the contact points; friction is
//! left out of the joint loads). The sums run over a spanning tree of each weld (a URDF is a
//! tree); a fixed joint that closes a loop carries no computed load.
//!
//! **Failure** ([`failure`]): the thresholds apply to these loads low-pass filtered over the
//! joint's response time, so a µs pulse counts by its impulse and a slow pull by its force.
//!
//! **Breaking** a joint splits its weld into connected parts, each carried by the rapier body of
//! one of its parts (the weld's own if it has it, else a fixed part's, else the lowest id's),
//! with the weld's velocity field v + ω × r: mass, momentum and angular momentum are unchanged.
//! A weld holding a fixed part is fixed.

use super::{mass_properties, world_inertia, JointEntry, RigidWorld};
use crate::rigid::{from_na, to_na, JointKind};
use nalgebra::{Isometry3, Matrix3, Point3, Vector3};
use rapier3d_f64::prelude::*;

/// The state of a weld's parts at the start of a step (for the joint loads).
pub(super) struct Start {
    root: usize,
    /// Per part: (part id, momentum, angular momentum about the origin).
    parts: Vec<(usize, Vector3<f64>, Vector3<f64>)>,
}

/// Linear and angular (about the origin) impulse, world axes.
type Screw = (Vector3<f64>, Vector3<f64>);

impl RigidWorld {
    /// The parts carried by `root`'s rapier body (id order).
    pub(super) fn parts_of(&self, root: usize) -> Vec<usize> {
        (0..self.entries.len())
            .filter(|&k| self.entries[k].carrier == root)
            .collect()
    }

    /// The roots: parts whose own rapier body carries a weld (not retired).
    pub(super) fn roots(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.entries.len())
            .filter(|&k| self.entries[k].carrier == k && !self.entries[k].retired)
    }

    /// World pose of a root's rapier body.
    pub(super) fn carrier_pose(&self, root: usize) -> Isometry3<f64> {
        (*self.bodies[self.entries[root].handle].position()).into()
    }

    /// World pose of part `k`'s frame.
    pub(super) fn part_pose(&self, k: usize) -> Isometry3<f64> {
        let e = &self.entries[k];
        self.carrier_pose(e.carrier) * e.offset
    }

    /// The velocity field of `root`'s weld: centre of mass, its velocity, angular velocity.
    pub(super) fn field(&self, root: usize) -> (Point3<f64>, Vector3<f64>, Vector3<f64>) {
        let rb = &self.bodies[self.entries[root].handle];
        (
            Point3::from(to_na(rb.center_of_mass())),
            to_na(rb.linvel()),
            to_na(rb.angvel()),
        )
    }

    /// Part `k`'s centre of mass (world), its velocity and the angular velocity.
    pub(super) fn part_motion(&self, k: usize) -> (Point3<f64>, Vector3<f64>, Vector3<f64>) {
        let e = &self.entries[k];
        let c = self.part_pose(k) * e.local_com;
        let (cw, v, w) = self.field(e.carrier);
        (c, v + w.cross(&(c - cw)), w)
    }

    /// Part `k`'s inertia tensor about its centre of mass in world axes.
    pub(super) fn part_inertia(&self, k: usize) -> Matrix3<f64> {
        let r = self.part_pose(k).rotation.to_rotation_matrix();
        r.matrix() * self.entries[k].inertia * r.matrix().transpose()
    }

    /// Gives `root`'s rapier body the combined mass properties of its parts (dynamic welds).
    fn set_weld_mass(&mut self, root: usize) {
        if self.entries[root].fixed {
            return;
        }
        let parts = self.parts_of(root);
        let mut m = 0.0;
        let mut mc = Vector3::zeros();
        for &q in &parts {
            let e = &self.entries[q];
            m += e.mass;
            mc += (e.offset * e.local_com).coords * e.mass;
        }
        let c = mc / m;
        let mut inertia = Matrix3::zeros();
        for &q in &parts {
            let e = &self.entries[q];
            let r = e.offset.rotation.to_rotation_matrix();
            let d = (e.offset * e.local_com).coords - c;
            inertia += r.matrix() * e.inertia * r.matrix().transpose()
                + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * e.mass;
        }
        let h = self.entries[root].handle;
        self.bodies[h]
            .set_additional_mass_properties(mass_properties(from_na(&c), m, &inertia), true);
        self.bodies[h].recompute_mass_properties_from_colliders(&self.colliders);
    }

    /// Moves part `q`'s colliders onto `root`'s rapier body, `q` keeping its world pose.
    fn carry(&mut self, q: usize, root: usize) {
        let offset = self.carrier_pose(root).inverse() * self.part_pose(q);
        let handle = self.entries[root].handle;
        let e = &mut self.entries[q];
        e.carrier = root;
        e.offset = offset;
        for (&c, pose) in e.colliders.iter().zip(&e.collider_poses) {
            if let Some(col) = self.colliders.get_mut(c) {
                col.set_position_wrt_parent((offset * pose).into());
            }
            self.colliders.set_parent(c, Some(handle), &mut self.bodies);
        }
    }

    /// Sets a weld's velocity field (dynamic welds; 2D drops the locked components).
    pub(super) fn set_field(
        &mut self,
        root: usize,
        c: Point3<f64>,
        v: Vector3<f64>,
        w: Vector3<f64>,
    ) {
        if self.entries[root].fixed {
            return;
        }
        let rb = &self.bodies[self.entries[root].handle];
        let u = v + w.cross(&(to_na(rb.center_of_mass()) - c.coords));
        let (u, w) = self.planar(u, w);
        let rb = &mut self.bodies[self.entries[root].handle];
        rb.set_linvel(from_na(&u), true);
        rb.set_angvel(from_na(&w), true);
    }

    /// Welds the weld of part `a` to that of part `b` (a fixed joint between them): one rapier
    /// body with their combined mass, momentum and angular momentum.
    pub(super) fn weld(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.entries[a].carrier, self.entries[b].carrier);
        if ra == rb {
            return;
        }
        let (root, other) = if !self.entries[ra].fixed && self.entries[rb].fixed {
            (rb, ra)
        } else {
            (ra, rb)
        };
        let (p, l) = self.momenta(&[root, other]);
        for q in self.parts_of(other) {
            self.carry(q, root);
        }
        let h = self.entries[other].handle;
        self.bodies[h].set_linvel(Vector::ZERO, false);
        self.bodies[h].set_angvel(Vector::ZERO, false);
        self.bodies[h].set_enabled(false);
        self.set_weld_mass(root);
        if !self.entries[root].fixed {
            let body = &self.bodies[self.entries[root].handle];
            let m = body.mass();
            let c = to_na(body.center_of_mass());
            let i = world_inertia(
                &body.mass_properties().local_mprops,
                *body.rotation(),
                false,
            );
            let v = p / m;
            let spin = l - c.cross(&p);
            let w = super::super::mat_to_na(&i)
                .try_inverse()
                .map_or(Vector3::zeros(), |inv| inv * spin);
            self.set_field(root, Point3::from(c), v, w);
        }
        self.sync_joints();
    }

    /// Total momentum and angular momentum about the origin of the welds of these roots.
    fn momenta(&self, roots: &[usize]) -> (Vector3<f64>, Vector3<f64>) {
        let (mut p, mut l) = (Vector3::zeros(), Vector3::zeros());
        for &r in roots {
            if self.entries[r].fixed {
                continue;
            }
            let body = &self.bodies[self.entries[r].handle];
            let m = body.mass();
            let c = to_na(body.center_of_mass());
            let v = to_na(body.linvel());
            let iw = world_inertia(
                &body.mass_properties().local_mprops,
                *body.rotation(),
                false,
            ) * body.angvel();
            p += v * m;
            l += c.cross(&(v * m)) + to_na(iw);
        }
        (p, l)
    }

    /// The intact fixed joints of `root`'s weld as a spanning tree from the root:
    /// (parent part, child part, joint index) in breadth-first order, and the joints that
    /// close loops.
    fn tree(&self, root: usize) -> (Vec<(usize, usize, usize)>, Vec<usize>) {
        let mut seen = vec![false; self.entries.len()];
        let mut edges = Vec::new();
        let mut loops = Vec::new();
        let mut used = vec![false; self.joints.len()];
        let mut queue = std::collections::VecDeque::from([root]);
        seen[root] = true;
        while let Some(u) = queue.pop_front() {
            for (k, j) in self.joints.iter().enumerate() {
                if used[k] || !j.intact || j.kind != JointKind::Fixed {
                    continue;
                }
                let w = match j.bodies {
                    (x, y) if x.0 == u => y.0,
                    (x, y) if y.0 == u => x.0,
                    _ => continue,
                };
                used[k] = true;
                if seen[w] {
                    loops.push(k);
                } else {
                    seen[w] = true;
                    edges.push((u, w, k));
                    queue.push_back(w);
                }
            }
        }
        (edges, loops)
    }

    /// Splits `root`'s weld into the parts its intact fixed joints still connect.
    pub(super) fn split(&mut self, root: usize) {
        let parts = self.parts_of(root);
        let mut group = vec![usize::MAX; self.entries.len()];
        let mut groups: Vec<Vec<usize>> = Vec::new();
        for &start in &parts {
            if group[start] != usize::MAX {
                continue;
            }
            let g = groups.len();
            let mut members = vec![start];
            group[start] = g;
            let mut i = 0;
            while i < members.len() {
                let u = members[i];
                i += 1;
                for j in self
                    .joints
                    .iter()
                    .filter(|j| j.intact && j.kind == JointKind::Fixed)
                {
                    let w = match j.bodies {
                        (x, y) if x.0 == u => y.0,
                        (x, y) if y.0 == u => x.0,
                        _ => continue,
                    };
                    if group[w] == usize::MAX && self.entries[w].carrier == root {
                        group[w] = g;
                        members.push(w);
                    }
                }
            }
            members.sort_unstable();
            groups.push(members);
        }
        if groups.len() < 2 {
            return;
        }
        let (c, v, w) = self.field(root);
        let mut roots = Vec::new();
        for members in &groups {
            let new_root = if members.contains(&root) {
                root
            } else {
                *members
                    .iter()
                    .find(|&&q| self.entries[q].fixed)
                    .unwrap_or(&members[0])
            };
            if new_root != root {
                let pose = self.part_pose(new_root);
                let h = self.entries[new_root].handle;
                self.bodies[h].set_position(pose.into(), true);
                self.bodies[h].set_enabled(true);
                self.entries[new_root].carrier = new_root;
                self.entries[new_root].offset = Isometry3::identity();
                for &q in members {
                    self.carry(q, new_root);
                }
            }
            roots.push(new_root);
        }
        for &r in &roots {
            self.set_weld_mass(r);
            self.set_field(r, c, v, w);
        }
        self.sync_joints();
    }

    /// Rebuilds the rapier joints (revolute) whose parts changed carrier; a joint inside one
    /// weld (a loop) has no rapier joint while the weld holds.
    pub(super) fn sync_joints(&mut self) {
        for k in 0..self.joints.len() {
            let j = &self.joints[k];
            if !j.intact || j.kind == JointKind::Fixed {
                continue;
            }
            let (b1, b2) = (j.bodies.0 .0, j.bodies.1 .0);
            let want = (self.entries[b1].carrier, self.entries[b2].carrier);
            if j.handle.is_some() && j.carriers == want {
                continue;
            }
            if let Some(h) = self.joints[k].handle.take() {
                self.impulse_joints.remove(h, true);
            }
            if want.0 == want.1 {
                continue;
            }
            let j = &self.joints[k];
            let f1 = self.entries[b1].offset * j.frame1;
            let f2 = self.entries[b2].offset * j.frame2;
            let joint = rapier_joint(j.kind, f1, f2);
            let (h1, h2) = (self.entries[want.0].handle, self.entries[want.1].handle);
            let h = self.impulse_joints.insert(h1, h2, joint, true);
            self.joints[k].handle = Some(h);
            self.joints[k].carriers = want;
        }
    }

    /// Whether any intact fixed joint has a threshold (else no joint load is computed).
    fn breakable_welds(&self) -> bool {
        self.joints.iter().any(|j| {
            j.intact
                && j.kind == JointKind::Fixed
                && (j.max_force.is_some() || j.max_torque.is_some())
        })
    }

    /// The parts' momenta at the start of a step: the welds' state now, less the impulses
    /// applied since the last step (which the joint loads of this step include).
    pub(super) fn weld_start(&self) -> Vec<Start> {
        if !self.breakable_welds() {
            return Vec::new();
        }
        let mut out = Vec::new();
        for root in self.roots().filter(|&r| self.parts_of(r).len() > 1) {
            let parts = self.parts_of(root);
            let (c, v, w) = self.field(root);
            let (dv, dw) = if self.entries[root].fixed {
                (Vector3::zeros(), Vector3::zeros())
            } else {
                let body = &self.bodies[self.entries[root].handle];
                let m = body.mass();
                let inv = super::super::mat_to_na(&world_inertia(
                    &body.mass_properties().local_mprops,
                    *body.rotation(),
                    true,
                ));
                let (mut j, mut a) = (Vector3::zeros(), Vector3::zeros());
                for &q in &parts {
                    let (lin, ang) = self.entries[q].pending;
                    let cq = self.part_pose(q) * self.entries[q].local_com;
                    j += lin;
                    a += ang + (cq - c).cross(&lin);
                }
                let (dv, dw) = self.planar(j / m, inv * a);
                (dv, dw)
            };
            let (v0, w0) = (v - dv, w - dw);
            let mut states = Vec::new();
            for &q in &parts {
                let e = &self.entries[q];
                let cq = self.part_pose(q) * e.local_com;
                let p = (v0 + w0.cross(&(cq - c))) * e.mass;
                let l = cq.coords.cross(&p) + self.part_inertia(q) * w0;
                let (lin, ang) = e.pending;
                // The impulses applied before the step count as external impulses of it.
                states.push((q, p + lin, l + ang + cq.coords.cross(&lin)));
            }
            out.push(Start {
                root,
                parts: states,
            });
        }
        out
    }

    /// The load (force N, torque N m) each intact fixed joint of a breakable weld carried over
    /// the step `dt` that began at `start`, stored on the joints.
    pub(super) fn weld_loads(&mut self, start: &[Start], dt: f64) {
        let contact = self.contact_impulses();
        let g = self.options.gravity;
        for s in start {
            let mut residual: std::collections::BTreeMap<usize, Screw> = Default::default();
            for &(q, p0, l0) in &s.parts {
                let e = &self.entries[q];
                let (cq, vq, w) = self.part_motion(q);
                let p1 = vq * e.mass;
                let l1 = cq.coords.cross(&p1) + self.part_inertia(q) * w;
                let (f, t) = e.wrench;
                let lin = (f + g * e.mass) * dt;
                let mut ext: Screw = (lin, t * dt + cq.coords.cross(&lin));
                if let Some(&(cl, ca)) = contact.get(&q) {
                    ext.0 += cl;
                    ext.1 += ca;
                }
                residual.insert(q, (p1 - p0 - ext.0, l1 - l0 - ext.1));
            }
            let (edges, loops) = self.tree(s.root);
            for &(parent, child, k) in edges.iter().rev() {
                let r = residual.get(&child).copied().unwrap_or_default();
                let acc = residual.entry(parent).or_default();
                acc.0 += r.0;
                acc.1 += r.1;
                let j = &self.joints[k];
                let anchor = (self.part_pose(j.bodies.0 .0) * j.frame1)
                    .translation
                    .vector;
                let torque = r.1 - anchor.cross(&r.0);
                let to_joint = (self.part_pose(j.bodies.0 .0) * j.frame1)
                    .rotation
                    .inverse();
                let j = &mut self.joints[k];
                j.load = (r.0.norm() / dt, torque.norm() / dt);
                let (f, t) = (to_joint * r.0 / dt, to_joint * torque / dt);
                j.effective.advance(f, t, dt, j.response_time);
            }
            for k in loops {
                let j = &mut self.joints[k];
                j.load = (0.0, 0.0);
                j.effective
                    .advance(Vector3::zeros(), Vector3::zeros(), dt, j.response_time);
            }
        }
    }

    /// rapier's contact impulses of the last step on each part: linear and angular about the
    /// origin, normal impulses at the contact points.
    fn contact_impulses(&self) -> std::collections::BTreeMap<usize, Screw> {
        let mut out: std::collections::BTreeMap<usize, Screw> = Default::default();
        for pair in self.narrow_phase.contact_pairs() {
            if !pair.has_any_active_contact() {
                continue;
            }
            let part = |c: ColliderHandle| {
                self.colliders
                    .get(c)
                    .map(|col| ((col.user_data & u64::MAX as u128) as usize, *col.position()))
            };
            let (Some((q1, pose1)), Some((q2, _))) = (part(pair.collider1), part(pair.collider2))
            else {
                continue;
            };
            for m in pair.solver_manifolds() {
                let n = to_na(m.data.normal);
                for pt in &m.points {
                    // The normal points out of collider 1: the impulse pushes it back.
                    let j = n * pt.data.impulse;
                    let x = to_na(pose1.transform_point(pt.local_p1));
                    for (q, sign) in [(q1, -1.0), (q2, 1.0)] {
                        let acc = out.entry(q).or_default();
                        acc.0 += j * sign;
                        acc.1 += x.cross(&(j * sign));
                    }
                }
            }
        }
        out
    }
}

/// The rapier joint of a (non-fixed) joint kind between two body frames.
pub(super) fn rapier_joint(
    kind: JointKind,
    f1: Isometry3<f64>,
    f2: Isometry3<f64>,
) -> GenericJoint {
    let mask = match kind {
        JointKind::Fixed => JointAxesMask::LOCKED_FIXED_AXES,
        JointKind::Revolute { .. } => JointAxesMask::LOCKED_REVOLUTE_AXES,
    };
    let mut builder = GenericJointBuilder::new(mask)
        .local_frame1(f1.into())
        .local_frame2(f2.into())
        .contacts_enabled(false);
    if let JointKind::Revolute { limits: Some(l) } = kind {
        builder = builder.limits(JointAxis::AngX, l);
    }
    builder.build()
}

/// A fresh joint entry.
pub(super) fn entry(desc: &crate::rigid::JointDesc) -> JointEntry {
    JointEntry {
        name: desc.name.clone(),
        handle: None,
        carriers: (usize::MAX, usize::MAX),
        bodies: (desc.body1, desc.body2),
        frame1: desc.frame1,
        frame2: desc.frame2,
        kind: desc.kind,
        max_force: desc.max_force,
        max_torque: desc.max_torque,
        intact: true,
        load: (0.0, 0.0),
        response_time: 0.0,
        effective: Default::default(),
    }
}

pub mod failure;
#[cfg(test)]
mod tests;
