//! The descriptions a [`RigidWorld`](super::RigidWorld) is built from and reports with: ids,
//! options, body/collider/joint descriptions, events and totals, and the mass-property checks
//! shared with the URDF loader.

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};
use rapier3d_f64::prelude::{CollisionEvent, ContactForceEvent, SharedShape};

/// Our handle of a body: its index in the world's insertion order (stable; bodies are never
/// removed here, a broken joint only frees them from each other).
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize,
)]
pub struct BodyId(pub usize);

/// Our handle of a joint: its index in insertion order (stays valid after the joint breaks).
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize,
)]
pub struct JointId(pub usize);

/// Whether a body moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyKind {
    /// Integrated by rapier.
    Dynamic,
    /// Never moves (a test fixture, a ground); excluded from the totals.
    Fixed,
}

/// How body rotation handles the gyroscopic term ω × Iω (see the module doc).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Gyroscopic {
    /// rapier's term off; ω re-projected from each body's angular momentum after the step.
    MomentumConserving,
    /// rapier's own explicit, |L|-renormalised gyroscopic term.
    Rapier,
    /// No gyroscopic term at all: ω stays constant between impulses (wrong for asymmetric
    /// tumbling bodies; kept to measure the difference).
    Off,
}

/// Settings of a rigid world (serialisable: a checkpoint carries them with the world).
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct RigidOptions {
    /// Uniform acceleration, m/s². Default zero (orbit).
    pub gravity: Vector3<f64>,
    /// 2D scene: every body is a unit-thickness prism with z translation and x/y rotation
    /// locked (`LockedAxes`). Default false.
    pub two_d: bool,
    /// Rotation integration. Default [`Gyroscopic::MomentumConserving`].
    pub gyroscopic: Gyroscopic,
    /// rapier solver iterations (substeps) per step. Default 4 (rapier's).
    pub solver_iterations: usize,
    /// Speed cap of rapier's solver, m/s. Default 1e6: debris flies at km/s and rapier's own
    /// default (400 m/s) would clamp it.
    pub max_linear_velocity: f64,
}

impl Default for RigidOptions {
    fn default() -> Self {
        Self {
            gravity: Vector3::zeros(),
            two_d: false,
            gyroscopic: Gyroscopic::MomentumConserving,
            solver_iterations: 4,
            max_linear_velocity: 1.0e6,
        }
    }
}

/// One collider of a body.
#[derive(Clone)]
pub struct ColliderDesc {
    /// The parry shape.
    pub shape: SharedShape,
    /// Its pose in the body frame.
    pub pose: Isometry3<f64>,
    /// Coulomb friction coefficient (default 0.5).
    pub friction: f64,
    /// Restitution coefficient (default 0).
    pub restitution: f64,
}

impl ColliderDesc {
    /// A collider of `shape` at `pose` in the body frame with the default friction/restitution.
    pub fn new(shape: SharedShape, pose: Isometry3<f64>) -> Self {
        Self {
            shape,
            pose,
            friction: 0.5,
            restitution: 0.0,
        }
    }
}

/// Everything a body needs; mass properties are explicit (colliders carry no density).
#[derive(Clone)]
pub struct BodyDesc {
    /// Unique name (the URDF link name).
    pub name: String,
    /// Dynamic or fixed.
    pub kind: BodyKind,
    /// Pose of the body frame in the world.
    pub pose: Isometry3<f64>,
    /// Velocity of the centre of mass, m/s.
    pub linvel: Vector3<f64>,
    /// Angular velocity in world axes, rad/s.
    pub angvel: Vector3<f64>,
    /// Mass, kg (> 0 for dynamic bodies).
    pub mass: f64,
    /// Centre of mass in the body frame, m.
    pub local_com: Point3<f64>,
    /// Inertia tensor about the centre of mass in body axes, kg m².
    pub inertia: Matrix3<f64>,
    /// Colliders.
    pub colliders: Vec<ColliderDesc>,
    /// Assembly number: colliders of two bodies with the same non-zero assembly never touch.
    pub assembly: u64,
}

/// The constraint of a joint.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum JointKind {
    /// All six relative degrees of freedom locked.
    Fixed,
    /// Rotation about the x axis of the joint frames free, within `limits` (rad) if given.
    Revolute {
        /// Angle limits [lower, upper], rad.
        limits: Option<[f64; 2]>,
    },
}

/// A joint between two bodies.
#[derive(Clone, Debug)]
pub struct JointDesc {
    /// Unique name (the URDF joint name).
    pub name: String,
    /// First (parent) body.
    pub body1: BodyId,
    /// Second (child) body.
    pub body2: BodyId,
    /// Joint frame in body1's frame.
    pub frame1: Isometry3<f64>,
    /// Joint frame in body2's frame.
    pub frame2: Isometry3<f64>,
    /// Constraint.
    pub kind: JointKind,
    /// Break when the reaction force exceeds this, N (`None`: never on force).
    pub max_force: Option<f64>,
    /// Break when the reaction torque exceeds this, N m (`None`: never on torque).
    pub max_torque: Option<f64>,
}

/// A joint that broke: the structural breakup of the bus.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct JointBreak {
    /// The joint.
    pub joint: JointId,
    /// Its name.
    pub name: String,
    /// Its bodies.
    pub bodies: (BodyId, BodyId),
    /// Reaction force that broke it, N: its step loads filtered over its response time
    /// ([`crate::rigid::rigid_world::weld::failure`]; the step's own with τ = 0).
    pub force: f64,
    /// Reaction torque that broke it, N m (filtered likewise).
    pub torque: f64,
    /// Time at the end of that step, s.
    pub time: f64,
}

/// What happened in one step.
#[derive(Default)]
pub struct StepEvents {
    /// Joints removed this step.
    pub joint_breaks: Vec<JointBreak>,
    /// Contacts started/stopped (rapier's collider handles; see [`crate::rigid::RigidWorld::collider_body`]).
    pub collisions: Vec<CollisionEvent>,
    /// Contact forces of pairs with force events enabled.
    pub contact_forces: Vec<ContactForceEvent>,
}

/// Conserved totals over the dynamic bodies.
#[derive(Clone, Copy, Debug)]
pub struct Totals {
    /// Mass, kg.
    pub mass: f64,
    /// Σ m v, kg m/s.
    pub linear_momentum: Vector3<f64>,
    /// Σ (x − p) × m v + I ω about the requested point p, kg m²/s.
    pub angular_momentum: Vector3<f64>,
    /// Σ ½ m |v|², J.
    pub kinetic_translational: f64,
    /// Σ ½ ω · I ω, J.
    pub kinetic_rotational: f64,
}

/// Why a body or joint could not be added, or a world not saved or restored.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum RigidError {
    /// Two bodies or two joints with one name.
    #[error("duplicate {what} name `{name}`")]
    Duplicate {
        /// "body" or "joint".
        what: &'static str,
        /// The name.
        name: String,
    },
    /// Mass properties a dynamic body cannot have.
    #[error("body `{name}`: {why}")]
    MassProperties {
        /// The body.
        name: String,
        /// What is wrong.
        why: String,
    },
    /// A saved world that cannot be read back ([`RigidWorld::restore`](super::RigidWorld::restore)):
    /// not a rigid-world blob, another format version, truncated or corrupt bytes.
    #[error("rigid world state unreadable: {0}")]
    Unreadable(String),
    /// A world that cannot be saved (a shape rapier cannot serialise, e.g. a custom shape).
    #[error("rigid world state cannot be saved: {0}")]
    Unsaveable(String),
    /// A joint naming a body that is not in the world.
    #[error("joint `{name}`: no body {body:?}")]
    UnknownBody {
        /// The joint.
        name: String,
        /// The missing body.
        body: BodyId,
    },
    /// A joint setting out of range (a negative response time) or an unknown joint.
    #[error("joint `{name}`: {why}")]
    InvalidJoint {
        /// The joint.
        name: String,
        /// What is wrong.
        why: String,
    },
}

/// Positive mass, symmetric positive-definite inertia obeying the triangle inequality.
pub(crate) fn check_mass(name: &str, mass: f64, inertia: &Matrix3<f64>) -> Result<(), RigidError> {
    let err = |why: String| RigidError::MassProperties {
        name: name.into(),
        why,
    };
    if !(mass > 0.0) || !mass.is_finite() {
        return Err(err(format!("mass {mass} kg is not positive")));
    }
    if let Some(why) = inertia_problem(inertia) {
        return Err(err(why));
    }
    Ok(())
}

/// Why an inertia tensor is not physical, or `None` when it is.
pub(crate) fn inertia_problem(i: &Matrix3<f64>) -> Option<String> {
    if i.iter().any(|x| !x.is_finite()) {
        return Some("inertia has a non-finite entry".into());
    }
    let scale = i.abs().max().max(f64::MIN_POSITIVE);
    if (i - i.transpose()).abs().max() > 1e-12 * scale {
        return Some("inertia is not symmetric".into());
    }
    let e = i.symmetric_eigenvalues();
    let mut e: Vec<f64> = e.iter().copied().collect();
    e.sort_by(f64::total_cmp);
    if !(e[0] > 0.0) {
        return Some(format!(
            "inertia is not positive definite (principal moments {:.6e}, {:.6e}, {:.6e} kg m^2)",
            e[0], e[1], e[2]
        ));
    }
    if e[0] + e[1] < e[2] * (1.0 - 1e-9) {
        return Some(format!(
            "principal moments {:.6e} + {:.6e} < {:.6e} kg m^2 violate the triangle inequality",
            e[0], e[1], e[2]
        ));
    }
    None
}
