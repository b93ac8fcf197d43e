//! What a [`RigidWorld`] tells: bodies by name, poses and velocities, geometry for wake
//! predictions, and the conserved totals (mass, momenta, kinetic energy) of its dynamic bodies.

use super::super::{from_na, to_na, BodyId, Totals};
use super::{world_inertia, RigidWorld};
use nalgebra::{Isometry3, Point3, Vector3};
use rapier3d_f64::math::Vector;
use rapier3d_f64::prelude::*;

impl RigidWorld {
    /// A body by name.
    pub fn body_id(&self, name: &str) -> Option<BodyId> {
        self.by_name.get(name).copied()
    }

    /// A body's name.
    pub fn body_name(&self, id: BodyId) -> Option<&str> {
        self.entries.get(id.0).map(|e| e.name.as_str())
    }

    /// Number of bodies.
    pub fn body_count(&self) -> usize {
        self.entries.len()
    }

    /// The body a collider belongs to (for contact events).
    pub fn collider_body(&self, c: ColliderHandle) -> Option<BodyId> {
        let ud = self.colliders.get(c)?.user_data;
        Some(BodyId((ud & u64::MAX as u128) as usize))
    }

    /// A live part's index.
    pub(super) fn live(&self, id: BodyId) -> Option<usize> {
        self.entries.get(id.0).filter(|e| !e.retired).map(|_| id.0)
    }

    /// Pose of a body frame in the world.
    pub fn pose(&self, id: BodyId) -> Option<Isometry3<f64>> {
        self.live(id).map(|k| self.part_pose(k))
    }

    /// Velocity of the body's centre of mass and angular velocity, world axes (those of the
    /// weld that carries it).
    pub fn velocity(&self, id: BodyId) -> Option<(Vector3<f64>, Vector3<f64>)> {
        self.live(id).map(|k| {
            let (_, v, w) = self.part_motion(k);
            (v, w)
        })
    }

    /// The body's centre of mass in the world, m.
    pub fn com(&self, id: BodyId) -> Option<Point3<f64>> {
        self.live(id)
            .map(|k| self.part_pose(k) * self.entries[k].local_com)
    }

    /// Whether two bodies are parts of one weld (intact fixed joints between them).
    pub fn welded(&self, a: BodyId, b: BodyId) -> bool {
        match (self.live(a), self.live(b)) {
            (Some(a), Some(b)) => self.entries[a].carrier == self.entries[b].carrier,
            _ => false,
        }
    }

    /// The centre of mass of the weld that carries the body (its own when it is alone), m.
    pub fn weld_center(&self, id: BodyId) -> Option<Point3<f64>> {
        self.live(id).map(|k| self.field(self.entries[k].carrier).0)
    }

    /// The body's own mass, kg (0 for a fixed body given none).
    pub fn mass(&self, id: BodyId) -> Option<f64> {
        self.live(id).map(|k| self.entries[k].mass)
    }

    /// Whether a body is fixed (or welded to a fixed body).
    pub fn is_fixed(&self, id: BodyId) -> bool {
        self.live(id)
            .is_some_and(|k| self.entries[self.entries[k].carrier].fixed)
    }

    /// Whether a body is still in the world (not [`retire`](Self::retire)d).
    pub fn is_active(&self, id: BodyId) -> bool {
        self.live(id).is_some()
    }

    /// Axis-aligned box of a body's colliders in the body frame: (centre, half extents), m.
    pub fn local_box(&self, id: BodyId) -> Option<(Point3<f64>, Vector3<f64>)> {
        let e = &self.entries[self.live(id)?];
        let mut lo = Vector::splat(f64::INFINITY);
        let mut hi = Vector::splat(f64::NEG_INFINITY);
        for (&c, pose) in e.colliders.iter().zip(&e.collider_poses) {
            let aabb = self.colliders[c].shape().compute_aabb(&(*pose).into());
            lo = lo.min(aabb.mins);
            hi = hi.max(aabb.maxs);
        }
        if !lo.is_finite() {
            return None;
        }
        Some((Point3::from(to_na((lo + hi) * 0.5)), to_na((hi - lo) * 0.5)))
    }

    /// The colliders of a body: shape and world pose (for wake predictions).
    pub fn shapes(&self, id: BodyId) -> Vec<(&dyn Shape, Isometry3<f64>)> {
        let Some(k) = self.live(id) else {
            return Vec::new();
        };
        let pose = self.part_pose(k);
        let e = &self.entries[k];
        e.colliders
            .iter()
            .zip(&e.collider_poses)
            .map(|(&c, p)| (self.colliders[c].shape(), pose * p))
            .collect()
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Mass, momenta (angular about `point`) and kinetic energy of the dynamic bodies.
    pub fn totals(&self, point: &Point3<f64>) -> Totals {
        let p = from_na(&point.coords);
        let mut t = Totals {
            mass: 0.0,
            linear_momentum: Vector3::zeros(),
            angular_momentum: Vector3::zeros(),
            kinetic_translational: 0.0,
            kinetic_rotational: 0.0,
        };
        let (mut lin, mut ang) = (Vector::ZERO, Vector::ZERO);
        for r in self.roots().filter(|&r| !self.entries[r].fixed) {
            let rb = &self.bodies[self.entries[r].handle];
            let mp = &rb.mass_properties().local_mprops;
            let m = mp.mass();
            let (v, w) = (rb.linvel(), rb.angvel());
            let iw = world_inertia(mp, *rb.rotation(), false) * w;
            t.mass += m;
            lin += v * m;
            ang += (rb.center_of_mass() - p).cross(v * m) + iw;
            t.kinetic_translational += 0.5 * m * v.length_squared();
            t.kinetic_rotational += 0.5 * w.dot(iw);
        }
        t.linear_momentum = to_na(lin);
        t.angular_momentum = to_na(ang);
        t
    }

    /// One dynamic body's mass (kg), angular momentum about its centre of mass (world axes,
    /// kg m²/s) and kinetic energy (J), with its weld's velocity field; `None` for an unknown,
    /// fixed or retired body.
    pub fn body_momenta(&self, id: BodyId) -> Option<(f64, Vector3<f64>, f64)> {
        let k = self.live(id)?;
        if self.is_fixed(id) {
            return None;
        }
        let m = self.entries[k].mass;
        let (_, v, w) = self.part_motion(k);
        let iw = self.part_inertia(k) * w;
        let kinetic = 0.5 * m * v.norm_squared() + 0.5 * w.dot(&iw);
        Some((m, iw, kinetic))
    }

    /// Mass-weighted centre of the dynamic bodies, m.
    pub fn center_of_mass(&self) -> Point3<f64> {
        let (mut m, mut x) = (0.0, Vector::ZERO);
        for r in self.roots().filter(|&r| !self.entries[r].fixed) {
            let rb = &self.bodies[self.entries[r].handle];
            m += rb.mass();
            x += rb.center_of_mass() * rb.mass();
        }
        Point3::from(to_na(if m > 0.0 { x / m } else { x }))
    }
}
