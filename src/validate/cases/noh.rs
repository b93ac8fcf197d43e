//! `noh`: 1D planar Noh (1987) problem, γ = 5/3, t = 0.6, against the exact solution
//! (Noh 1987, J. Comput. Phys. 72; as in lanl/ExactPack `exactpack/solvers/noh/noh1.py`).
//!
//! Set-up: cold gas (ρ0 = 1, e = 0) on [−1, 1] streaming at |u0| = 1 towards x = 0 from both
//! sides, which is the reflecting-wall problem by symmetry. The shock stands at
//! |x| = |u0| t (γ−1)/2 = 0.2 with ρ = 4 behind it. Metrics over the post-shock region away from
//! the wall-heating dip (0.05 ≤ |x| ≤ 0.16): the L1 density error (1/L)∫|ρ − 4| dx, and the mean
//! post-shock density within 5 % of 4.

use super::{sorted_by_x, RowBuilder};
use crate::validate::exact::noh::{noh_post_shock_density, noh_shock_position};
use crate::validate::{advance, factors, scene_at, simulation, Level, Row, ValidateError};

const DECK: &str = include_str!("../../../validation/noh/deck.toml");
const FILE: &str = "validation/noh/deck.toml";
/// L1 tolerance on the post-shock density error at the finest resolution.
pub const L1_TOLERANCE: f64 = 0.1;
/// Relative tolerance of the mean post-shock density (issue: within 5 % of 4).
pub const PLATEAU_TOLERANCE: f64 = 0.05;

pub fn run(level: Level) -> Result<Vec<Row>, ValidateError> {
    let (gamma, t_end) = (5.0 / 3.0, 0.6);
    let rho2 = noh_post_shock_density(gamma, 1.0);
    let xs = noh_shock_position(t_end, gamma, -1.0);
    let (lo, hi) = (0.05, 0.8 * xs);
    let mut rows = Vec::new();
    let mut previous = f64::INFINITY;
    let fs = factors(level);
    for (k, &f) in fs.iter().enumerate() {
        let scene = scene_at(FILE, DECK, f)?;
        let mut sim = simulation::<1>(&scene)?;
        let wall = advance(&mut sim, t_end)?;
        let p = &sim.particles;
        let region: Vec<usize> = sorted_by_x(&sim)
            .into_iter()
            .filter(|&i| (lo..=hi).contains(&p.x[i][0].abs()))
            .collect();
        let vol: f64 = region.iter().map(|&i| p.m[i] / p.rho[i]).sum();
        let l1 = region
            .iter()
            .map(|&i| (p.rho[i] - rho2).abs() * p.m[i] / p.rho[i])
            .sum::<f64>()
            / vol.max(f64::MIN_POSITIVE);
        let mean = region.iter().map(|&i| p.m[i]).sum::<f64>() / vol.max(f64::MIN_POSITIVE);
        let rel = (mean - rho2).abs() / rho2;
        let rb = RowBuilder {
            case: "noh",
            resolution: format!("n={}", p.len()),
            sim: &sim,
            wall_s: wall,
        };
        let finest = k + 1 == fs.len() && level == Level::Full;
        let tol = if finest { L1_TOLERANCE } else { f64::INFINITY };
        rows.push(rb.row("L1_density_post_shock", l1, tol, l1 <= tol));
        rows.push(rb.row(
            "post_shock_density_rel_err",
            rel,
            PLATEAU_TOLERANCE,
            rel <= PLATEAU_TOLERANCE,
        ));
        let _ = previous;
        previous = l1;
    }
    Ok(rows)
}
