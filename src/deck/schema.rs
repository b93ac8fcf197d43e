//! The serde schema of a deck (`decks/reference.toml` documents every key).
//!
//! Every section denies unknown keys; dimensional values accept numbers (SI) or strings with units
//! through [`crate::units::de`].

pub use crate::geometry::{Axis, Shape};
use crate::sim::DensityMode;
use crate::sph::solid::ArtificialStress;
use crate::sph::viscosity::Viscosity;
use crate::sph::Kernel;
use crate::units::de;
use serde::Deserialize;
use std::collections::BTreeMap;

/// A whole deck.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Deck {
    /// `[simulation]`: dimension, end time, time-step coefficients.
    pub simulation: SimulationSection,
    /// `[sph]`: kernel, smoothing length, density, viscosity.
    #[serde(default)]
    pub sph: SphSection,
    /// `[materials.NAME]`: deck materials, each from a library entry (`base`) with overrides.
    #[serde(default)]
    pub materials: BTreeMap<String, toml::Table>,
    /// `[[bodies]]`: the matter of the scene.
    #[serde(default)]
    pub bodies: Vec<Body>,
    /// `[[walls]]`: rigid planar walls (mirror ghost particles, `sph::walls`).
    #[serde(default)]
    pub walls: Vec<super::walls::WallSpec>,
    /// `[[sources]]`: energy deposited at t = 0 (e.g. a Sedov blast).
    #[serde(default)]
    pub sources: Vec<Source>,
    /// `[output]`: when to write snapshots.
    #[serde(default)]
    pub output: OutputSection,
    /// `[satellite]`: a URDF satellite as dormant rigid matter that wakes into SPH (3D only).
    #[serde(default)]
    pub satellite: Option<super::satellite_schema::SatelliteSection>,
    /// `[handover]`: debris frozen into rigid bodies and woken again (2D and 3D).
    #[serde(default)]
    pub handover: Option<super::handover_schema::HandoverSection>,
}

/// `[simulation]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSection {
    /// Optional run name (default: the deck file's stem).
    #[serde(default)]
    pub name: Option<String>,
    /// Spatial dimension: 1, 2 (plane strain) or 3.
    pub dimension: usize,
    /// Simulated end time, s.
    #[serde(deserialize_with = "de::time")]
    pub end_time: f64,
    /// Courant number of the CFL and viscosity criteria; default 0.3.
    #[serde(default = "default_cfl", deserialize_with = "de::dimensionless")]
    pub cfl: f64,
    /// Coefficient of the acceleration criterion √(h/|a|); default 0.25.
    #[serde(default = "default_accel", deserialize_with = "de::dimensionless")]
    pub acceleration_factor: f64,
    /// Largest growth of dt from one step to the next; default 1.25.
    #[serde(default = "default_growth", deserialize_with = "de::dimensionless")]
    pub max_dt_growth: f64,
    /// K of the viscosity time-step criterion C h/(c + K(α c + β max μ)); default 1.2 (Hernquist
    /// & Katz 1989), 0.6 in Monaghan (1992, §10). `src/sph/timestep.rs` tells when it matters.
    #[serde(default = "default_viscous_dt", deserialize_with = "de::dimensionless")]
    pub viscosity_dt_coefficient: f64,
    /// Stop after this many steps even before `end_time` (default: no limit).
    #[serde(default)]
    pub max_steps: Option<u64>,
    /// The memory the run may need, bytes ("16 GiB", "500 MB" or a whole number of bytes);
    /// default: the machine's available memory ([`crate::deck::scene::memory`]).
    #[serde(default, deserialize_with = "memory_limit")]
    pub memory_limit: Option<u64>,
    /// Stop as soon as the debris field is final (`coupling::NotFinal`: no active SPH
    /// particle, no two bodies that can still meet above a wake speed), `end_time` then being
    /// the longest the run may take; needs `[handover]`. Default false.
    #[serde(default)]
    pub stop_when_final: bool,
}

fn memory_limit<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<u64>, D::Error> {
    use serde::de::Error;
    let v = toml::Value::deserialize(d)?;
    let parsed = match &v {
        toml::Value::Integer(i) if *i > 0 => Some(*i as u64),
        toml::Value::String(s) => crate::deck::scene::memory::parse_size(s),
        _ => None,
    };
    parsed.map(Some).ok_or_else(|| {
        D::Error::custom(format!(
            "expected a memory size such as \"16 GiB\" or \"500 MB\" (units B, kB, MB, GB, TB, KiB, MiB, GiB, TiB), found {v}"
        ))
    })
}

fn default_cfl() -> f64 {
    0.3
}
fn default_viscous_dt() -> f64 {
    1.2
}
fn default_accel() -> f64 {
    0.25
}
fn default_growth() -> f64 {
    1.25
}
fn default_h_over_dx() -> f64 {
    1.3
}

/// `[sph]`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphSection {
    /// `cubic_spline` (default, the paper's B-spline) or `wendland_c2`.
    #[serde(default)]
    pub kernel: Kernel,
    /// Smoothing length as a length (overrides `h_over_dx` for every body).
    #[serde(default, deserialize_with = "de::opt_length")]
    pub h: Option<f64>,
    /// Smoothing length as a ratio to each body's particle spacing; default 1.3.
    #[serde(default = "default_h_over_dx", deserialize_with = "de::dimensionless")]
    pub h_over_dx: f64,
    /// `continuity` (default) or `summation` (the paper's eq. 6).
    #[serde(default)]
    pub density: DensityMode,
    /// Evolve h with dh/dt = −h/(Dρ) dρ/dt; default false.
    #[serde(default)]
    pub variable_h: bool,
    /// Monaghan–Gingold artificial viscosity.
    #[serde(default)]
    pub viscosity: Viscosity,
    /// Price's (2008) artificial conductivity of fluids; present = on.
    #[serde(default)]
    pub conductivity: Option<crate::sph::conductivity::Conductivity>,
    /// Correct the kernel gradient of solids with the matrix B⁻ᵀ (Randles–Libersky / Bonet–Lok)
    /// in the velocity gradient, momentum and energy (`sph::solid`); default false.
    #[serde(default)]
    pub corrected_gradient: bool,
    /// Monaghan's artificial stress against the tensile instability of solids; present = on.
    #[serde(default)]
    pub artificial_stress: Option<ArtificialStress>,
    /// `continuum` (default) or `frictionless`: how particles of different bodies interact.
    #[serde(default)]
    pub body_contact: crate::sph::solid::BodyContact,
    /// `mass` (default) or `volume`: the pair form between particles of different materials
    /// (`sph::solid::InterfaceForm`).
    #[serde(default)]
    pub material_interface: crate::sph::solid::InterfaceForm,
    /// Compatible energy (Owen 2014; `sph::compatible`): the energy update that matches the
    /// pair forces' work over each half kick, fluids only; default false.
    #[serde(default)]
    pub compatible_energy: bool,
    /// The kernel gradient of the fluid loop: `kernel` (default) or `corrected`, the
    /// symmetrised corrected gradient of Bonet & Lok (1999), with wall-ghost terms
    /// (`sph::gradient`); fluids only.
    #[serde(default)]
    pub fluid_gradient: crate::sph::gradient::FluidGradient,
}

impl Default for SphSection {
    fn default() -> Self {
        SphSection {
            kernel: Kernel::default(),
            h: None,
            h_over_dx: default_h_over_dx(),
            density: DensityMode::default(),
            variable_h: false,
            viscosity: Viscosity::default(),
            conductivity: None,
            corrected_gradient: false,
            artificial_stress: None,
            body_contact: Default::default(),
            material_interface: Default::default(),
            compatible_energy: false,
            fluid_gradient: Default::default(),
        }
    }
}

/// `[[bodies]]`: a shape filled with particles of one material on a regular lattice.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Name used in outputs and messages (default `body<k>`).
    #[serde(default)]
    pub name: Option<String>,
    /// A key of `[materials]`, or a library material name used as is.
    pub material: String,
    /// Fill material of a container's interior (shapes with `wall`, rings).
    #[serde(default)]
    pub fill: Option<String>,
    /// Lattice spacing Δx, m.
    #[serde(deserialize_with = "de::length")]
    pub spacing: f64,
    /// The geometry.
    pub shape: Shape,
    /// Initial velocity (default at rest). A table only: an array such as `[0, -7000]` would
    /// otherwise be read positionally as `speed = 0, direction = -7000`.
    #[serde(default, deserialize_with = "opt_table")]
    pub velocity: Option<Velocity>,
    /// Initial density (default the material's ρ0), kg/m³.
    #[serde(default, deserialize_with = "de::opt_density")]
    pub density: Option<f64>,
    /// Initial pressure, Pa: sets the internal energy through the EOS.
    #[serde(default, deserialize_with = "de::opt_pressure")]
    pub pressure: Option<f64>,
    /// Initial specific internal energy, J/kg (default 0, or from `pressure`).
    #[serde(default, deserialize_with = "de::opt_specific_energy")]
    pub internal_energy: Option<f64>,
    /// Fixed particles (ghost layers): part of every sum, never moved.
    #[serde(default)]
    pub fixed: bool,
}

/// Initial velocity: `{ speed, direction [, elevation] }` or `{ vector = [...] }`.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Velocity {
    /// Speed, m/s.
    #[serde(default, deserialize_with = "de::opt_velocity")]
    pub speed: Option<f64>,
    /// Direction angle from +x, counter-clockwise in the x–y plane (default 0).
    #[serde(default, deserialize_with = "de::opt_angle")]
    pub direction: Option<f64>,
    /// Elevation above the x–y plane, 3D only (default 0).
    #[serde(default, deserialize_with = "de::opt_angle")]
    pub elevation: Option<f64>,
    /// The velocity as a vector of D speeds.
    #[serde(default, deserialize_with = "opt_velocity_vec")]
    pub vector: Option<Vec<f64>>,
}

/// Reads a struct from a TOML table only. Serde's derived structs also accept a sequence, read
/// positionally; for a deck that turns a mistyped `velocity = [0, -7000]` into a speed of 0.
fn opt_table<'d, D, T>(d: D) -> Result<Option<T>, D::Error>
where
    D: serde::Deserializer<'d>,
    T: Deserialize<'d>,
{
    struct TableOnly<T>(std::marker::PhantomData<T>);
    impl<'d, T: Deserialize<'d>> serde::de::Visitor<'d> for TableOnly<T> {
        type Value = T;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a table of named keys (an array is not read positionally)")
        }
        fn visit_map<A: serde::de::MapAccess<'d>>(self, map: A) -> Result<T, A::Error> {
            T::deserialize(serde::de::value::MapAccessDeserializer::new(map))
        }
    }
    d.deserialize_map(TableOnly(std::marker::PhantomData))
        .map(Some)
}

fn opt_velocity_vec<'d, D: serde::Deserializer<'d>>(d: D) -> Result<Option<Vec<f64>>, D::Error> {
    de::velocity_vec(d).map(Some)
}

/// `[[sources]]`: energy added at t = 0.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Source {
    /// Point energy: `energy` (J in 3D, J/m in 2D, J/m² in 1D) shared by mass among the particles
    /// within `radius` of `position` (default radius: 1.5 × the finest spacing).
    PointEnergy {
        /// Where.
        #[serde(deserialize_with = "de::length_vec")]
        position: Vec<f64>,
        /// How much, SI.
        #[serde(deserialize_with = "de::dimensionless")]
        energy: f64,
        /// Deposition radius.
        #[serde(default, deserialize_with = "de::opt_length")]
        radius: Option<f64>,
    },
}

/// `[output]`.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSection {
    /// Simulated time between snapshots (default: only t = 0 and the end).
    #[serde(default, deserialize_with = "de::opt_time")]
    pub interval: Option<f64>,
    /// Explicit snapshot times (in addition to `interval`).
    #[serde(default, deserialize_with = "opt_time_vec")]
    pub times: Option<Vec<f64>>,
    /// Datasets to write (default all).
    #[serde(default)]
    pub fields: Option<Vec<String>>,
    /// Times of PNG frames in `frames/` (each also a snapshot time); default none.
    #[serde(default, deserialize_with = "opt_time_vec")]
    pub frames: Option<Vec<f64>>,
    /// What the frames are coloured by: `material` (default), `speed` or a scalar dataset.
    #[serde(default)]
    pub frame_field: Option<String>,
    /// The x–y region the frames show, 2D and 3D (`{ x = ["-12 cm", "28 cm"], y = ["-20 cm",
    /// "2 cm"] }`); default every particle but the outermost 0.2 % on each axis, which lets the
    /// ejecta of a long run shrink the target to a few pixels.
    #[serde(default, deserialize_with = "opt_table")]
    pub frame_window: Option<FrameWindow>,
    /// Out-of-plane thickness of a 1D or 2D run for the debris report (masses per unit length
    /// × extrusion = kg), m; default the projectile's largest extent. Unused in 3D.
    #[serde(default, deserialize_with = "de::opt_length")]
    pub extrusion: Option<f64>,
    /// Simulated time between checkpoints (default: a checkpoint after every snapshot).
    #[serde(default, deserialize_with = "de::opt_time")]
    pub checkpoint_interval: Option<f64>,
    /// Wall-clock time between checkpoints, s (default 300 s).
    #[serde(default, deserialize_with = "de::opt_time")]
    pub checkpoint_wall: Option<f64>,
}

/// `output.frame_window`: the x and y ranges of the frames, each [low, high].
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameWindow {
    /// x range, m.
    #[serde(deserialize_with = "de::length_vec")]
    pub x: Vec<f64>,
    /// y range, m.
    #[serde(deserialize_with = "de::length_vec")]
    pub y: Vec<f64>,
}

fn opt_time_vec<'d, D: serde::Deserializer<'d>>(d: D) -> Result<Option<Vec<f64>>, D::Error> {
    #[derive(Deserialize)]
    struct T(#[serde(deserialize_with = "de::time")] f64);
    Vec::<T>::deserialize(d).map(|v| Some(v.into_iter().map(|t| t.0).collect()))
}
