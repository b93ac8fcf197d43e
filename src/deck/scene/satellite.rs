//! The `[satellite]` of a deck: checked at scene build (the URDF is loaded once to find its
//! links' materials, so every error names the deck and key), and turned into a
//! [`Bodies`](crate::coupling::Bodies) (its rigid world and dormant components) when a run starts.

use super::super::satellite_schema::{SatelliteSection, WAKE_RADIUS_FACTOR};
use super::super::schema::Body;
use super::super::DeckError;
use super::err;
use crate::coupling::wake::LatticeShape;
use crate::coupling::{yield_wake_speed, Bodies, Components, CouplingLink, LinkWake, WakeOptions};
use crate::geometry;
use crate::material::Material;
use crate::rigid::satellite::load;
use crate::rigid::{Placement, RigidOptions, RigidWorld, SatelliteError, SatelliteOptions};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A checked `[satellite]`.
#[derive(Clone, Debug)]
pub struct SatelliteScene {
    /// The URDF file.
    pub urdf: PathBuf,
    /// Sidecar and deck options merged (deck wins, field by field).
    pub options: SatelliteOptions,
    /// Pose and motion.
    pub placement: Placement,
    /// Scene material indices (solid, fill) of each link.
    pub link_materials: BTreeMap<String, (u32, Option<u32>)>,
    /// Deck wake speed, m/s (None: per link from its material).
    pub wake_speed: Option<f64>,
    /// Wake rule settings except the wake speed.
    pub wake: WakeOptions,
    /// Particles the wake may lay (the memory estimate, [`super::memory`]): the links'
    /// lattices (Σ volume / spacing³), at most two wake balls' worth (a patch and a second
    /// strike's, each within `wake_radius` of its impact point; small parts wake whole inside
    /// them).
    pub wake_points: f64,
}

fn vec3(file: &Path, key: &str, v: &Option<Vec<f64>>) -> Result<Vector3<f64>, DeckError> {
    match v {
        None => Ok(Vector3::zeros()),
        Some(v) if v.len() == 3 && v.iter().all(|x| x.is_finite()) => {
            Ok(Vector3::new(v[0], v[1], v[2]))
        }
        Some(v) => Err(err(file, key, "3 finite components", format!("{v:?}"))),
    }
}

/// The satellite's options: its sidecar (`satellite.options`, else `<urdf>.toml` beside the
/// URDF when it exists), with the deck's link overrides, joint thresholds and response time
/// laid over it.
fn satellite_options(
    file: &Path,
    s: &SatelliteSection,
    base: &Path,
    urdf: &Path,
) -> Result<SatelliteOptions, DeckError> {
    let sidecar = match &s.options {
        Some(o) => Some(base.join(o)),
        None => Some(urdf.with_extension("toml")).filter(|p| p.is_file()),
    };
    let mut options = match &sidecar {
        None => SatelliteOptions::default(),
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| {
                err(
                    file,
                    "satellite.options",
                    "a readable TOML file",
                    format!("{}: {e}", p.display()),
                )
            })?;
            SatelliteOptions::from_toml_str(&text, &p.display().to_string())
                .map_err(|e| err(file, "satellite.options", "valid satellite options", e))?
        }
    };
    for (link, o) in &s.link_overrides {
        let entry = options.link_overrides.entry(link.clone()).or_default();
        if o.material.is_some() {
            entry.material = o.material.clone();
        }
        if o.wall_thickness.is_some() {
            entry.wall_thickness = o.wall_thickness;
        }
        if o.fill.is_some() {
            entry.fill = o.fill.clone();
        }
    }
    options.joint_thresholds.extend(s.joint_thresholds.clone());
    if let Some(tau) = s.joint_response_time {
        if !(tau >= 0.0 && tau.is_finite()) {
            let key = "satellite.joint_response_time";
            return Err(err(file, key, "a time >= 0", tau));
        }
        options.joint_response_time = Some(tau);
        options.joint_response_times.clear();
    }
    Ok(options)
}

/// The satellite's pose and initial motion (`satellite.position`, `.orientation` as roll,
/// pitch and yaw, `.velocity`, `.angular_velocity`).
fn placement(file: &Path, s: &SatelliteSection) -> Result<Placement, DeckError> {
    let position = vec3(file, "satellite.position", &s.position)?;
    let rpy = vec3(file, "satellite.orientation", &s.orientation)?;
    Ok(Placement {
        pose: Isometry3::from_parts(
            Translation3::from(position),
            UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z),
        ),
        linvel: vec3(file, "satellite.velocity", &s.velocity)?,
        angvel: vec3(file, "satellite.angular_velocity", &s.angular_velocity)?,
    })
}

/// The wake's scalar keys: spacing, wake speed, look-ahead and boundary layers.
fn check_scalars(file: &Path, s: &SatelliteSection) -> Result<(), DeckError> {
    if !(s.spacing > 0.0) {
        return Err(err(
            file,
            "satellite.spacing",
            "a positive length",
            s.spacing,
        ));
    }
    if let Some(u) = s.wake_speed {
        if !(u >= 0.0) {
            return Err(err(file, "satellite.wake_speed", "a speed ≥ 0", u));
        }
    }
    if !(s.lookahead_steps >= 1.0 && s.lookahead_steps <= 1000.0) {
        let found = s.lookahead_steps;
        return Err(err(
            file,
            "satellite.lookahead_steps",
            "a number in [1, 1000]",
            found,
        ));
    }
    if !(s.boundary_layers >= 1.0 && s.boundary_layers <= 10.0) {
        let found = s.boundary_layers;
        return Err(err(
            file,
            "satellite.boundary_layers",
            "a number in [1, 10]",
            found,
        ));
    }
    Ok(())
}

/// Checks `[satellite]`; `index_of` resolves a material name (deck key or library) to its
/// scene index, adding library materials as needed.
pub(super) fn check_satellite(
    file: &Path,
    s: &SatelliteSection,
    dim: usize,
    bodies: &[Body],
    h_of: &dyn Fn(f64) -> f64,
    index_of: &mut dyn FnMut(&str, String) -> Result<u32, DeckError>,
) -> Result<SatelliteScene, DeckError> {
    if dim != 3 {
        return Err(err(
            file,
            "satellite",
            "a 3D deck (simulation.dimension = 3)",
            format!("dimension {dim}"),
        ));
    }
    let base = file.parent().unwrap_or(Path::new("."));
    let urdf = base.join(&s.urdf);
    let options = satellite_options(file, s, base, &urdf)?;
    let placement = placement(file, s)?;
    check_scalars(file, s)?;
    let impactor = bodies
        .iter()
        .map(|b| {
            let (lo, hi) = geometry::bounds(&b.shape, dim);
            (0..dim).map(|k| hi[k] - lo[k]).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    let wake_radius = s.wake_radius.unwrap_or(WAKE_RADIUS_FACTOR * impactor);
    if !(wake_radius > 0.0) {
        return Err(err(
            file,
            "satellite.wake_radius",
            "a positive length",
            wake_radius,
        ));
    }
    let mut world = RigidWorld::new(RigidOptions::default());
    let sat = load(&urdf, &options, &placement, 1, &mut world).map_err(|e| match e {
        SatelliteError::Options { .. } => err(
            file,
            "satellite.link_overrides",
            "overrides and thresholds of the URDF's links and joints",
            e,
        ),
        _ => err(file, "satellite.urdf", "a loadable URDF satellite", e),
    })?;
    let mut link_materials = BTreeMap::new();
    let mut wake_volume = 0.0;
    for l in &sat.links {
        for (shape, pose) in &l.shapes {
            let fill = l.fill.as_ref().map(|_| 0);
            let lattice = LatticeShape::from_link(shape, *pose, l.wall_thickness, 0, fill);
            if let Some(v) = lattice.map(|x| x.volumes()) {
                wake_volume += v.0 + v.1;
            }
        }
        let key = format!("satellite.link_overrides.{}", l.name);
        let m = index_of(&l.material, format!("{key}.material"))?;
        let f = match &l.fill {
            Some(f) => Some(index_of(f, format!("{key}.fill"))?),
            None => None,
        };
        link_materials.insert(l.name.clone(), (m, f));
    }
    let h = h_of(s.spacing);
    Ok(SatelliteScene {
        urdf,
        options,
        placement,
        link_materials,
        wake_points: {
            let ball = 4.0 / 3.0 * std::f64::consts::PI * wake_radius.powi(3);
            wake_volume.min(2.0 * ball) / s.spacing.powi(3)
        },
        wake_speed: s.wake_speed,
        wake: WakeOptions {
            wake_speed: s.wake_speed.unwrap_or(0.0),
            wake_radius,
            spacing: s.spacing,
            h,
            lookahead_steps: s.lookahead_steps,
            ring: s.boundary_layers * 2.0 * h,
        },
    })
}

impl SatelliteScene {
    /// Loads the satellite into a fresh rigid world, its links the dormant components of the
    /// bodies; particles woken from link k get `Particles::body = body_tag0 + k`.
    pub fn bodies(&self, materials: &[Material], body_tag0: u32) -> Result<Bodies, DeckError> {
        let mut world = RigidWorld::new(RigidOptions::default());
        let file = self.urdf.as_path();
        let sat = load(file, &self.options, &self.placement, 1, &mut world)
            .map_err(|e| err(file, "satellite.urdf", "a loadable URDF satellite", e))?;
        let mut links = Vec::new();
        for l in &sat.links {
            let (m, f) = self
                .link_materials
                .get(&l.name)
                .copied()
                .unwrap_or((0, None));
            let lattice: Vec<LatticeShape> = l
                .shapes
                .iter()
                .filter_map(|(s, pose)| LatticeShape::from_link(s, *pose, l.wall_thickness, m, f))
                .collect();
            let state = if lattice.len() == l.shapes.len() {
                LinkWake::Dormant
            } else {
                LinkWake::NoLattice
            };
            let wake_speed = self
                .wake_speed
                .or_else(|| materials.get(m as usize).and_then(yield_wake_speed))
                .unwrap_or(0.0);
            links.push(CouplingLink {
                name: l.name.clone(),
                body: l.body,
                lattice,
                wake_speed,
                state,
                patches: Vec::new(),
            });
        }
        Ok(Bodies::new(
            world,
            Components::new(links, self.wake, body_tag0),
        ))
    }
}
