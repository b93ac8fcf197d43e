//! The satellite loader: a URDF file (read with `urdf-rs`) → rigid bodies, colliders and
//! breakable joints in a [`RigidWorld`], plus what the SPH side needs to wake a link later
//! (its shapes, breakup material, wall thickness and fill).
//!
//! - Links: `<collision>` geometry (the `<visual>` geometry when a link has no collision):
//!   box, cylinder (URDF z axis, rotated onto parry's y), sphere, capsule and mesh (OBJ through
//!   `tobj`, path relative to the URDF file, collider = convex hull of the vertices).
//! - Mass properties: the `<inertial>` element, set explicitly on the body (colliders carry no
//!   density); rejected unless the mass is positive and the inertia symmetric positive definite
//!   with principal moments obeying the triangle inequality.
//! - Breakup material: the first `<visual><material name="…">` of the link, overridden by
//!   [`SatelliteOptions::link_overrides`]; a link without one is an error.
//! - Joints: fixed and revolute/continuous; break thresholds from
//!   [`SatelliteOptions::joint_thresholds`], else `<limit effort="…">` as the force threshold
//!   (0 or absent: unbreakable); the thresholds apply to the loads filtered over each joint's
//!   response time ([`SatelliteOptions::joint_response_time`], default
//!   [`DEFAULT_RESPONSE_TIME`]).
//!
//! Every error ([`SatelliteError`]) names the file and the element; no input panics.

use super::body_desc::inertia_problem;
use super::link_shape::{collider_shape, iso, shape, shape_axes};
use super::rigid_world::weld::failure::DEFAULT_RESPONSE_TIME;
use super::{BodyDesc, BodyKind, ColliderDesc, JointDesc, JointKind, LinkShape, SatelliteError};
use super::{BodyId, JointId, RigidWorld};
use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// Per-link settings the deck layer (or a satellite's sidecar TOML) gives.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LinkOverride {
    /// Breakup material (a library name such as `al6061_t6`), replacing the URDF's.
    pub material: Option<String>,
    /// Wall thickness of a hollow link, m (`None`: solid).
    pub wall_thickness: Option<f64>,
    /// Material filling a hollow link (a tank's propellant), a library name.
    pub fill: Option<String>,
}

/// What the deck layer adds to a URDF.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SatelliteOptions {
    /// Overrides by link name.
    #[serde(default)]
    pub link_overrides: BTreeMap<String, LinkOverride>,
    /// Break thresholds (force N, torque N m) by joint name, replacing `<limit effort>`.
    #[serde(default)]
    pub joint_thresholds: BTreeMap<String, (f64, f64)>,
    /// Response time τ of every joint, s: the thresholds apply to the loads low-pass filtered
    /// over τ ([`crate::rigid::rigid_world::weld::failure`]); default
    /// [`DEFAULT_RESPONSE_TIME`]; 0 breaks on the step's force.
    #[serde(default)]
    pub joint_response_time: Option<f64>,
    /// Response times by joint name, s, replacing `joint_response_time`.
    #[serde(default)]
    pub joint_response_times: BTreeMap<String, f64>,
}

impl SatelliteOptions {
    /// The response time of joint `name`, s.
    pub fn response_time(&self, name: &str) -> f64 {
        self.joint_response_times
            .get(name)
            .copied()
            .or(self.joint_response_time)
            .unwrap_or(DEFAULT_RESPONSE_TIME)
    }
}

impl SatelliteOptions {
    /// Options from TOML text (`[link_overrides.<link>]`, `[joint_thresholds] <joint> = [F, T]`).
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self, SatelliteError> {
        toml::from_str(text).map_err(|e| SatelliteError::Options {
            file: file.into(),
            why: e.to_string(),
        })
    }
}

/// Where the satellite starts: the root link's pose and a rigid motion of the whole.
#[derive(Clone, Debug)]
pub struct Placement {
    /// Pose of the root link frame in the world.
    pub pose: Isometry3<f64>,
    /// Velocity of the satellite's centre of mass, m/s.
    pub linvel: Vector3<f64>,
    /// Angular velocity, rad/s (every link gets v = V + ω × (c − c_sat)).
    pub angvel: Vector3<f64>,
}

impl Default for Placement {
    fn default() -> Self {
        Self {
            pose: Isometry3::identity(),
            linvel: Vector3::zeros(),
            angvel: Vector3::zeros(),
        }
    }
}

/// A loaded link.
#[derive(Clone, Debug)]
pub struct LinkInfo {
    /// URDF link name.
    pub name: String,
    /// Its body.
    pub body: BodyId,
    /// Breakup material (library name).
    pub material: String,
    /// Wall thickness of a hollow link, m.
    pub wall_thickness: Option<f64>,
    /// Fill material of a hollow link.
    pub fill: Option<String>,
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass in the link frame, m.
    pub local_com: Point3<f64>,
    /// Inertia about the centre of mass in link axes, kg m².
    pub inertia: Matrix3<f64>,
    /// Shapes with their poses in the link frame.
    pub shapes: Vec<(LinkShape, Isometry3<f64>)>,
}

/// A satellite in a rigid world.
#[derive(Clone, Debug)]
pub struct Satellite {
    /// URDF robot name.
    pub name: String,
    /// Links in URDF order.
    pub links: Vec<LinkInfo>,
    /// Joints by name.
    pub joints: BTreeMap<String, JointId>,
}

impl Satellite {
    /// Total mass, kg.
    pub fn mass(&self) -> f64 {
        self.links.iter().map(|l| l.mass).sum()
    }

    /// A link by name.
    pub fn link(&self, name: &str) -> Option<&LinkInfo> {
        self.links.iter().find(|l| l.name == name)
    }
}

/// Loads the URDF file at `path` into `world`; meshes resolve relative to its folder.
pub fn load(
    path: &Path,
    options: &SatelliteOptions,
    placement: &Placement,
    assembly: u64,
    world: &mut RigidWorld,
) -> Result<Satellite, SatelliteError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| SatelliteError::Read {
        file: file.clone(),
        source,
    })?;
    let base = path.parent().unwrap_or(Path::new("."));
    load_str(&text, &file, base, options, placement, assembly, world)
}

/// Loads URDF text; `file` names it in errors and `base_dir` resolves mesh paths. Contacts
/// between the satellite's own links are filtered through `assembly` (non-zero).
pub fn load_str(
    text: &str,
    file: &str,
    base_dir: &Path,
    options: &SatelliteOptions,
    placement: &Placement,
    assembly: u64,
    world: &mut RigidWorld,
) -> Result<Satellite, SatelliteError> {
    let robot = urdf_rs::read_from_string(text).map_err(|e| SatelliteError::Parse {
        file: file.into(),
        why: match super::satellite_check::locate_parse_error(text)
            .or_else(|| super::xml_check::locate_xml_error(text))
            .or_else(|| super::xml_check::locate_urdf_structure_error(text))
        {
            Some(at) => format!("{at}: {e}"),
            None => e.to_string(),
        },
    })?;
    super::satellite_check::check_robot(&robot, file)?;
    let f = || file.to_string();
    check_options(&robot, options, file)?;
    let parents = tree(&robot, file)?;
    // World pose of every link frame, root first.
    let mut poses: BTreeMap<&str, Isometry3<f64>> = BTreeMap::new();
    let mut pending: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
    while !pending.is_empty() {
        let before = pending.len();
        pending.retain(|name| match parents.get(name) {
            None => {
                poses.insert(name, placement.pose);
                false
            }
            Some(&(parent, j)) => match poses.get(parent) {
                Some(&p) => {
                    poses.insert(name, p * iso(&robot.joints[j].origin));
                    false
                }
                None => true,
            },
        });
        if pending.len() == before {
            return Err(SatelliteError::Tree {
                file: f(),
                why: format!("links {pending:?} are in a joint cycle"),
            });
        }
    }
    let mut links = Vec::new();
    for link in &robot.links {
        links.push(link_info(link, options, file, base_dir)?);
    }
    // Rigid motion about the satellite's centre of mass.
    let total: f64 = links.iter().map(|l| l.mass).sum();
    let com_world = |l: &LinkInfo| poses[l.name.as_str()] * l.local_com;
    let c_sat = links
        .iter()
        .fold(Vector3::zeros(), |a, l| a + com_world(l).coords * l.mass)
        / total;
    let world_err = |source| SatelliteError::World { file: f(), source };
    for l in &mut links {
        let r = com_world(l).coords - c_sat;
        let pose = poses[l.name.as_str()];
        let colliders = l
            .shapes
            .iter()
            .map(|(s, p)| {
                let shell = l.wall_thickness.filter(|_| l.fill.is_none());
                ColliderDesc::new(collider_shape(s, shell), *p * shape_axes(s))
            })
            .collect();
        l.body = world
            .add_body(BodyDesc {
                name: l.name.clone(),
                kind: BodyKind::Dynamic,
                pose,
                linvel: placement.linvel + placement.angvel.cross(&r),
                angvel: placement.angvel,
                mass: l.mass,
                local_com: l.local_com,
                inertia: l.inertia,
                colliders,
                assembly,
            })
            .map_err(world_err)?;
    }
    let body = |name: &str| links.iter().find(|l| l.name == name).map(|l| l.body);
    let mut joints = BTreeMap::new();
    for j in &robot.joints {
        let jerr = |why: String| SatelliteError::Joint {
            file: f(),
            joint: j.name.clone(),
            why,
        };
        let origin = iso(&j.origin);
        let (kind, frame1, frame2) = match j.joint_type {
            urdf_rs::JointType::Fixed => (JointKind::Fixed, origin, Isometry3::identity()),
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                let a = Vector3::from(j.axis.xyz.0);
                let axis = nalgebra::Unit::try_new(a, 1e-12)
                    .ok_or_else(|| jerr(format!("axis {a:?} has zero length")))?;
                let to_axis = UnitQuaternion::rotation_between_axis(&Vector3::x_axis(), &axis)
                    .unwrap_or_else(|| {
                        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
                    });
                let limits = (j.joint_type == urdf_rs::JointType::Revolute)
                    .then_some([j.limit.lower, j.limit.upper]);
                if let Some([lo, hi]) = limits {
                    if !(lo <= hi) {
                        return Err(jerr(format!("limit lower {lo} > upper {hi}")));
                    }
                }
                let rot = Isometry3::from_parts(Translation3::identity(), to_axis);
                (JointKind::Revolute { limits }, origin * rot, rot)
            }
            ref other => return Err(jerr(format!("joint type {other:?} is not supported"))),
        };
        let (max_force, max_torque) = match options.joint_thresholds.get(&j.name) {
            Some(&(fm, tm)) => (Some(fm), Some(tm)),
            None if j.limit.effort > 0.0 => (Some(j.limit.effort), None),
            None if j.limit.effort == 0.0 => (None, None),
            None => return Err(jerr(format!("negative effort {} N", j.limit.effort))),
        };
        let (b1, b2) = (body(&j.parent.link), body(&j.child.link));
        let (Some(body1), Some(body2)) = (b1, b2) else {
            return Err(jerr("a link vanished after the tree check".into()));
        };
        let id = world
            .add_joint(JointDesc {
                name: j.name.clone(),
                body1,
                body2,
                frame1,
                frame2,
                kind,
                max_force,
                max_torque,
            })
            .map_err(world_err)?;
        world
            .set_joint_response_time(id, options.response_time(&j.name))
            .map_err(world_err)?;
        joints.insert(j.name.clone(), id);
    }
    Ok(Satellite {
        name: robot.name,
        links,
        joints,
    })
}

/// Parent link and joint index of every child; checks names, one parent each, one root.
fn tree<'a>(
    robot: &'a urdf_rs::Robot,
    file: &str,
) -> Result<BTreeMap<&'a str, (&'a str, usize)>, SatelliteError> {
    let mut names = std::collections::BTreeSet::new();
    for l in &robot.links {
        if !names.insert(l.name.as_str()) {
            return Err(SatelliteError::Tree {
                file: file.into(),
                why: format!("two links named `{}`", l.name),
            });
        }
    }
    if names.is_empty() {
        return Err(SatelliteError::Tree {
            file: file.into(),
            why: "no <link>".into(),
        });
    }
    let mut parents = BTreeMap::new();
    for (k, j) in robot.joints.iter().enumerate() {
        for (role, link) in [("parent", &j.parent.link), ("child", &j.child.link)] {
            if !names.contains(link.as_str()) {
                return Err(SatelliteError::UnknownLink {
                    file: file.into(),
                    joint: j.name.clone(),
                    role,
                    link: link.clone(),
                });
            }
        }
        if parents
            .insert(j.child.link.as_str(), (j.parent.link.as_str(), k))
            .is_some()
        {
            return Err(SatelliteError::Tree {
                file: file.into(),
                why: format!(
                    "link `{}` is the child of two joints (the second is `{}`)",
                    j.child.link, j.name
                ),
            });
        }
    }
    let roots: Vec<&str> = names
        .iter()
        .copied()
        .filter(|n| !parents.contains_key(n))
        .collect();
    if roots.len() != 1 {
        return Err(SatelliteError::Tree {
            file: file.into(),
            why: format!("expected one root link, found {roots:?}"),
        });
    }
    Ok(parents)
}

fn check_options(
    robot: &urdf_rs::Robot,
    options: &SatelliteOptions,
    file: &str,
) -> Result<(), SatelliteError> {
    let err = |why: String| SatelliteError::Options {
        file: file.into(),
        why,
    };
    let all = String::new();
    for (name, o) in &options.link_overrides {
        if !robot.links.iter().any(|l| &l.name == name) {
            return Err(err(format!("link_overrides names unknown link `{name}`")));
        }
        if let Some(t) = o.wall_thickness {
            if !(t > 0.0 && t <= super::satellite_check::MAX_LENGTH_M) {
                return Err(err(format!(
                    "link `{name}`: wall_thickness {t} m is not a positive length of at most {:e} m",
                    super::satellite_check::MAX_LENGTH_M
                )));
            }
        }
        if o.fill.is_some() && o.wall_thickness.is_none() {
            return Err(err(format!("link `{name}`: a fill needs a wall_thickness")));
        }
    }
    for (name, &(fm, tm)) in &options.joint_thresholds {
        if !robot.joints.iter().any(|j| &j.name == name) {
            return Err(err(format!(
                "joint_thresholds names unknown joint `{name}`"
            )));
        }
        let max = super::satellite_check::MAX_EFFORT;
        if !(fm > 0.0 && fm <= max && tm > 0.0 && tm <= max) {
            return Err(err(format!(
                "joint `{name}`: thresholds ({fm} N, {tm} N m) must be positive and at most {max:e}"
            )));
        }
    }
    let times = options.joint_response_times.iter();
    for (name, &tau) in times.chain(options.joint_response_time.as_ref().map(|t| (&all, t))) {
        if name != &all && !robot.joints.iter().any(|j| &j.name == name) {
            return Err(err(format!(
                "joint_response_times names unknown joint `{name}`"
            )));
        }
        if !(tau >= 0.0 && tau.is_finite()) {
            let key = if name == &all {
                "joint_response_time".to_string()
            } else {
                format!("joint_response_times.{name}")
            };
            return Err(err(format!("{key} = {tau}: expected a time >= 0 in s")));
        }
    }
    Ok(())
}

fn link_info(
    link: &urdf_rs::Link,
    options: &SatelliteOptions,
    file: &str,
    base_dir: &Path,
) -> Result<LinkInfo, SatelliteError> {
    let geo = |why: String| SatelliteError::Geometry {
        file: file.into(),
        link: link.name.clone(),
        why,
    };
    let mut shapes = Vec::new();
    let elements: Vec<(&urdf_rs::Geometry, &urdf_rs::Pose)> = if link.collision.is_empty() {
        link.visual
            .iter()
            .map(|v| (&v.geometry, &v.origin))
            .collect()
    } else {
        link.collision
            .iter()
            .map(|c| (&c.geometry, &c.origin))
            .collect()
    };
    for (g, origin) in elements {
        shapes.push((shape(g, link, file, base_dir)?, iso(origin)));
    }
    if shapes.is_empty() {
        return Err(geo("no <collision> or <visual> geometry".into()));
    }
    let ovr = options.link_overrides.get(&link.name);
    let material = ovr
        .and_then(|o| o.material.clone())
        .or_else(|| {
            link.visual
                .iter()
                .find_map(|v| v.material.as_ref().map(|m| m.name.clone()))
                .filter(|n| !n.is_empty())
        })
        .ok_or_else(|| SatelliteError::NoMaterial {
            file: file.into(),
            link: link.name.clone(),
        })?;
    let inertial = &link.inertial;
    let ierr = |why: String| SatelliteError::Inertia {
        file: file.into(),
        link: link.name.clone(),
        why,
    };
    let mass = inertial.mass.value;
    if !(mass > 0.0) || !mass.is_finite() {
        return Err(ierr(format!("mass {mass} kg is not positive")));
    }
    let i = &inertial.inertia;
    let local = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    if let Some(why) = inertia_problem(&local) {
        return Err(ierr(why));
    }
    let frame = iso(&inertial.origin);
    let r = frame.rotation.to_rotation_matrix();
    let inertia = r.matrix() * local * r.matrix().transpose();
    Ok(LinkInfo {
        name: link.name.clone(),
        body: BodyId(usize::MAX),
        material,
        wall_thickness: ovr.and_then(|o| o.wall_thickness),
        fill: ovr.and_then(|o| o.fill.clone()),
        mass,
        local_com: Point3::from(frame.translation.vector),
        inertia,
        shapes,
    })
}

/// The paper's Figure 1 generic satellite (`satellites/generic_satellite.urdf`), embedded.
pub const GENERIC_URDF: &str = include_str!("../../satellites/generic_satellite.urdf");
/// Its options (`satellites/generic_satellite.toml`): wall thicknesses, tank fill, thresholds.
pub const GENERIC_OPTIONS: &str = include_str!("../../satellites/generic_satellite.toml");

/// Loads the embedded generic satellite into `world` (it has no meshes, so no folder is read).
pub fn load_generic(
    placement: &Placement,
    assembly: u64,
    world: &mut RigidWorld,
) -> Result<Satellite, SatelliteError> {
    let options =
        SatelliteOptions::from_toml_str(GENERIC_OPTIONS, "satellites/generic_satellite.toml")?;
    load_str(
        GENERIC_URDF,
        "satellites/generic_satellite.urdf",
        Path::new("satellites"),
        &options,
        placement,
        assembly,
        world,
    )
}
