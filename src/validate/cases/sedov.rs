//! `sedov`: 2D cylindrical Sedov–Taylor blast, γ = 1.4, against the similarity solution
//! (Sedov 1959; Kamm & Timmes 2007; E0 and R as in lanl/ExactPack `exactpack/solvers/sedov`).
//!
//! Set-up: ρ0 = 1 cold gas on [−0.5, 0.5]², energy E = 1 per unit length deposited at the
//! origin; t = 0.12, when R = ξ0 (E t²/ρ0)^(1/4) ≈ 0.348. Metric: the shock radius, taken as the
//! radius of the peak of the mass-weighted radial density profile (bins of one spacing), relative
//! to the exact radius. Tolerance 3 %.

use super::RowBuilder;
use crate::validate::exact::sedov::{Geometry, SedovSolution};
use crate::validate::{advance, factors, scene_at, simulation, Level, Row, ValidateError};

const DECK: &str = include_str!("../../../validation/sedov/deck.toml");
const FILE: &str = "validation/sedov/deck.toml";
/// Relative tolerance on the shock radius (issue: within 3 %).
pub const RADIUS_TOLERANCE: f64 = 0.03;

pub fn run(level: Level) -> Result<Vec<Row>, ValidateError> {
    let exact = SedovSolution::new(1.4, Geometry::Cylindrical)?;
    let (e0, rho0, t_end) = (1.0, 1.0, 0.12);
    let r_exact = exact.shock_radius(e0, rho0, t_end)?;
    let mut rows = Vec::new();
    for &f in factors(level) {
        let scene = scene_at(FILE, DECK, f)?;
        let dx = scene.body_spacing(0);
        let mut sim = simulation::<2>(&scene)?;
        let wall = advance(&mut sim, t_end)?;
        let p = &sim.particles;
        let nbins = (0.5 / dx).ceil() as usize;
        let mut mass_rho = vec![0.0; nbins];
        let mut mass = vec![0.0; nbins];
        for i in 0..p.len() {
            let r = p.x[i].norm();
            let b = (r / dx) as usize;
            if b < nbins {
                mass_rho[b] += p.m[i] * p.rho[i];
                mass[b] += p.m[i];
            }
        }
        let peak = (0..nbins)
            .filter(|&b| mass[b] > 0.0)
            .max_by(|&a, &b| (mass_rho[a] / mass[a]).total_cmp(&(mass_rho[b] / mass[b])))
            .unwrap_or(0);
        let r_shock = (peak as f64 + 0.5) * dx;
        let rel = (r_shock - r_exact).abs() / r_exact;
        let rb = RowBuilder {
            case: "sedov",
            resolution: format!("n={}", p.len()),
            sim: &sim,
            wall_s: wall,
        };
        rows.push(rb.row(
            "shock_radius_rel_err",
            rel,
            RADIUS_TOLERANCE,
            rel <= RADIUS_TOLERANCE,
        ));
    }
    Ok(rows)
}
