//! `oscillating_plate`: 2D cantilever plate in its first bending mode (Gray, Monaghan & Swift
//! 2001; set-up of pypr/pysph `pysph/examples/solid_mech/oscillating_plate.py`).
//!
//! The plate gets the mode's velocity profile v_y(x) = V_f c0 F(x)/F(L) with
//! F(x) = (cos kL + cosh kL)(cosh kx − cos kx) + (sin kL − sinh kL)(sinh kx − sin kx),
//! kL = 1.875 (x from the clamp). Metric: the period, from the first two zero crossings of the
//! tip's displacement (at T/2 and T), against the thin-plate value
//! ω² = E H² k⁴ / (12 ρ (1 − ν²)), T = 0.254 s; tolerance 5 % at the finest resolution
//! (H/Δx = 20; the coarser rows show the convergence). V_f = 0.01 rather than the reference's
//! 0.05: at 0.05 the tip deflects 0.6 L, far outside the small-deflection theory. Reported: the amplitude decay
//! (second extremum over the first) and the total energy error (tolerance 1 %).

use super::RowBuilder;
use crate::sim::Simulation;
use crate::validate::{coarse_only, scene_with, Level, Row, ValidateError};
use std::time::Instant;

const DECK: &str = include_str!("../../../validation/oscillating_plate/deck.toml");
const FILE: &str = "validation/oscillating_plate/deck.toml";
/// Relative tolerance of the period (issue: within 5 %).
pub const PERIOD_TOLERANCE: f64 = 0.05;
/// Relative tolerance of the total energy.
pub const ENERGY_TOLERANCE: f64 = 0.01;

/// Thin-plate period of the first mode, s.
pub fn thin_plate_period() -> f64 {
    let (e, nu, rho, h, l): (f64, f64, f64, f64, f64) = (2.0e6, 0.3975, 1000.0, 0.02, 0.2);
    let k = 1.875_104_068_7 / l;
    let omega = (e * h * h * k.powi(4) / (12.0 * rho * (1.0 - nu * nu))).sqrt();
    2.0 * std::f64::consts::PI / omega
}

fn mode(x: f64, l: f64) -> f64 {
    let kl: f64 = 1.875_104_068_7;
    let k = kl / l;
    (kl.cos() + kl.cosh()) * ((k * x).cosh() - (k * x).cos())
        + (kl.sin() - kl.sinh()) * ((k * x).sinh() - (k * x).sin())
}

/// One run of the plate: the measured period, amplitude ratio and energy error.
pub struct PlateRun {
    /// Period from the first two zero crossings of the tip, s (NaN if fewer than two).
    pub period: f64,
    /// Second extremum over the first (NaN if fewer than two).
    pub decay: f64,
    /// Relative total-energy error at the end.
    pub energy_err: f64,
    /// Wall time, s.
    pub wall_s: f64,
    /// Plate spacing, m.
    pub dx: f64,
    /// The finished simulation.
    pub sim: Simulation<2>,
}

/// Runs the case deck at spacing × `factor` after the deck `edits`.
pub fn measure(factor: f64, edits: &[(&str, toml::Value)]) -> Result<PlateRun, ValidateError> {
    let (l, vf, c0) = (0.2, 0.01, 57.0266);
    let scene = scene_with(FILE, DECK, factor, edits)?;
    let mut p = scene.particles::<2>()?;
    for i in 0..p.len() {
        if p.body[i] == 1 {
            p.v[i][1] = vf * c0 * mode(p.x[i][0], l) / mode(l, l);
        }
    }
    let dx = scene.body_spacing(1);
    let tip: Vec<u64> = (0..p.len())
        .filter(|&i| p.body[i] == 1 && p.x[i][0] > l - dx)
        .map(|i| p.id[i])
        .collect();
    let mut sim = Simulation::new(p, scene.materials.clone(), scene.sph_options())?;
    let e0 = sim.energy().total;
    let tip_y = |s: &Simulation<2>| {
        let p = &s.particles;
        let (mut sum, mut n) = (0.0, 0.0);
        for i in 0..p.len() {
            if tip.binary_search(&p.id[i]).is_ok() {
                sum += p.x[i][1];
                n += 1.0;
            }
        }
        sum / n
    };
    let y0 = tip_y(&sim);
    let start = Instant::now();
    let (mut crossings, mut extrema) = (Vec::new(), Vec::new());
    let (mut prev_t, mut prev_y): (f64, f64) = (0.0, 0.0);
    let mut peak: f64 = 0.0;
    let t_end = scene.end_time();
    while sim.time < t_end {
        sim.step(t_end)?;
        let y = tip_y(&sim) - y0;
        if prev_y != 0.0 && y.signum() != prev_y.signum() {
            crossings.push(prev_t + (sim.time - prev_t) * prev_y / (prev_y - y));
            extrema.push(peak);
            peak = 0.0;
        }
        if y.abs() > peak.abs() {
            peak = y;
        }
        prev_t = sim.time;
        prev_y = y;
    }
    let wall_s = start.elapsed().as_secs_f64();
    let period = if crossings.len() >= 2 {
        2.0 * (crossings[1] - crossings[0])
    } else {
        f64::NAN
    };
    let decay = if extrema.len() >= 2 {
        (extrema[1] / extrema[0]).abs()
    } else {
        f64::NAN
    };
    let energy_err = (sim.energy().total - e0).abs() / e0;
    Ok(PlateRun {
        period,
        decay,
        energy_err,
        wall_s,
        dx,
        sim,
    })
}

pub fn run(level: Level) -> Result<Vec<Row>, ValidateError> {
    let period = thin_plate_period();
    let mut rows = Vec::new();
    let fs = coarse_only(level);
    for (k, &f) in fs.iter().enumerate() {
        let finest = k + 1 == fs.len() && level == Level::Full;
        let run = measure(f, &[])?;
        let (measured, decay, de) = (run.period, run.decay, run.energy_err);
        let err = (measured - period).abs() / period;
        let rb = RowBuilder {
            case: "oscillating_plate",
            resolution: format!("H/dx={:.0}", 0.02 / run.dx),
            sim: &run.sim,
            wall_s: run.wall_s,
        };
        let tol = if finest {
            PERIOD_TOLERANCE
        } else {
            f64::INFINITY
        };
        rows.push(rb.row("period_rel_err", err, tol, err <= tol));
        rows.push(rb.row("period_s", measured, f64::INFINITY, measured.is_finite()));
        rows.push(rb.row(
            "amplitude_ratio_2nd_over_1st",
            decay,
            f64::INFINITY,
            decay.is_finite(),
        ));
        rows.push(rb.row(
            "energy_rel_err",
            de,
            ENERGY_TOLERANCE,
            de <= ENERGY_TOLERANCE,
        ));
    }
    Ok(rows)
}
