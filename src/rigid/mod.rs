//! The rigid side of breakup: a rapier world for the satellite's bus, its components and cold
//! debris ([`rigid_world`], described by [`body_desc`]), the URDF satellite loader
//! ([`satellite`], with [`link_shape`] and [`satellite_error`]) and the inertia formulas of the
//! shapes a satellite is built from ([`shape_inertia`]).
//!
//! A world saves and restores bit for bit for checkpoints ([`RigidWorld::save`],
//! [`rigid_world::save`]: rapier's own serde support into postcard).
//!
//! A scene without rigid bodies has no rigid world: the caller holds an `Option<RigidWorld>`
//! and nothing here allocates otherwise. This module knows nothing of SPH.
//!
//! # rapier 0.36 / parry 0.31 conventions (found by building and running them; tested here)
//! - rapier's public math is glam (`DVec3`, `DQuat`, `Pose`); our public API is nalgebra 0.35
//!   (`Vector3`, `Point3`, `Isometry3`, `Matrix3`) and converts at this boundary
//!   ([`to_na`], [`from_na`], `Isometry3::into()`).
//! - Bodies get their mass properties explicitly (`additional_mass_properties`), colliders have
//!   density 0: the URDF `<inertial>` (or a frozen fragment's particles) is the truth, not the
//!   collider volume. `mass()` reads 0 until `recompute_mass_properties_from_colliders`, which
//!   [`RigidWorld::add_body`] calls.
//! - A fixed joint's `local_frame1`/`local_frame2` are poses in the body frames (not the centre
//!   of mass); `ImpulseJoint::impulses` is the last substep's impulse in the joint frame, linear
//!   part first, so the reaction is impulse / (dt / `num_solver_iterations`).
//! - URDF cylinders run along z, parry's along y: the loader rotates them by 90° about x.
//! - `normalized_max_linear_velocity` defaults to 400 m/s in rapier; debris flies at km/s, so
//!   [`RigidWorld`] raises it.

pub mod body_desc;
pub mod link_shape;
pub mod rigid_world;
pub mod satellite;
pub mod satellite_check;
pub mod satellite_error;
pub mod shape_inertia;
pub mod urdf_structure;
pub mod xml_check;

pub use body_desc::{
    BodyDesc, BodyId, BodyKind, ColliderDesc, Gyroscopic, JointBreak, JointDesc, JointId,
    JointKind, RigidError, RigidOptions, StepEvents, Totals,
};
pub use link_shape::LinkShape;
pub use rigid_world::RigidWorld;
pub use satellite::{LinkInfo, LinkOverride, Placement, Satellite, SatelliteOptions};
pub use satellite_error::SatelliteError;

use nalgebra::{Matrix3, Vector3};
use rapier3d_f64::math::{Matrix, Vector};

/// A glam vector (rapier's `Vector`) as a nalgebra vector.
pub fn to_na(v: Vector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// A nalgebra vector as a glam vector (rapier's `Vector`).
pub fn from_na(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// A nalgebra matrix as a glam matrix (both column-major).
pub fn mat_from_na(m: &Matrix3<f64>) -> Matrix {
    Matrix::from_cols_slice(m.as_slice())
}

/// A glam matrix as a nalgebra matrix.
pub fn mat_to_na(m: &Matrix) -> Matrix3<f64> {
    Matrix3::from_column_slice(&m.to_cols_array())
}
