//! [`Bodies`]: the rigid world of a scene with its boundary rings and the satellite's dormant
//! components, owned by the rigid side ([`super::RigidSide`]), with what a checkpoint carries
//! of them and their snapshot rows.
//!
//! The coupled step (the SPH step dt, `docs/architecture.md` § Time), in the rigid side's
//! hooks around the SPH step: `wake check → dt = smallest vote → F(t) → rigid step(dt) →
//! place boundary at t+dt → SPH step → F(t+dt) → body impulse ½dt(F(t)+F(t+dt))`
//! ([`Bodies::before_sph_step`], [`Bodies::after_sph_step`]).

use super::boundary::BoundarySet;
use super::components::{Components, LinkWake, WakeEvent};
use super::error::CouplingError;
use super::wake::WakeOptions;
use crate::rigid::{BodyId, JointBreak, RigidWorld};
use crate::sim::{SimError, Simulation};
use crate::sph::Vector;
use nalgebra::{Point3, Vector3};

/// The rigid world with its rings and components.
pub struct Bodies {
    /// The rapier world.
    pub world: RigidWorld,
    /// The satellite's components (none without a satellite).
    pub components: Components,
    /// Boundary particles of every patch (of components and of frozen fragments).
    pub boundary: BoundarySet,
    /// Joints broken so far.
    pub joint_breaks: Vec<JointBreak>,
    /// Σ of the impulses applied to the bodies through boundary particles, N s.
    pub impulse: Vector3<f64>,
    /// The smallest particle id never used (frozen matter, outside the solver, keeps its ids):
    /// woken lattice particles are numbered from here.
    pub next_id: u64,
    /// The rings' wrench of the step under way, F(t) (empty without rings).
    f_old: Vec<(Vector3<f64>, Vector3<f64>)>,
}

/// What of [`Bodies`] changes in a run, for checkpoints (the rest is rebuilt from the deck;
/// the rigid world is saved on its own, [`RigidWorld::save`]).
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct CouplingState {
    /// State of each component, in URDF order.
    pub links: Vec<LinkWake>,
    /// Boundary particles.
    pub boundary: BoundarySet,
    /// Wake settings (a world made at the first freeze sets them then, [`Components::none`]).
    pub options: WakeOptions,
    /// Wakes so far.
    pub events: Vec<WakeEvent>,
    /// Joints broken so far.
    pub joint_breaks: Vec<JointBreak>,
    /// Σ impulse through boundary particles.
    pub impulse: Vector3<f64>,
    /// Double-counted mass, momentum and angular momentum of patches.
    pub woken: (f64, Vector3<f64>, Vector3<f64>),
    /// The smallest unused particle id.
    pub next_id: u64,
    /// Patch centres of each component (body frame), in URDF order (empty in checkpoints
    /// written before several patches per component: such a component stays one patch).
    #[serde(default)]
    pub patches: Vec<Vec<[f64; 3]>>,
    /// [`Components::near_patch_arrivals`].
    #[serde(default)]
    pub near_patch_arrivals: u64,
}

fn pad<const D: usize>(v: &Vector<D>) -> Vector3<f64> {
    Vector3::from_fn(|k, _| if k < D { v[k] } else { 0.0 })
}

impl Bodies {
    /// The rigid world `world` with `components` (a satellite's, or [`Components::none`]).
    pub fn new(world: RigidWorld, components: Components) -> Self {
        Self {
            world,
            components,
            boundary: BoundarySet::default(),
            joint_breaks: Vec::new(),
            impulse: Vector3::zeros(),
            next_id: 0,
            f_old: Vec::new(),
        }
    }

    /// The smoothing length of the matter the bodies meet (woken lattices, frozen debris), m.
    pub fn h(&self) -> f64 {
        self.components.options.h
    }

    /// The run-time state, for a checkpoint.
    pub fn state(&self) -> CouplingState {
        let c = &self.components;
        CouplingState {
            links: c.links.iter().map(|l| l.state).collect(),
            boundary: self.boundary.clone(),
            options: c.options,
            events: c.events.clone(),
            joint_breaks: self.joint_breaks.clone(),
            impulse: self.impulse,
            woken: (c.woken_mass, c.woken_momentum, c.woken_angular),
            next_id: self.next_id,
            patches: c
                .links
                .iter()
                .map(|l| l.patches.iter().map(|c| [c.x, c.y, c.z]).collect())
                .collect(),
            near_patch_arrivals: c.near_patch_arrivals,
        }
    }

    /// Puts back a checkpoint's state and rigid world into bodies rebuilt from the deck; an
    /// error when the component count does not match.
    pub fn restore_state(
        &mut self,
        s: CouplingState,
        world: RigidWorld,
    ) -> Result<(), CouplingError> {
        let c = &mut self.components;
        if s.links.len() != c.links.len() {
            return Err(CouplingError::Components {
                checkpoint: s.links.len(),
                deck: c.links.len(),
            });
        }
        for (k, (l, st)) in c.links.iter_mut().zip(s.links).enumerate() {
            l.state = st;
            l.patches = s.patches.get(k).map_or(Vec::new(), |p| {
                p.iter().map(|&[x, y, z]| Point3::new(x, y, z)).collect()
            });
        }
        c.near_patch_arrivals = s.near_patch_arrivals;
        c.options = s.options;
        c.events = s.events;
        (c.woken_mass, c.woken_momentum, c.woken_angular) = s.woken;
        self.world = world;
        self.boundary = s.boundary;
        self.joint_breaks = s.joint_breaks;
        self.impulse = s.impulse;
        self.next_id = s.next_id;
        Ok(())
    }

    /// Checks every dormant or patched component for a predicted contact above its wake speed
    /// and wakes it ([`Components::wake`]).
    pub fn wake_components<const D: usize>(
        &mut self,
        sim: &mut Simulation<D>,
    ) -> Result<(), SimError> {
        let Bodies {
            world,
            components,
            boundary,
            next_id,
            ..
        } = self;
        components.wake(world, boundary, next_id, sim)
    }

    /// Before an SPH step of `dt`: the rings' wrench F(t), the rigid step, the rings placed
    /// at the bodies' poses at t + dt.
    pub fn before_sph_step<const D: usize>(&mut self, sim: &mut Simulation<D>, dt: f64) {
        let attached = !self.boundary.is_empty();
        self.f_old = if attached {
            let nb = self.world.body_count();
            self.boundary.wrench(&sim.particles, &self.world, nb)
        } else {
            Vec::new()
        };
        self.step_world(dt);
        if attached {
            self.boundary.place(&mut sim.particles, &self.world);
        }
    }

    /// After an SPH step of `dt`: each body's impulse ½dt(F(t) + F(t+dt)) from its rings.
    pub fn after_sph_step<const D: usize>(&mut self, sim: &Simulation<D>, dt: f64) {
        if self.boundary.is_empty() {
            return;
        }
        let nb = self.world.body_count();
        let f_new = self.boundary.wrench(&sim.particles, &self.world, nb);
        for (b, (old, new)) in self.f_old.iter().zip(&f_new).enumerate() {
            let j = (old.0 + new.0) * (0.5 * dt);
            let l = (old.1 + new.1) * (0.5 * dt);
            if j != Vector3::zeros() || l != Vector3::zeros() {
                self.world.apply_impulse(BodyId(b), j, l);
                self.impulse += j;
            }
        }
    }

    /// The rigid world's step of `dt`, its broken joints recorded.
    pub fn step_world(&mut self, dt: f64) {
        let ev = self.world.step(dt);
        self.joint_breaks.extend(ev.joint_breaks);
    }

    /// Σ m v of the SPH particles that are not boundary particles, kg m/s.
    pub fn sph_momentum<const D: usize>(&self, sim: &Simulation<D>) -> Vector3<f64> {
        let p = &sim.particles;
        (0..p.len())
            .filter(|&i| !p.fixed[i])
            .fold(Vector3::zeros(), |a, i| a + pad(&p.v[i]) * p.m[i])
    }

    /// One row per body of the world, for the snapshots' `rigid/…` datasets
    /// ([`BodyRows`]).
    pub fn body_rows(&self) -> BodyRows {
        let n = self.world.body_count();
        let mut cols: [Vec<f64>; 8] = Default::default();
        let (mut names, mut active, mut ids) = (Vec::new(), Vec::new(), Vec::new());
        for b in 0..n {
            let id = BodyId(b);
            let (Some(pose), Some((v, w)), Some(c), Some(m)) = (
                self.world.pose(id),
                self.world.velocity(id),
                self.world.com(id),
                self.world.mass(id),
            ) else {
                continue;
            };
            let (bc, be) = self
                .world
                .local_box(id)
                .unwrap_or((Point3::origin(), Vector3::zeros()));
            let q = pose.rotation.quaternion();
            cols[0].extend(pose.translation.vector.iter());
            cols[1].extend([q.w, q.i, q.j, q.k]);
            cols[2].extend(v.iter());
            cols[3].extend(w.iter());
            cols[4].push(m);
            cols[5].extend([c.x, c.y, c.z]);
            cols[6].extend(bc.coords.iter());
            cols[7].extend(be.iter());
            ids.push(b as u64);
            names.push(self.world.body_name(id).unwrap_or("").to_string());
            active.push(u32::from(self.world.is_active(id)));
        }
        let columns = BodyRows::COLUMNS
            .into_iter()
            .zip(cols)
            .map(|((name, width), data)| (name, width, data))
            .collect();
        BodyRows {
            id: ids,
            name: names,
            active,
            columns,
        }
    }
}

/// The bodies of a rigid world, one row each, as plain columns.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyRows {
    /// Body index.
    pub id: Vec<u64>,
    /// Body name.
    pub name: Vec<String>,
    /// 1 while in the world, 0 once retired.
    pub active: Vec<u32>,
    /// (name, width, row-major data) of each column of [`BodyRows::COLUMNS`].
    pub columns: Vec<(&'static str, usize, Vec<f64>)>,
}

impl BodyRows {
    /// The f64 columns and their widths: `position` (body frame origin, m), `orientation`
    /// (unit quaternion w, x, y, z), `linear_velocity` (of the centre of mass, m/s),
    /// `angular_velocity` (rad/s), `mass` (kg), `center_of_mass` (m), `box_center` and
    /// `box_half_extents` (collider box in the body frame, m).
    pub const COLUMNS: [(&'static str, usize); 8] = [
        ("position", 3),
        ("orientation", 4),
        ("linear_velocity", 3),
        ("angular_velocity", 3),
        ("mass", 1),
        ("center_of_mass", 3),
        ("box_center", 3),
        ("box_half_extents", 3),
    ];
}
