//! Scene assembly: a validated deck becomes materials, particles and solver options.
//!
//! Particles are laid on a regular lattice of spacing Δx clipped to each shape (points at
//! `min + (k + ½) Δx` of the shape's bounding box), so a body of volume V holds about V/Δx^D
//! particles of mass ρ Δx^D. A container's wall and fill share one lattice, so they meet without
//! gap or overlap.

use super::schema::{Body, Deck, Source};
use super::DeckError;
use crate::geometry::{self, Lattice, Region};

mod check_body;
mod checks;
mod materials;
pub mod memory;
mod output;
mod satellite;
mod settings;
use crate::material::Material;
use crate::sim::SphOptions;
use crate::sph::equations::ForceOptions;
use crate::sph::particles::NewParticle;
use crate::sph::solid::SolidOptions;
use crate::sph::timestep::TimestepOptions;
use crate::sph::{Particles, Vector};
use check_body::check_body;
use materials::MaterialTable;
use output::output_times;
pub use satellite::SatelliteScene;
pub use settings::{CHECKPOINT_WALL_S, FRAME_FIELD};
use std::path::{Path, PathBuf};

/// Every dataset name a snapshot may hold (`output.fields`).
pub const FIELDS: &[&str] = &[
    "id",
    "material",
    "position",
    "velocity",
    "mass",
    "density",
    "pressure",
    "internal_energy",
    "smoothing_length",
    "deviatoric_stress",
    "deviatoric_stress_zz",
    "plastic_strain",
    "damage",
    "plastic_work",
    "temperature",
];

/// A deck checked against everything that does not need the particles built.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The deck file.
    pub file: PathBuf,
    /// Run name (deck `simulation.name` or the file stem).
    pub name: String,
    /// The deck as parsed (read outside [`crate::deck`] through the resolved accessors of
    /// [`settings`]).
    deck: Deck,
    /// Materials in index order; `material_names[k]` is the deck's name for `materials[k]`.
    pub materials: Vec<Material>,
    /// Deck names of the materials.
    pub material_names: Vec<String>,
    /// Material index of each body, and of its fill.
    pub body_materials: Vec<(u32, Option<u32>)>,
    /// Sorted snapshot times in (0, end_time], the end time last.
    pub output_times: Vec<f64>,
    /// The deck's `[satellite]`, checked (None: no rigid world).
    pub satellite: Option<SatelliteScene>,
    /// The deck's `[handover]`, checked (None: no freezing).
    pub handover: Option<crate::coupling::HandoverOptions>,
    /// The deck's `[[walls]]`, checked.
    pub walls: crate::sph::walls::Walls,
}

fn err(
    file: &Path,
    key: impl Into<String>,
    expected: &str,
    found: impl std::fmt::Display,
) -> DeckError {
    DeckError::invalid(file, key, expected, &found.to_string())
}

/// Checks a parsed deck and resolves its materials.
pub fn build_scene(file: &Path, deck: Deck) -> Result<Scene, DeckError> {
    let (sim, sph) = (&deck.simulation, &deck.sph);
    checks::check_simulation(file, sim)?;
    checks::check_sph(file, sph)?;
    if deck.bodies.is_empty() {
        return Err(err(file, "bodies", "at least one [[bodies]] entry", "none"));
    }
    let mut table = MaterialTable::new(file, &deck.materials)?;
    let mut body_materials = Vec::new();
    for (b, body) in deck.bodies.iter().enumerate() {
        let mat = table.index_of(&body.material, format!("bodies[{b}].material"))?;
        let fill = match &body.fill {
            Some(f) => Some(table.index_of(f, format!("bodies[{b}].fill"))?),
            None => None,
        };
        body_materials.push((mat, fill));
        check_body(file, b, body, sim.dimension)?;
    }
    let satellite = match &deck.satellite {
        Some(s) => {
            let h_of = |dx: f64| sph.h.unwrap_or(sph.h_over_dx * dx);
            let mut index_of = |name: &str, key: String| table.index_of(name, key);
            Some(satellite::check_satellite(
                file,
                s,
                sim.dimension,
                &deck.bodies,
                &h_of,
                &mut index_of,
            )?)
        }
        None => None,
    };
    let handover = match &deck.handover {
        Some(h) => Some(h.options(file, sim.dimension)?),
        None => None,
    };
    if sim.stop_when_final && handover.is_none() {
        return Err(err(
            file,
            "simulation.stop_when_final",
            "a [handover] section (only debris handed to rigid bodies can become final)",
            "none",
        ));
    }
    table.resolve_models()?;
    checks::check_artificial_stress(file, sph)?;
    checks::check_sources(file, &deck.sources, sim.dimension)?;
    checks::check_compatible_energy(file, sph, &table.materials)?;
    checks::check_fluid_gradient(file, sph, &table.materials)?;
    let walls = super::walls::check(file, &deck.walls, sim.dimension, sph)?;
    let output_times = output_times(file, &deck.output, sim)?;
    super::validate::check_deck(file, &deck)?;
    let name = sim.name.clone().unwrap_or_else(|| {
        file.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "run".into())
    });
    Ok(Scene {
        file: file.to_path_buf(),
        name,
        deck,
        materials: table.materials,
        material_names: table.names,
        body_materials,
        output_times,
        satellite,
        handover,
        walls,
    })
}

/// The body's initial velocity as a D-vector.
fn initial_velocity<const D: usize>(body: &Body) -> Vector<D> {
    let mut out = Vector::<D>::zeros();
    let Some(v) = &body.velocity else {
        return out;
    };
    if let Some(vec) = &v.vector {
        for k in 0..D {
            out[k] = vec[k];
        }
        return out;
    }
    let speed = v.speed.unwrap_or(0.0);
    let az = v.direction.unwrap_or(0.0);
    let el = v.elevation.unwrap_or(0.0);
    let dir = [az.cos() * el.cos(), az.sin() * el.cos(), el.sin()];
    for k in 0..D {
        out[k] = speed * dir[k];
    }
    out
}

/// Solves p(ρ, e) = p_target for e (the EOS is increasing in e for Γ > 0): bracketing, then
/// bisection. Returns None when no e in ±1e12 J/kg gives that pressure.
fn energy_for_pressure(m: &Material, rho: f64, p_target: f64) -> Option<f64> {
    let f = |e: f64| m.eos.pressure_and_sound_speed(rho, e).0 - p_target;
    let (mut lo, mut hi) = (-1.0, 1.0);
    while f(lo) > 0.0 {
        lo *= 4.0;
        if lo < -1e12 {
            return None;
        }
    }
    while f(hi) < 0.0 {
        hi *= 4.0;
        if hi > 1e12 {
            return None;
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-14 * hi.abs().max(lo.abs()).max(1e-300) {
            break;
        }
    }
    Some(0.5 * (lo + hi))
}

impl Scene {
    /// Spatial dimension.
    pub fn dimension(&self) -> usize {
        self.deck.simulation.dimension
    }

    /// Solver options from `[sph]` and `[simulation]`.
    pub fn sph_options(&self) -> SphOptions {
        let (s, sim) = (&self.deck.sph, &self.deck.simulation);
        SphOptions {
            kernel: s.kernel,
            density: s.density,
            forces: ForceOptions {
                viscosity: s.viscosity,
                variable_h: s.variable_h,
                integrate_h: s.density == crate::sim::DensityMode::Continuity,
                interface: s.material_interface,
                conductivity: s.conductivity,
                gradient: s.fluid_gradient,
            },
            timestep: TimestepOptions {
                cfl: sim.cfl,
                acceleration_factor: sim.acceleration_factor,
                max_growth: sim.max_dt_growth,
                viscous_coefficient: sim.viscosity_dt_coefficient,
            },
            solid: SolidOptions {
                corrected_gradient: s.corrected_gradient,
                artificial_stress: s.artificial_stress,
                body_contact: s.body_contact,
            },
            walls: self.walls,
            compatible_energy: s.compatible_energy,
        }
    }

    /// Lays the particles of every body and applies the energy sources.
    pub fn particles<const D: usize>(&self) -> Result<Particles<D>, DeckError> {
        let mut p = Particles::<D>::default();
        for (b, body) in self.deck.bodies.iter().enumerate() {
            let (mat, fill) = self.body_materials[b];
            let before = p.len();
            self.lay_body::<D>(&mut p, b, body, mat, fill)?;
            if p.len() == before {
                return Err(err(
                    &self.file,
                    format!("bodies[{b}].shape"),
                    "a shape that holds at least one lattice point",
                    format!("none at spacing {} m", body.spacing),
                ));
            }
        }
        super::walls::check_particles(&self.file, &self.walls, &p)?;
        self.apply_sources(&mut p);
        Ok(p)
    }

    fn lay_body<const D: usize>(
        &self,
        p: &mut Particles<D>,
        b: usize,
        body: &Body,
        mat: u32,
        fill: Option<u32>,
    ) -> Result<(), DeckError> {
        let dx = body.spacing;
        let h = self.deck.sph.h.unwrap_or(self.deck.sph.h_over_dx * dx);
        let lattice = Lattice::of(&body.shape, D, dx);
        let v = initial_velocity::<D>(body);
        let vol = dx.powi(D as i32);
        let state = |m: u32, key: &str| -> Result<(f64, f64), DeckError> {
            let material = &self.materials[m as usize];
            let rho = if m == mat {
                body.density.unwrap_or(material.rho0)
            } else {
                material.rho0
            };
            let e = match (body.internal_energy, body.pressure) {
                (Some(e), _) => e,
                (None, Some(pr)) => energy_for_pressure(material, rho, pr).ok_or_else(|| {
                    err(
                        &self.file,
                        format!("bodies[{b}].{key}"),
                        "a pressure the material's EOS can reach at this density",
                        pr,
                    )
                })?,
                (None, None) => 0.0,
            };
            Ok((rho, e))
        };
        let solid = state(mat, "pressure")?;
        let filled = match fill {
            Some(f) => Some((f, state(f, "pressure")?)),
            None => None,
        };
        let mut x = vec![0.0; D];
        for n in 0..lattice.len() {
            lattice.point(n, &mut x);
            let (m, (rho, e)) = match geometry::classify(&body.shape, &x) {
                Region::Outside => continue,
                Region::Solid => (mat, solid),
                Region::Fill => match filled {
                    Some(f) => f,
                    None => continue,
                },
            };
            p.push(NewParticle {
                material: m,
                body: b as u32,
                fixed: body.fixed,
                x: Vector::<D>::from_column_slice(&x),
                v,
                m: rho * vol,
                rho,
                e,
                h,
            });
        }
        Ok(())
    }

    fn apply_sources<const D: usize>(&self, p: &mut Particles<D>) {
        let finest = self
            .deck
            .bodies
            .iter()
            .map(|b| b.spacing)
            .fold(f64::INFINITY, f64::min);
        for source in &self.deck.sources {
            let Source::PointEnergy {
                position,
                energy,
                radius,
            } = source;
            let c = Vector::<D>::from_column_slice(position);
            let r = radius.unwrap_or(1.5 * finest);
            let inside: Vec<usize> = (0..p.len()).filter(|&i| (p.x[i] - c).norm() <= r).collect();
            let (inside, mass) = if inside.is_empty() {
                // Nearest particle takes it all.
                let nearest = (0..p.len())
                    .min_by(|&a, &b| (p.x[a] - c).norm().total_cmp(&(p.x[b] - c).norm()));
                let v: Vec<usize> = nearest.into_iter().collect();
                let m = v.iter().map(|&i| p.m[i]).sum::<f64>();
                (v, m)
            } else {
                let m = inside.iter().map(|&i| p.m[i]).sum::<f64>();
                (inside, m)
            };
            for i in inside {
                p.e[i] += energy / mass;
            }
        }
    }
}
