//! [`RigidWorld`]: the rapier world of a scene's rigid matter (satellite links, cold debris),
//! addressed by our own [`BodyId`]s and names, with breakable joints and conserved totals.
//!
//! Orbit has no gravity, so the default is none. Bodies never sleep (a slowly tumbling fragment
//! must keep moving). Contacts between the colliders of one *assembly* (the links of one intact
//! satellite, which overlap by design: a tank inside the bus) are filtered out by a pair hook.
//!
//! **Rotation.** rapier's own gyroscopic term (an explicit step renormalised to keep |L| in the
//! body frame) lets the world-frame angular momentum of an asymmetric tumbling body drift at
//! O((ω dt)²) per step. [`Gyroscopic::MomentumConserving`] (the default) switches it off and
//! after each step sets every body's ω = I(q_new)⁻¹ I(q_old) ω: the solver's velocities carry
//! its momentum at the pose where it was computed, and the free rotation then keeps each body's
//! spin angular momentum exactly, so the total is conserved to round-off by the rotation update.
//!
//! **Welds.** The bodies (parts) joined by intact fixed joints are one rapier body ([`weld`]):
//! exactly rigid, with the momentum-conserving rotation of one body, until a joint breaks. Our
//! [`BodyId`]s stay the parts: a part's pose, velocity, wrench and impulses are mapped onto its
//! weld's body.
//!
//! **Joint breakup.** A fixed joint's load is computed from Newton–Euler on the parts beyond it
//! ([`weld`]). A revolute joint is a rapier impulse joint: rapier solves a step as
//! `num_solver_iterations` substeps and keeps the last substep's joint impulse, so its reaction
//! is impulse / (dt / substeps) (measured: a spinning pair reads 1/4 of its centripetal force
//! with impulse / dt at 4 substeps). A joint whose force or torque, low-pass filtered over its
//! response time ([`weld::failure`]: a µs pulse counts by its impulse, a quasi-static load by
//! its force), exceeds its threshold is removed and reported as a [`JointBreak`] (the filtered
//! load that broke it), and its weld splits.

use super::body_desc::check_mass;
use super::{
    from_na, BodyDesc, BodyId, BodyKind, Gyroscopic, JointBreak, JointDesc, JointId, JointKind,
    RigidError, RigidOptions, StepEvents,
};
use nalgebra::{Isometry3, Matrix3, Point3, Vector3};
use rapier3d_f64::math::{Rotation, Vector};
use rapier3d_f64::prelude::*;
use std::collections::BTreeMap;
use std::sync::mpsc::{channel, Receiver};

mod queries;
pub mod save;
pub mod weld;

/// One part (our body): its own rapier body, and where it sits in the weld that carries it.
#[derive(serde::Serialize, serde::Deserialize)]
struct BodyEntry {
    name: String,
    /// The rapier body made for this part (it carries the part's weld while the part is its
    /// root; disabled while another part's body carries it).
    handle: RigidBodyHandle,
    /// The root part whose rapier body carries this part (itself when it is the root).
    carrier: usize,
    /// This part's frame in the carrier's body frame.
    offset: Isometry3<f64>,
    fixed: bool,
    mass: f64,
    /// Centre of mass in the part frame.
    local_com: Point3<f64>,
    /// Inertia about the centre of mass, part axes.
    inertia: Matrix3<f64>,
    colliders: Vec<ColliderHandle>,
    /// The colliders' poses in the part frame.
    collider_poses: Vec<Isometry3<f64>>,
    /// Force and torque (about the part's centre of mass) applied every step.
    wrench: (Vector3<f64>, Vector3<f64>),
    /// Impulses applied since the last step: linear, angular about the part's centre of mass.
    pending: (Vector3<f64>, Vector3<f64>),
    retired: bool,
}

#[derive(serde::Serialize, serde::Deserialize)]
struct JointEntry {
    name: String,
    /// The rapier joint (revolute joints between two welds).
    handle: Option<ImpulseJointHandle>,
    /// The roots the rapier joint was built between.
    carriers: (usize, usize),
    bodies: (BodyId, BodyId),
    frame1: Isometry3<f64>,
    frame2: Isometry3<f64>,
    kind: JointKind,
    max_force: Option<f64>,
    max_torque: Option<f64>,
    intact: bool,
    /// The load (N, N m) a fixed joint carried in the last step.
    load: (f64, f64),
    /// Time constant τ of the low pass the thresholds apply to, s ([`weld::failure`]).
    response_time: f64,
    /// The step loads filtered over `response_time` (joint axes).
    effective: weld::failure::Filtered,
}

/// Filters contacts between colliders of one assembly (user data's high 64 bits).
struct AssemblyFilter;

impl PhysicsHooks for AssemblyFilter {
    fn filter_contact_pair(&self, c: &PairFilterContext) -> Option<SolverFlags> {
        let a1 = c.colliders[c.collider1].user_data >> 64;
        let a2 = c.colliders[c.collider2].user_data >> 64;
        if a1 != 0 && a1 == a2 {
            None
        } else {
            Some(SolverFlags::COMPUTE_RIGID_IMPULSES)
        }
    }
}

/// The rapier world of a scene's rigid matter.
pub struct RigidWorld {
    options: RigidOptions,
    params: IntegrationParameters,
    pipeline: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: DefaultBroadPhase,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
    collector: ChannelEventCollector,
    collision_recv: Receiver<CollisionEvent>,
    force_recv: Receiver<ContactForceEvent>,
    entries: Vec<BodyEntry>,
    by_name: BTreeMap<String, BodyId>,
    joints: Vec<JointEntry>,
    time: f64,
    steps: u64,
}

impl RigidWorld {
    /// An empty world.
    pub fn new(options: RigidOptions) -> Self {
        let params = IntegrationParameters {
            num_solver_iterations: options.solver_iterations.max(1),
            normalized_max_linear_velocity: options.max_linear_velocity,
            max_ccd_substeps: 0,
            ..Default::default()
        };
        let (cs, collision_recv) = channel();
        let (fs, force_recv) = channel();
        let (ts, _) = channel();
        Self {
            options,
            params,
            pipeline: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: DefaultBroadPhase::default(),
            narrow_phase: NarrowPhase::new(),
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            collector: ChannelEventCollector::new(cs, fs, ts),
            collision_recv,
            force_recv,
            entries: Vec::new(),
            by_name: BTreeMap::new(),
            joints: Vec::new(),
            time: 0.0,
            steps: 0,
        }
    }

    /// Sets the distance within which rapier makes speculative contacts, m (its default is
    /// 2 cm, which stops mm-scale debris centimetres before it meets anything when a step is
    /// long: the handover, which predicts fast contacts itself, sets it to a fraction of the
    /// kernel support).
    pub fn set_prediction_distance(&mut self, d: f64) {
        if d > 0.0 && d.is_finite() {
            self.params.normalized_prediction_distance = d / self.params.length_unit;
        }
    }

    /// The options the world was built with.
    pub fn options(&self) -> &RigidOptions {
        &self.options
    }

    /// Adds a body with its colliders; mass properties are set explicitly from `desc`. In 2D
    /// the locked velocity components (z, ω_x, ω_y) are dropped: rapier's `LockedAxes` only
    /// stops the solver from changing them.
    pub fn add_body(&mut self, mut desc: BodyDesc) -> Result<BodyId, RigidError> {
        (desc.linvel, desc.angvel) = self.planar(desc.linvel, desc.angvel);
        if self.by_name.contains_key(&desc.name) {
            return Err(RigidError::Duplicate {
                what: "body",
                name: desc.name,
            });
        }
        if desc.kind == BodyKind::Dynamic {
            check_mass(&desc.name, desc.mass, &desc.inertia)?;
        }
        let id = BodyId(self.entries.len());
        let builder = match desc.kind {
            BodyKind::Dynamic => RigidBodyBuilder::dynamic(),
            BodyKind::Fixed => RigidBodyBuilder::fixed(),
        };
        let mut builder = builder
            .pose(desc.pose.into())
            .can_sleep(false)
            .gyroscopic_forces_enabled(self.options.gyroscopic == Gyroscopic::Rapier)
            .user_data(id.0 as u128);
        if desc.kind == BodyKind::Dynamic {
            let com = from_na(&desc.local_com.coords);
            builder = builder
                .additional_mass_properties(mass_properties(com, desc.mass, &desc.inertia))
                .linvel(from_na(&desc.linvel))
                .angvel(from_na(&desc.angvel));
        }
        if self.options.two_d {
            builder = builder.locked_axes(
                LockedAxes::TRANSLATION_LOCKED_Z
                    | LockedAxes::ROTATION_LOCKED_X
                    | LockedAxes::ROTATION_LOCKED_Y,
            );
        }
        let handle = self.bodies.insert(builder);
        let user = ((desc.assembly as u128) << 64) | id.0 as u128;
        let (mut colliders, mut collider_poses) = (Vec::new(), Vec::new());
        for c in desc.colliders {
            collider_poses.push(c.pose);
            let collider = ColliderBuilder::new(c.shape)
                .position(c.pose.into())
                .density(0.0)
                .friction(c.friction)
                .restitution(c.restitution)
                .user_data(user)
                .active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS)
                .active_events(ActiveEvents::COLLISION_EVENTS | ActiveEvents::CONTACT_FORCE_EVENTS)
                .contact_force_event_threshold(0.0);
            colliders.push(
                self.colliders
                    .insert_with_parent(collider, handle, &mut self.bodies),
            );
        }
        self.bodies[handle].recompute_mass_properties_from_colliders(&self.colliders);

        self.by_name.insert(desc.name.clone(), id);
        self.entries.push(BodyEntry {
            name: desc.name,
            handle,
            carrier: id.0,
            offset: Isometry3::identity(),
            fixed: desc.kind == BodyKind::Fixed,
            mass: desc.mass,
            local_com: desc.local_com,
            inertia: desc.inertia,
            colliders,
            collider_poses,
            wrench: (Vector3::zeros(), Vector3::zeros()),
            pending: (Vector3::zeros(), Vector3::zeros()),
            retired: false,
        });
        Ok(id)
    }

    /// Adds a joint (contacts between its two bodies disabled). A fixed joint welds the two
    /// bodies' welds into one rapier body ([`weld`]; velocities from their combined momenta).
    pub fn add_joint(&mut self, desc: JointDesc) -> Result<JointId, RigidError> {
        if self.joints.iter().any(|j| j.name == desc.name) {
            return Err(RigidError::Duplicate {
                what: "joint",
                name: desc.name,
            });
        }
        for b in [desc.body1, desc.body2] {
            if b.0 >= self.entries.len() || self.entries[b.0].retired {
                return Err(unknown(desc.name, b));
            }
        }
        let id = JointId(self.joints.len());
        self.joints.push(weld::entry(&desc));
        if desc.kind == JointKind::Fixed {
            self.weld(desc.body1.0, desc.body2.0);
        } else {
            self.sync_joints();
        }
        Ok(id)
    }

    /// Advances the world by `dt` seconds, then breaks overloaded joints.
    pub fn step(&mut self, dt: f64) -> StepEvents {
        self.params.dt = dt;
        let conserve =
            self.options.gyroscopic == Gyroscopic::MomentumConserving && !self.options.two_d;
        let roots: Vec<usize> = self.roots().filter(|&r| !self.entries[r].fixed).collect();
        let before: Vec<Rotation> = if conserve {
            roots
                .iter()
                .map(|&r| *self.bodies[self.entries[r].handle].rotation())
                .collect()
        } else {
            Vec::new()
        };
        let start = self.weld_start();
        // Each weld's wrench: its parts' forces, torques about its centre (one pass).
        let mut wrench = vec![(Vector3::zeros(), Vector3::zeros()); self.entries.len()];
        for (q, e) in self.entries.iter().enumerate() {
            let (fq, tq) = e.wrench;
            if e.retired || (fq == Vector3::zeros() && tq == Vector3::zeros()) {
                continue;
            }
            let (c, _, _) = self.field(e.carrier);
            let cq = self.part_pose(q) * e.local_com;
            let w = &mut wrench[e.carrier];
            w.0 += fq;
            w.1 += tq + (cq - c).cross(&fq);
        }
        for &r in &roots {
            let (f, t) = wrench[r];
            let rb = &mut self.bodies[self.entries[r].handle];
            rb.reset_forces(true);
            rb.reset_torques(true);
            rb.add_force(from_na(&f), true);
            rb.add_torque(from_na(&t), true);
        }
        self.pipeline.step(
            from_na(&self.options.gravity),
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &AssemblyFilter,
            &self.collector,
        );
        self.time += dt;
        self.steps += 1;
        if conserve {
            for (&r, q_old) in roots.iter().zip(before) {
                let rb = &mut self.bodies[self.entries[r].handle];
                let mp = &rb.mass_properties().local_mprops;
                let l = world_inertia(mp, q_old, false) * rb.angvel();
                let w = world_inertia(mp, *rb.rotation(), true) * l;
                rb.set_angvel(w, false);
            }
        }
        self.weld_loads(&start, dt);
        for e in &mut self.entries {
            e.pending = (Vector3::zeros(), Vector3::zeros());
        }
        let mut events = StepEvents {
            joint_breaks: self.break_joints(dt),
            ..Default::default()
        };
        events.collisions.extend(self.collision_recv.try_iter());
        events.contact_forces.extend(self.force_recv.try_iter());
        events
    }

    fn break_joints(&mut self, dt: f64) -> Vec<JointBreak> {
        let mut out = Vec::new();
        let mut split = Vec::new();
        self.filter_revolute_loads(dt);
        for k in 0..self.joints.len() {
            let Some((force, torque)) = self.joint_effective_load(JointId(k)) else {
                continue;
            };
            let j = &mut self.joints[k];
            let over = |x: f64, max: Option<f64>| max.is_some_and(|m| x > m);
            if over(force, j.max_force) || over(torque, j.max_torque) {
                j.intact = false;
                if let Some(h) = j.handle.take() {
                    self.impulse_joints.remove(h, true);
                }
                if j.kind == JointKind::Fixed {
                    split.push(self.entries[j.bodies.0 .0].carrier);
                }
                out.push(JointBreak {
                    joint: JointId(k),
                    name: j.name.clone(),
                    bodies: j.bodies,
                    force,
                    torque,
                    time: self.time,
                });
            }
        }
        split.sort_unstable();
        split.dedup();
        for root in split {
            self.split(root);
        }
        out
    }

    /// Reaction (force N, torque N m) a joint carried in the last step of length `dt` (a
    /// fixed joint: over the step, from Newton–Euler, computed only when some fixed joint has
    /// a threshold; a revolute joint: rapier's last substep). `None` once broken.
    pub fn joint_reaction(&self, id: JointId, dt: f64) -> Option<(f64, f64)> {
        let j = self.joints.get(id.0)?;
        if !j.intact {
            return None;
        }
        if j.kind == JointKind::Fixed {
            return Some(j.load);
        }
        let substep = dt / self.params.num_solver_iterations as f64;
        Some(reaction(
            &self.impulse_joints.get(j.handle?)?.impulses,
            substep,
        ))
    }

    /// Whether a joint is still in place.
    pub fn joint_intact(&self, id: JointId) -> bool {
        self.joints.get(id.0).is_some_and(|j| j.intact)
    }

    /// A joint by name.
    pub fn joint_id(&self, name: &str) -> Option<JointId> {
        self.joints.iter().position(|j| j.name == name).map(JointId)
    }

    /// Number of joints ever added (broken ones included).
    pub fn joint_count(&self) -> usize {
        self.joints.len()
    }

    /// The velocity with the components a 2D world locks removed (unchanged in 3D).
    fn planar(&self, v: Vector3<f64>, w: Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        if self.options.two_d {
            (Vector3::new(v.x, v.y, 0.0), Vector3::new(0.0, 0.0, w.z))
        } else {
            (v, w)
        }
    }

    /// Sets a body's velocity (centre of mass, angular in world axes; 2D drops locked parts):
    /// its whole weld takes the rigid motion that gives the body this velocity.
    pub fn set_velocity(&mut self, id: BodyId, linvel: Vector3<f64>, angvel: Vector3<f64>) {
        let Some(k) = self.live(id) else { return };
        let c = self.part_pose(k) * self.entries[k].local_com;
        let root = self.entries[k].carrier;
        self.set_field(root, c, linvel, angvel);
        for q in self.parts_of(root) {
            self.entries[q].pending = (Vector3::zeros(), Vector3::zeros());
        }
    }

    /// Sets the external force and torque (about the centre of mass) on a body; they stay
    /// applied every step until set again.
    pub fn set_wrench(&mut self, id: BodyId, force: Vector3<f64>, torque: Vector3<f64>) {
        if let Some(k) = self.live(id) {
            self.entries[k].wrench = (force, torque);
        }
    }

    /// Adds an impulse (N s, through the centre of mass) and an angular impulse (N m s, world
    /// axes) to a body's momentum now: the SPH boundary wrench of a step, applied once
    /// ([`crate::coupling::boundary`]). 2D drops the locked parts.
    pub fn apply_impulse(&mut self, id: BodyId, impulse: Vector3<f64>, angular: Vector3<f64>) {
        let (impulse, angular) = self.planar(impulse, angular);
        let Some(k) = self.live(id) else { return };
        let root = self.entries[k].carrier;
        if self.entries[root].fixed {
            return;
        }
        let (c, _, _) = self.field(root);
        let cq = self.part_pose(k) * self.entries[k].local_com;
        let (lin, ang) = self.planar(impulse, angular + (cq - c).cross(&impulse));
        let rb = &mut self.bodies[self.entries[root].handle];
        rb.apply_impulse(from_na(&lin), true);
        rb.apply_torque_impulse(from_na(&ang), true);
        let p = &mut self.entries[k].pending;
        p.0 += impulse;
        p.1 += angular;
    }

    /// Takes a body out of the world for good (a component woken whole into SPH): its joints
    /// are removed, its weld splits, and it is disabled (no contacts, no motion, left out of
    /// the totals). Returns the names of the joints removed.
    pub fn retire(&mut self, id: BodyId) -> Vec<String> {
        let Some(k) = self.live(id) else {
            return Vec::new();
        };
        let mut removed = Vec::new();
        for j in &mut self.joints {
            if j.intact && (j.bodies.0 == id || j.bodies.1 == id) {
                j.intact = false;
                if let Some(h) = j.handle.take() {
                    self.impulse_joints.remove(h, true);
                }
                removed.push(j.name.clone());
            }
        }
        self.split(self.entries[k].carrier);
        let h = self.entries[k].handle;
        self.bodies[h].set_enabled(false);
        self.entries[k].retired = true;
        removed
    }
}

fn unknown(name: String, body: BodyId) -> RigidError {
    RigidError::UnknownBody { name, body }
}

/// |linear impulse| / dt and |angular impulse| / dt.
fn reaction(imp: &[f64; 6], dt: f64) -> (f64, f64) {
    let n = |a: &[f64]| a.iter().map(|x| x * x).sum::<f64>().sqrt() / dt;
    (n(&imp[..3]), n(&imp[3..]))
}

/// World inertia tensor (or its inverse) of a body at rotation `q`.
/// Mass properties with the inertia tensor `inertia` (body frame, about `com`), its principal
/// frame found here. parry's `MassProperties::with_inertia_matrix` returns a wrong principal
/// frame for some tensors with products of inertia (a 2D fragment's tensor with I_xy ≠ 0 came
/// back with the z eigenvalue swapped with an in-plane one: `validation/handover/README.md`;
/// test `explicit_inertia_is_kept`): the eigenvectors of nalgebra's symmetric
/// eigen-decomposition, made a proper rotation (det +1), give the frame instead.
pub fn mass_properties(com: Vector, mass: f64, inertia: &nalgebra::Matrix3<f64>) -> MassProperties {
    let eig = nalgebra::SymmetricEigen::new(*inertia);
    let mut axes = eig.eigenvectors;
    if axes.determinant() < 0.0 {
        let flipped = -axes.column(2);
        axes.set_column(2, &flipped);
    }
    let rot = nalgebra::UnitQuaternion::from_rotation_matrix(
        &nalgebra::Rotation3::from_matrix_unchecked(axes),
    );
    let q = Rotation::from_xyzw(rot.i, rot.j, rot.k, rot.w);
    let d = eig.eigenvalues;
    MassProperties::with_principal_inertia_frame(com, mass, Vector::new(d[0], d[1], d[2]), q)
}

fn world_inertia(mp: &MassProperties, q: Rotation, inverse: bool) -> rapier3d_f64::math::Matrix {
    let r = rapier3d_f64::math::Matrix::from_quat(q * mp.principal_inertia_local_frame);
    let d = if inverse {
        mp.inv_principal_inertia
    } else {
        mp.principal_inertia()
    };
    r * rapier3d_f64::math::Matrix::from_diagonal(d) * r.transpose()
}
