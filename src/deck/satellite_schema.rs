//! The `[satellite]` section of a deck: a URDF satellite placed in the scene as dormant rigid
//! matter, with the settings of the wake rule ([`crate::coupling::wake`]).

use crate::rigid::LinkOverride;
use crate::units::de;
use serde::Deserialize;
use std::collections::BTreeMap;

/// `[satellite]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SatelliteSection {
    /// The URDF file, relative to the deck's folder.
    pub urdf: String,
    /// Sidecar options (wall thicknesses, fills, joint thresholds, the TOML of
    /// [`crate::rigid::SatelliteOptions`]), relative to the deck's folder; default the URDF's
    /// path with extension `.toml` when that file exists.
    #[serde(default)]
    pub options: Option<String>,
    /// Position of the root link frame, 3 lengths; default the origin.
    #[serde(default, deserialize_with = "opt_length_vec")]
    pub position: Option<Vec<f64>>,
    /// Orientation of the root link as fixed-axis roll, pitch, yaw (3 angles); default none.
    #[serde(default, deserialize_with = "opt_angle_vec")]
    pub orientation: Option<Vec<f64>>,
    /// Velocity of the satellite's centre of mass, 3 speeds; default at rest.
    #[serde(default, deserialize_with = "opt_velocity_vec")]
    pub velocity: Option<Vec<f64>>,
    /// Angular velocity, 3 numbers in rad/s; default none.
    #[serde(default)]
    pub angular_velocity: Option<Vec<f64>>,
    /// Lattice spacing Δx of woken matter (length); required.
    #[serde(deserialize_with = "de::length")]
    pub spacing: f64,
    /// Smallest normal closing speed that wakes a component (speed); default per component
    /// Y / (ρ0 c0) of its material ([`crate::coupling::yield_wake_speed`]).
    #[serde(default, deserialize_with = "de::opt_velocity")]
    pub wake_speed: Option<f64>,
    /// Radius of a woken patch (length); default [`WAKE_RADIUS_FACTOR`] × the largest extent
    /// of the deck's bodies (the impactors).
    #[serde(default, deserialize_with = "de::opt_length")]
    pub wake_radius: Option<f64>,
    /// Look-ahead of the contact prediction in SPH steps; default 5.
    #[serde(default = "default_lookahead", deserialize_with = "de::dimensionless")]
    pub lookahead_steps: f64,
    /// Thickness of the boundary shell around a patch in units of the kernel support 2h;
    /// default 2.
    #[serde(default = "default_layers", deserialize_with = "de::dimensionless")]
    pub boundary_layers: f64,
    /// Per-link overrides (`material`, `wall_thickness`, `fill`), replacing the sidecar's.
    #[serde(default)]
    pub link_overrides: BTreeMap<String, LinkOverride>,
    /// Break thresholds `[force N, torque N m]` by joint name, replacing the sidecar's.
    #[serde(default)]
    pub joint_thresholds: BTreeMap<String, (f64, f64)>,
    /// Response time of every joint (time), replacing the sidecar's response times: the break
    /// thresholds apply to the joint loads low-pass filtered over it
    /// ([`crate::rigid::rigid_world::weld::failure`]).
    #[serde(default, deserialize_with = "de::opt_time")]
    pub joint_response_time: Option<f64>,
}

/// Default wake radius as a multiple of the largest impactor extent: a hypervelocity hole in
/// a thin wall is 1–3 projectile diameters across (Piekutowski 1990, Int. J. Impact Eng. 10),
/// so a patch of radius 3 d holds the hole and its plastic rim.
pub const WAKE_RADIUS_FACTOR: f64 = 3.0;

fn default_lookahead() -> f64 {
    5.0
}
fn default_layers() -> f64 {
    2.0
}

fn opt_length_vec<'d, D: serde::Deserializer<'d>>(d: D) -> Result<Option<Vec<f64>>, D::Error> {
    de::length_vec(d).map(Some)
}
fn opt_velocity_vec<'d, D: serde::Deserializer<'d>>(d: D) -> Result<Option<Vec<f64>>, D::Error> {
    de::velocity_vec(d).map(Some)
}
fn opt_angle_vec<'d, D: serde::Deserializer<'d>>(d: D) -> Result<Option<Vec<f64>>, D::Error> {
    #[derive(Deserialize)]
    struct A(#[serde(deserialize_with = "de::angle")] f64);
    Vec::<A>::deserialize(d).map(|v| Some(v.into_iter().map(|a| a.0).collect()))
}
