//! `elastic_plastic_piston`: 1D piston at up = 100 m/s into 2024-like aluminium, against LANL
//! ExactPack's elastic–plastic piston (Lieberman et al. 2019;
//! lanl/ExactPack `exactpack/solvers/ep_piston/ep_piston.py`, hypoelastic values since
//! the solver evolves S with a rate law).
//!
//! Metrics in the right plate (in its rest frame, which moves at −100 m/s): the elastic precursor
//! speed from the crossing of half the precursor stress, the plastic wave speed from the crossing
//! of the mean of precursor and plastic stress, both between 1 and 2 µs; the plastic-state stress
//! −σ_xx = p − S_xx averaged behind the plastic wave at 2 µs. Tolerances 2 %, 2 %, 3 %.

use super::{sorted_by_x, RowBuilder};
use crate::sim::Simulation;
use crate::validate::{advance, factors, scene_at, simulation, Level, Row, ValidateError};

const DECK: &str = include_str!("../../../validation/elastic_plastic_piston/deck.toml");
const FILE: &str = "validation/elastic_plastic_piston/deck.toml";
/// ExactPack (hypoelastic) elastic precursor speed, 0.652066 cm/µs.
pub const ELASTIC_SPEED: f64 = 6520.66;
/// ExactPack (hypoelastic) plastic wave speed, 0.550553 cm/µs.
pub const PLASTIC_SPEED: f64 = 5505.53;
/// Plastic-state stress −σ_xx, 0.0161887 Mbar.
pub const PLASTIC_STRESS: f64 = 1.61887e9;
/// Precursor stress −σ_xx = p_y − s_dev_y = 0.003655 + 0.001733 Mbar.
pub const PRECURSOR_STRESS: f64 = 0.5388342e9;
const PISTON: f64 = 100.0;

/// −σ_xx of each moving particle of the right plate, sorted by x.
fn profile(sim: &Simulation<1>) -> Vec<(f64, f64)> {
    let p = &sim.particles;
    let st = p.stress.as_ref();
    sorted_by_x(sim)
        .into_iter()
        .filter(|&i| p.body[i] == 1)
        .map(|i| {
            let s = st.map_or(0.0, |st| st.s[i][(0, 0)]);
            (p.x[i][0], p.p[i] - s)
        })
        .collect()
}

/// The last x where the profile falls through `level`.
fn crossing(prof: &[(f64, f64)], level: f64) -> f64 {
    let mut at = f64::NAN;
    for w in prof.windows(2) {
        let ((xa, a), (xb, b)) = (w[0], w[1]);
        if a >= level && b < level {
            at = xa + (a - level) / (a - b) * (xb - xa);
        }
    }
    at
}

pub fn run(level: Level) -> Result<Vec<Row>, ValidateError> {
    let mut rows = Vec::new();
    let (t1, t2) = (1e-6, 2e-6);
    let plastic_level = 0.5 * (PRECURSOR_STRESS + PLASTIC_STRESS);
    for &f in factors(level) {
        let scene = scene_at(FILE, DECK, f)?;
        let mut sim = simulation::<1>(&scene)?;
        let mut wall = advance(&mut sim, t1)?;
        let prof1 = profile(&sim);
        wall += advance(&mut sim, t2)?;
        let prof2 = profile(&sim);
        let speed = |lvl: f64| (crossing(&prof2, lvl) - crossing(&prof1, lvl)) / (t2 - t1) + PISTON;
        let ce = speed(0.5 * PRECURSOR_STRESS);
        let cp = speed(plastic_level);
        let x_plastic = crossing(&prof2, plastic_level);
        let behind: Vec<f64> = prof2
            .iter()
            .filter(|(x, _)| *x > 0.2 * x_plastic && *x < 0.7 * x_plastic)
            .map(|(_, s)| *s)
            .collect();
        let stress = behind.iter().sum::<f64>() / behind.len().max(1) as f64;
        let rb = RowBuilder {
            case: "elastic_plastic_piston",
            resolution: format!("n={}", sim.particles.len()),
            sim: &sim,
            wall_s: wall,
        };
        let e1 = (ce - ELASTIC_SPEED).abs() / ELASTIC_SPEED;
        let e2 = (cp - PLASTIC_SPEED).abs() / PLASTIC_SPEED;
        let e3 = (stress - PLASTIC_STRESS).abs() / PLASTIC_STRESS;
        rows.push(rb.row("elastic_speed_rel_err", e1, 0.02, e1 <= 0.02));
        rows.push(rb.row("plastic_speed_rel_err", e2, 0.02, e2 <= 0.02));
        rows.push(rb.row("plastic_stress_rel_err", e3, 0.03, e3 <= 0.03));
    }
    Ok(rows)
}
