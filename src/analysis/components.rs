//! The struck satellite in the debris report: the target of the event and the intact
//! components still carried by its rigid world, as catalogue records beside the particle
//! fragments.
//!
//! **Target.** A deck with a `[satellite]` is an impact on the satellite: the target is the
//! whole assembly (its URDF mass, rigid or not, and the placement's velocity), the projectile
//! the deck body of largest kinetic energy in the satellite's frame. The satellite is dormant
//! at t = 0 (no particle), so a report that looked only at particles took the projectile for
//! the target.
//!
//! **Components.** In a snapshot, the `rigid/…` datasets hold every rigid body's state. The
//! satellite's links that are still rigid (`rigid/active` = 1) and joined by joints that have
//! not broken (`summary.json`'s `rigid.joint_breaks`; a link woken whole is retired and its
//! joints with it) form the intact components: one record each, with the mass of its links
//! less the patch particles woken from them (those are SPH matter in the particle catalogue;
//! `rigid.wakes`), the mass-weighted centre and velocity of its links, and Lc from the
//! principal-axis extents of the corners of its links' collider boxes. Frozen fragments are
//! bodies too, but their particles are in the snapshot (`frozen_body`) and they are
//! catalogued with the particles.

use super::catalogue::{FragmentKind, FragmentRecord};
use super::AnalysisError;
use crate::deck::Scene;
use crate::io::snapshot::{FieldData, Frame};
use nalgebra::{Matrix3, Point3, Quaternion, UnitQuaternion, Vector3};
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The satellite of a deck as the report sees it.
#[derive(Clone, Debug)]
pub struct SatelliteTarget {
    /// URDF robot name.
    pub name: String,
    /// Total mass, kg.
    pub mass_kg: f64,
    /// Velocity of its centre of mass at t = 0, m/s.
    pub velocity: Vector3<f64>,
    /// Links: name → (mass kg, breakup material).
    pub links: BTreeMap<String, (f64, String)>,
    /// Joints: (parent link, child link, joint name).
    pub joints: Vec<(String, String, String)>,
}

/// What `summary.json` says of the satellite's rigid world.
#[derive(Clone, Debug, Default)]
pub struct RigidRecord {
    /// Joints broken, by name.
    pub joint_breaks: BTreeSet<String>,
    /// Mass woken into patch particles per link (links woken whole excluded), kg.
    pub patch_mass_kg: BTreeMap<String, f64>,
}

/// The satellite of `scene`, loaded from its URDF (None without a `[satellite]`).
pub fn satellite_target(scene: &Scene) -> Result<Option<SatelliteTarget>, AnalysisError> {
    let Some(s) = &scene.satellite else {
        return Ok(None);
    };
    let inconsistent = |reason: String| AnalysisError::Inconsistent {
        file: s.urdf.clone(),
        reason,
    };
    let mut world = crate::rigid::RigidWorld::new(Default::default());
    let sat = crate::rigid::satellite::load(&s.urdf, &s.options, &s.placement, 1, &mut world)
        .map_err(|e| inconsistent(e.to_string()))?;
    let robot = urdf_rs::read_file(&s.urdf).map_err(|e| inconsistent(e.to_string()))?;
    Ok(Some(SatelliteTarget {
        name: sat.name.clone(),
        mass_kg: sat.mass(),
        velocity: s.placement.linvel,
        links: sat
            .links
            .iter()
            .map(|l| (l.name.clone(), (l.mass, l.material.clone())))
            .collect(),
        joints: robot
            .joints
            .iter()
            .map(|j| (j.parent.link.clone(), j.child.link.clone(), j.name.clone()))
            .collect(),
    }))
}

/// The rigid record of the run in `dir` (`summary.json`'s `rigid`; empty when absent).
pub fn rigid_record(dir: &Path) -> RigidRecord {
    let mut out = RigidRecord::default();
    let Ok(text) = std::fs::read(dir.join("summary.json")) else {
        return out;
    };
    let Ok(json) = serde_json::from_slice::<serde_json::Value>(&text) else {
        return out;
    };
    let rigid = &json["rigid"];
    if let Some(list) = rigid["joint_breaks"].as_array() {
        out.joint_breaks = list
            .iter()
            .filter_map(|j| j.as_str().map(String::from))
            .collect();
    }
    for w in rigid["wakes"].as_array().into_iter().flatten() {
        if w["whole"].as_bool() == Some(false) {
            if let (Some(link), Some(m)) = (w["link"].as_str(), w["mass"].as_f64()) {
                *out.patch_mass_kg.entry(link.to_string()).or_default() += m;
            }
        }
    }
    out
}

/// One rigid body row of a frame.
struct BodyRow {
    active: bool,
    mass: f64,
    com: Vector3<f64>,
    velocity: Vector3<f64>,
    /// World corners of its collider box.
    corners: Vec<Vector3<f64>>,
}

/// The satellite's link bodies in `frame`, by name.
fn body_rows(frame: &Frame, file: &Path) -> Result<BTreeMap<String, BodyRow>, AnalysisError> {
    let missing = |what: &str| AnalysisError::Missing {
        file: file.to_path_buf(),
        what: format!("dataset `rigid/{what}` at t = {}", frame.time),
    };
    let Some(FieldData::Str(names)) = frame.field("rigid/name") else {
        return Err(missing("name"));
    };
    let n = names.len();
    let reals = |what: &str, w: usize| match frame.field(&format!("rigid/{what}")) {
        Some(FieldData::F64 { data, .. }) if data.len() == n * w => Ok(data.as_slice()),
        _ => Err(missing(what)),
    };
    let active = match frame.field("rigid/active") {
        Some(FieldData::U32(a)) if a.len() == n => a,
        _ => return Err(missing("active")),
    };
    let (pos, ori, vel) = (
        reals("position", 3)?,
        reals("orientation", 4)?,
        reals("linear_velocity", 3)?,
    );
    let (mass, com) = (reals("mass", 1)?, reals("center_of_mass", 3)?);
    let (bc, be) = (reals("box_center", 3)?, reals("box_half_extents", 3)?);
    let v3 = |d: &[f64], i: usize| Vector3::new(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
    let mut out = BTreeMap::new();
    for (i, name) in names.iter().enumerate() {
        let q = &ori[4 * i..4 * i + 4];
        let rot = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
        let (c, h) = (v3(bc, i), v3(be, i));
        let corners = (0..8)
            .map(|k| {
                let s = Vector3::new(
                    if k & 1 == 0 { -1.0 } else { 1.0 },
                    if k & 2 == 0 { -1.0 } else { 1.0 },
                    if k & 4 == 0 { -1.0 } else { 1.0 },
                );
                v3(pos, i) + rot * (c + h.component_mul(&s))
            })
            .collect();
        out.insert(
            name.clone(),
            BodyRow {
                active: active[i] != 0,
                mass: mass[i],
                com: v3(com, i),
                velocity: v3(vel, i),
                corners,
            },
        );
    }
    Ok(out)
}

/// Principal-axis extents of points, largest first.
fn extents(points: &[Vector3<f64>]) -> [f64; 3] {
    let n = points.len().max(1) as f64;
    let c = points.iter().sum::<Vector3<f64>>() / n;
    let cov = points
        .iter()
        .fold(Matrix3::zeros(), |a, p| a + (p - c) * (p - c).transpose());
    let axes = nalgebra::SymmetricEigen::new(cov).eigenvectors;
    let mut e: Vec<f64> = (0..3)
        .map(|k| {
            let ax = axes.column(k).into_owned();
            let (lo, hi) = points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                    let s = (p - c).dot(&ax);
                    (lo.min(s), hi.max(s))
                });
            (hi - lo).max(0.0)
        })
        .collect();
    e.sort_by(|a, b| b.total_cmp(a));
    [e[0], e[1], e[2]]
}

/// The intact components of the satellite in `frame`, as records numbered from `first_id`,
/// with Δv relative to `frame_velocity`.
pub fn components(
    target: &SatelliteTarget,
    record: &RigidRecord,
    frame: &Frame,
    file: &Path,
    frame_velocity: Vector3<f64>,
    first_id: u32,
) -> Result<Vec<FragmentRecord>, AnalysisError> {
    let rows = body_rows(frame, file)?;
    let live: Vec<&String> = target
        .links
        .keys()
        .filter(|l| rows.get(*l).is_some_and(|r| r.active))
        .collect();
    // Union–find over the live links through the joints that hold.
    let index: BTreeMap<&String, usize> = live.iter().enumerate().map(|(k, l)| (*l, k)).collect();
    let mut parent: Vec<usize> = (0..live.len()).collect();
    fn root(p: &mut [usize], mut k: usize) -> usize {
        while p[k] != k {
            p[k] = p[p[k]];
            k = p[k];
        }
        k
    }
    for (a, b, name) in &target.joints {
        if record.joint_breaks.contains(name) {
            continue;
        }
        if let (Some(&i), Some(&j)) = (index.get(a), index.get(b)) {
            let (ri, rj) = (root(&mut parent, i), root(&mut parent, j));
            parent[ri.max(rj)] = ri.min(rj);
        }
    }
    let mut groups: BTreeMap<usize, Vec<&String>> = BTreeMap::new();
    for (k, l) in live.iter().enumerate() {
        groups.entry(root(&mut parent, k)).or_default().push(l);
    }
    let mut out = Vec::new();
    for links in groups.values() {
        let (mut m, mut mc, mut mv) = (0.0, Vector3::zeros(), Vector3::zeros());
        let mut composition_kg = BTreeMap::new();
        let mut corners = Vec::new();
        for l in links {
            let row = &rows[*l];
            let patch = record.patch_mass_kg.get(*l).copied().unwrap_or(0.0);
            let ml = (row.mass - patch).max(0.0);
            m += ml;
            mc += row.com * ml;
            mv += row.velocity * ml;
            *composition_kg
                .entry(target.links[*l].1.clone())
                .or_insert(0.0) += ml;
            corners.extend(row.corners.iter().copied());
        }
        if !(m > 0.0) {
            continue;
        }
        let (c, v) = (mc / m, mv / m);
        let ext = extents(&corners);
        let lc = ext.iter().sum::<f64>() / 3.0;
        let dv = v - frame_velocity;
        let speed = dv.norm();
        let area = super::sbm::area(lc);
        out.push(FragmentRecord {
            id: first_id + out.len() as u32,
            particles: 0,
            mass_kg: m,
            composition_kg,
            centre_of_mass_m: Point3::from(c).coords.iter().copied().collect(),
            velocity_m_s: v.iter().copied().collect(),
            dv_m_s: speed,
            azimuth_deg: dv.y.atan2(dv.x).to_degrees(),
            elevation_deg: if speed > 0.0 {
                (dv.z / speed).asin().to_degrees()
            } else {
                0.0
            },
            extents_m: ext,
            lc_m: lc,
            area_m2: area,
            area_to_mass_m2_per_kg: area / m,
            max_damage: None,
            mean_internal_energy_j_per_kg: 0.0,
            below_resolution: false,
            rigid_body: None,
            kind: FragmentKind::Component,
            origin: links
                .iter()
                .map(|l| l.as_str())
                .collect::<Vec<_>>()
                .join("+"),
            origin_kg: BTreeMap::new(),
        });
    }
    Ok(out)
}
