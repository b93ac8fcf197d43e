//! The fragment catalogue: one record per fragment of [`crate::coupling::fragments`], with the
//! quantities the NASA Standard Breakup Model speaks of ([`super::sbm`]).
//!
//! - mass, composition (mass per material), centre of mass and velocity (mass-weighted);
//! - Δv: the velocity relative to the target's initial centre-of-mass frame, its speed and
//!   direction (azimuth from +x in the x–y plane, elevation above it);
//! - characteristic length Lc = (X + Y + Z)/3 (Johnson et al. 2001 §2.1: the mean of three
//!   orthogonal extents). The axes are the principal axes of the fragment's particle cloud (the
//!   eigenvectors of Σ m (x − c)(x − c)ᵀ, which are those of its inertia tensor); each extent is
//!   max − min of the particles' projections plus one particle spacing (a particle fills a cell
//!   of that side). In 2D the third extent, and in 1D the second and third, is the extrusion
//!   thickness;
//! - area Ac(Lc) of the SBM ([`super::sbm::area`], the `area_small`/`area_large` fits of
//!   Johnson et al. 2001, as in esa/NASA-breakup-model-cpp) and A/m;
//! - largest damage (where the run has a damage field), mass-weighted mean specific internal
//!   energy, and a `below_resolution` flag for fragments of fewer than `min_particles`
//!   particles (default [`DEFAULT_MIN_PARTICLES`] = 5: a fragment of fewer particles has no
//!   resolved shape, its Lc is within a spacing or two of the lattice's and its velocity is that
//!   of a handful of SPH particles).
//!
//! Masses in 1D and 2D runs are per unit area and per unit length; the catalogue multiplies them
//! by extrusion^(3 − D) so every mass is in kg.

use super::AnalysisError;
use crate::io::snapshot::{FieldData, Frame};
use crate::sph::Vector;
use nalgebra::{DMatrix, SMatrix};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// Default smallest particle count of a resolved fragment (see the module doc).
pub const DEFAULT_MIN_PARTICLES: usize = 5;

/// The particle fields of one snapshot that the catalogue needs, in the snapshot's order.
#[derive(Clone, Debug, Default)]
pub struct ParticleCloud<const D: usize> {
    /// Particle ids.
    pub id: Vec<u64>,
    /// Material indices.
    pub material: Vec<u32>,
    /// Positions, m.
    pub x: Vec<Vector<D>>,
    /// Velocities, m/s.
    pub v: Vec<Vector<D>>,
    /// Masses, kg (per unit length in 2D, per unit area in 1D).
    pub m: Vec<f64>,
    /// Densities, kg/m^D.
    pub rho: Vec<f64>,
    /// Specific internal energies, J/kg.
    pub e: Vec<f64>,
    /// Damage (0 intact … 1 failed), when the snapshot has it.
    pub damage: Option<Vec<f64>>,
    /// The rigid body each particle is frozen in plus one (0: SPH), when the run had a
    /// `[handover]` (snapshot dataset `frozen_body`).
    pub frozen_body: Option<Vec<u32>>,
    /// Boundary particles (1: fixed to a rigid body, whose matter they stand for), when the
    /// snapshot has the `fixed` dataset.
    pub fixed: Option<Vec<u32>>,
}

impl<const D: usize> ParticleCloud<D> {
    /// Reads the cloud from a snapshot frame; `file` names the snapshot in errors.
    pub fn from_frame(frame: &Frame, file: &Path) -> Result<Self, AnalysisError> {
        let missing = |what: &str| AnalysisError::Missing {
            file: file.to_path_buf(),
            what: format!(
                "dataset `{what}` of the expected type and shape at t = {}",
                frame.time
            ),
        };
        let n = match frame.field("id") {
            Some(FieldData::U64(v)) => v.len(),
            _ => return Err(missing("id")),
        };
        let reals = |name: &str, width: usize| match frame.field(name) {
            Some(FieldData::F64 { data, .. }) if data.len() == n * width => Ok(data.clone()),
            _ => Err(missing(name)),
        };
        let vectors = |name: &str| -> Result<Vec<Vector<D>>, AnalysisError> {
            let data = reals(name, D)?;
            Ok(data
                .chunks_exact(D)
                .map(Vector::<D>::from_column_slice)
                .collect())
        };
        let id = match frame.field("id") {
            Some(FieldData::U64(v)) => v.clone(),
            _ => return Err(missing("id")),
        };
        let material = match frame.field("material") {
            Some(FieldData::U32(v)) if v.len() == n => v.clone(),
            _ => return Err(missing("material")),
        };
        Ok(ParticleCloud {
            id,
            material,
            x: vectors("position")?,
            v: vectors("velocity")?,
            m: reals("mass", 1)?,
            rho: reals("density", 1)?,
            e: reals("internal_energy", 1)?,
            damage: reals("damage", 1).ok(),
            frozen_body: match frame.field("frozen_body") {
                Some(FieldData::U32(v)) if v.len() == n => Some(v.clone()),
                _ => None,
            },
            fixed: match frame.field("fixed") {
                Some(FieldData::U32(v)) if v.len() == n => Some(v.clone()),
                _ => None,
            },
        })
    }

    /// The cloud without its boundary particles (their mass is their rigid body's).
    pub fn without_fixed(self) -> Self {
        let Some(fixed) = &self.fixed else {
            return self;
        };
        let keep: Vec<usize> = (0..self.len()).filter(|&i| fixed[i] == 0).collect();
        let pick = |v: &[f64]| keep.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        ParticleCloud {
            id: keep.iter().map(|&i| self.id[i]).collect(),
            material: keep.iter().map(|&i| self.material[i]).collect(),
            x: keep.iter().map(|&i| self.x[i]).collect(),
            v: keep.iter().map(|&i| self.v[i]).collect(),
            m: pick(&self.m),
            rho: pick(&self.rho),
            e: pick(&self.e),
            damage: self.damage.as_deref().map(pick),
            frozen_body: (self.frozen_body.as_ref())
                .map(|fb| keep.iter().map(|&i| fb[i]).collect()),
            fixed: None,
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.id.len()
    }

    /// True when there is no particle.
    pub fn is_empty(&self) -> bool {
        self.id.is_empty()
    }

    /// Local spacing (m/ρ)^(1/D) of particle `i`, m (0 when not a positive finite number).
    pub fn spacing(&self, i: usize) -> f64 {
        let s = (self.m[i] / self.rho[i]).powf(1.0 / D as f64);
        if s.is_finite() && s > 0.0 {
            s
        } else {
            0.0
        }
    }
}

/// How to build the catalogue.
#[derive(Clone, Debug, Serialize)]
pub struct CatalogueSettings {
    /// Out-of-plane thickness of a 1D or 2D run, m (masses × extrusion^(3 − D)); unused in 3D.
    pub extrusion_m: f64,
    /// Smallest particle count of a resolved fragment; default 5.
    pub min_particles: usize,
    /// The target's initial centre-of-mass velocity (the Δv frame), m/s, D components.
    pub frame_velocity_m_s: Vec<f64>,
    /// Deck names of the materials, by index.
    pub material_names: Vec<String>,
}

/// What a catalogue record is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FragmentKind {
    /// SPH particles (some may be frozen, not all in one body).
    Sph,
    /// Particles all frozen in one rigid body (a handed-over fragment).
    Frozen,
    /// An intact satellite component still rigid (links on unbroken joints,
    /// [`super::components`]): no particles.
    Component,
}

/// One fragment.
#[derive(Clone, Debug, Serialize)]
pub struct FragmentRecord {
    /// Fragment id (0 = heaviest).
    pub id: u32,
    /// Particle count.
    pub particles: usize,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Mass per material name, kg.
    pub composition_kg: BTreeMap<String, f64>,
    /// Centre of mass, m (D components).
    pub centre_of_mass_m: Vec<f64>,
    /// Centre-of-mass velocity in the lab frame, m/s (D components).
    pub velocity_m_s: Vec<f64>,
    /// Speed relative to the target's initial centre-of-mass frame |Δv|, m/s.
    pub dv_m_s: f64,
    /// Direction of Δv from +x in the x–y plane, degrees in (−180, 180].
    pub azimuth_deg: f64,
    /// Elevation of Δv above the x–y plane, degrees (0 in 1D and 2D).
    pub elevation_deg: f64,
    /// The three orthogonal extents along the principal axes (+ one spacing), m, largest first
    /// among the D in-plane ones, then the extrusion.
    pub extents_m: [f64; 3],
    /// Characteristic length Lc (mean of the extents), m.
    pub lc_m: f64,
    /// SBM average cross-section Ac(Lc), m².
    pub area_m2: f64,
    /// A/m, m²/kg.
    pub area_to_mass_m2_per_kg: f64,
    /// Largest damage of its particles, where the run has damage.
    pub max_damage: Option<f64>,
    /// Mass-weighted mean specific internal energy, J/kg.
    pub mean_internal_energy_j_per_kg: f64,
    /// Fewer than `min_particles` particles: its shape and size are not resolved.
    pub below_resolution: bool,
    /// The rigid body the whole fragment is frozen in (its state is the body's: velocity of
    /// the centre of mass, the body's velocity field), or `None` for SPH matter.
    pub rigid_body: Option<u32>,
    /// SPH, frozen or intact component.
    pub kind: FragmentKind,
    /// Where most of its mass comes from: a deck body, `satellite` (matter woken from the
    /// satellite's links) or, for a component, its links joined by `+` (empty: not assigned).
    pub origin: String,
    /// Its mass by origin, kg (empty for a component: all of it is `origin`).
    pub origin_kg: BTreeMap<String, f64>,
}

/// Particle indices of each fragment (counting sort of the labels; index order within each).
pub fn members(label: &[u32], count: usize) -> Vec<Vec<usize>> {
    let mut out = vec![Vec::new(); count];
    for (i, &l) in label.iter().enumerate() {
        if let Some(list) = out.get_mut(l as usize) {
            list.push(i);
        }
    }
    out
}

/// The principal-axis extents (+ one spacing) of a particle cloud, largest first.
fn extents<const D: usize>(x: &[Vector<D>], m: &[f64], c: &Vector<D>, spacing: f64) -> Vec<f64> {
    let mut cov = SMatrix::<f64, D, D>::zeros();
    for (xi, &mi) in x.iter().zip(m) {
        let d = xi - c;
        cov += d * d.transpose() * mi;
    }
    // A dynamic matrix: nalgebra's fixed-size eigen-solver needs bounds a const generic D lacks.
    let axes = if cov.iter().all(|v| v.is_finite()) {
        DMatrix::from_column_slice(D, D, cov.as_slice())
            .symmetric_eigen()
            .eigenvectors
    } else {
        DMatrix::identity(D, D)
    };
    let mut out: Vec<f64> = (0..D)
        .map(|k| {
            let e = Vector::<D>::from_iterator(axes.column(k).iter().copied());
            let (lo, hi) = x
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), xi| {
                    let s = (xi - c).dot(&e);
                    (lo.min(s), hi.max(s))
                });
            (hi - lo).max(0.0) + spacing
        })
        .collect();
    out.sort_by(|a, b| b.total_cmp(a));
    out
}

/// The catalogue of the fragments `label` (`count` of them) of `cloud`, by fragment id.
pub fn catalogue<const D: usize>(
    cloud: &ParticleCloud<D>,
    label: &[u32],
    count: usize,
    s: &CatalogueSettings,
) -> Vec<FragmentRecord> {
    let scale = s.extrusion_m.powi(3 - D as i32);
    let mut frame_v = Vector::<D>::zeros();
    for (k, v) in s.frame_velocity_m_s.iter().take(D).enumerate() {
        frame_v[k] = *v;
    }
    let groups = members(label, count);
    groups
        .par_iter()
        .enumerate()
        .map(|(id, idx)| {
            let m: Vec<f64> = idx.iter().map(|&i| cloud.m[i]).collect();
            let x: Vec<Vector<D>> = idx.iter().map(|&i| cloud.x[i]).collect();
            let mass: f64 = m.iter().sum();
            let w = |f: &dyn Fn(usize) -> f64| -> f64 {
                idx.iter().map(|&i| cloud.m[i] * f(i)).sum::<f64>() / mass
            };
            let c = idx
                .iter()
                .fold(Vector::<D>::zeros(), |a, &i| a + cloud.x[i] * cloud.m[i])
                / mass;
            let v = idx
                .iter()
                .fold(Vector::<D>::zeros(), |a, &i| a + cloud.v[i] * cloud.m[i])
                / mass;
            let spacing = w(&|i| cloud.spacing(i));
            let mut ext = extents(&x, &m, &c, spacing);
            ext.resize(3, s.extrusion_m);
            let extents_m = [ext[0], ext[1], ext[2]];
            let lc = (ext[0] + ext[1] + ext[2]) / 3.0;
            let dv = v - frame_v;
            let speed = dv.norm();
            let azimuth = if D >= 2 {
                dv[1].atan2(dv[0])
            } else {
                0f64.atan2(dv[0])
            };
            let elevation = if D == 3 && speed > 0.0 {
                (dv[D - 1] / speed).asin()
            } else {
                0.0
            };
            let mut composition_kg = BTreeMap::new();
            for &i in idx {
                let k = cloud.material[i] as usize;
                let name = s
                    .material_names
                    .get(k)
                    .cloned()
                    .unwrap_or(format!("material{k}"));
                *composition_kg.entry(name).or_insert(0.0) += cloud.m[i] * scale;
            }
            let area = super::sbm::area(lc);
            let max_damage = cloud
                .damage
                .as_ref()
                .map(|d| idx.iter().map(|&i| d[i]).fold(f64::NEG_INFINITY, f64::max));
            let rigid_body = cloud.frozen_body.as_ref().and_then(|fb| {
                let b = fb[idx[0]];
                (b > 0 && idx.iter().all(|&i| fb[i] == b)).then_some(b - 1)
            });
            FragmentRecord {
                id: id as u32,
                particles: idx.len(),
                mass_kg: mass * scale,
                composition_kg,
                centre_of_mass_m: c.iter().copied().collect(),
                velocity_m_s: v.iter().copied().collect(),
                dv_m_s: speed,
                azimuth_deg: azimuth.to_degrees(),
                elevation_deg: elevation.to_degrees(),
                extents_m,
                lc_m: lc,
                area_m2: area,
                area_to_mass_m2_per_kg: area / (mass * scale),
                max_damage,
                mean_internal_energy_j_per_kg: w(&|i| cloud.e[i]),
                below_resolution: idx.len() < s.min_particles,
                rigid_body,
                kind: if rigid_body.is_some() {
                    FragmentKind::Frozen
                } else {
                    FragmentKind::Sph
                },
                origin: String::new(),
                origin_kg: BTreeMap::new(),
            }
        })
        .collect()
}

/// The header of `debris.csv`.
pub const CSV_HEADER: &str = "id,particles,mass_kg,lc_m,area_m2,am_m2_per_kg,dv_m_s,azimuth_deg,elevation_deg,cx_m,cy_m,cz_m,vx_m_s,vy_m_s,vz_m_s,max_damage,mean_internal_energy_j_per_kg,below_resolution,composition,rigid_body,kind,origin";

/// `debris.csv`: one row per fragment (missing components and damage left empty; composition
/// as `name=kg` pairs separated by `;`; `rigid_body` empty for SPH matter; `kind` sph, frozen or
/// component; `origin` the dominant origin).
pub fn to_csv(fragments: &[FragmentRecord]) -> String {
    let mut out = String::from(CSV_HEADER);
    out.push('\n');
    let comp = |v: &[f64], k: usize| v.get(k).map(|x| format!("{x:e}")).unwrap_or_default();
    for f in fragments {
        let composition: Vec<String> = f
            .composition_kg
            .iter()
            .map(|(k, v)| format!("{k}={v:e}"))
            .collect();
        out.push_str(&format!(
            "{},{},{:e},{:e},{:e},{:e},{:e},{:.3},{:.3},{},{},{},{},{},{},{},{:e},{},{},{},{},{}\n",
            f.id,
            f.particles,
            f.mass_kg,
            f.lc_m,
            f.area_m2,
            f.area_to_mass_m2_per_kg,
            f.dv_m_s,
            f.azimuth_deg,
            f.elevation_deg,
            comp(&f.centre_of_mass_m, 0),
            comp(&f.centre_of_mass_m, 1),
            comp(&f.centre_of_mass_m, 2),
            comp(&f.velocity_m_s, 0),
            comp(&f.velocity_m_s, 1),
            comp(&f.velocity_m_s, 2),
            f.max_damage.map(|d| format!("{d}")).unwrap_or_default(),
            f.mean_internal_energy_j_per_kg,
            f.below_resolution,
            composition.join(";"),
            f.rigid_body.map(|b| b.to_string()).unwrap_or_default(),
            match f.kind {
                FragmentKind::Sph => "sph",
                FragmentKind::Frozen => "frozen",
                FragmentKind::Component => "component",
            },
            f.origin,
        ));
    }
    out
}
