//! `noh`: 1D planar Noh (1987) problem, γ = 5/3, t = 0.6, against the exact solution
//! (Noh 1987, J. Comput. Phys. 72; as in lanl/ExactPack `exactpack/solvers/noh/noh1.py`).
//!
//! Set-up: cold gas (ρ0 = 1, e = 0) on [0, 1] streaming at u0 = −1 onto a rigid free-slip wall
//! at x = 0 (`[[walls]]`, mirror ghosts). The shock stands at x = |u0| t (γ−1)/2 = 0.2 with
//! ρ = 4 and e = u0²/2 = 0.5 behind it. Metrics over the post-shock region away from the
//! wall-heating dip (0.05 ≤ x ≤ 0.16): the L1 density error (1/L)∫|ρ − 4| dx, and the mean
//! post-shock density within 5 % of 4; reported beside them: the density and specific energy
//! of the particle at the wall (exact 4 and 0.5) and the relative drift of the total energy.
//!
//! The first rows are the deck as it is at 100, 200, 400 (and 800 at the full level)
//! particles per unit length; then, at 400, each switch of `validation/noh/README.md` alone:
//! the other kernels at the h/Δx of equal smoothing (`sph::kernel`), Price's conductivity,
//! Balsara's limiter and the time-dependent α (`sph::switches`), and the two switches together;
//! then compatible energy (`sph::compatible`) at every resolution, its energy drift held to
//! 1e-10.
//!
//! Last, the series that removes the lattice bias of the plateau (validation/noh/README.md:
//! the continuity equation's divergence and the pressure flux carry the kernel's lattice sum):
//! summation density at the deck's constant h, then with the corrected gradient
//! (`sph.fluid_gradient = "corrected"`, `sph::gradient`), then with compatible energy too (at
//! every resolution, full level), and the variant, all three with Price's conductivity,
//! at 100, 200, 400 (and 800 at the full level), on which the targets are asserted:
//! plateau within 0.2 % of 4 from n = 400, the L1 norm falling at every refinement with a
//! fitted order of at least 0.9 ("about first order"), the wall particle within 20 % of the
//! exact ρ and e, and the energy drift within 1e-10. Every run also reports the plateau's mean
//! density from the particle spacing (mass over the span of the particles' cells, the density
//! the kernel estimate should give) and the shock position from it.

use super::{sorted_by_x, RowBuilder};
use crate::validate::exact::noh::{noh_post_shock_density, noh_shock_position};
use crate::validate::{advance, scene_with, simulation, Level, Row, ValidateError};

const DECK: &str = include_str!("../../../validation/noh/deck.toml");
const FILE: &str = "validation/noh/deck.toml";
/// L1 tolerance on the post-shock density error at the finest resolution.
pub const L1_TOLERANCE: f64 = 0.1;
/// Relative tolerance of the mean post-shock density (issue: within 5 % of 4).
pub const PLATEAU_TOLERANCE: f64 = 0.05;
/// Spacing factors of the deck (Δx = 0.0025 f): 100, 200, 400 and 800 particles per unit length.
const FULL: &[f64] = &[4.0, 2.0, 1.0, 0.5];
const QUICK: &[f64] = &[4.0, 2.0];

/// The label of the compatible-energy rows.
const COMPATIBLE: &str = "compatible_energy";
/// Energy drift allowed with compatible energy (issue 22: conserved to 1e-10).
pub const COMPATIBLE_DRIFT: f64 = 1e-10;

/// Deck edits: (key path, value).
type Edits = Vec<(&'static str, toml::Value)>;

/// The label of the variant (module doc).
const CONSISTENT: &str = "summation+corrected+compatible+conductivity";
/// Plateau tolerance of the variant from n = 400 (issue 22: within 0.2 % of 4).
pub const CONSISTENT_PLATEAU: f64 = 0.002;
/// Smallest fitted order of the variant's L1 norm (issue 22: "about first order").
pub const CONSISTENT_ORDER: f64 = 0.9;
/// Wall particle's relative error in ρ and e allowed with conductivity (issue 22: 20 %).
pub const WALL_TOLERANCE: f64 = 0.2;
/// Spacing factors of the variant at the quick level: n = 100, 200, 400.
const QUICK_CONSISTENT: &[f64] = &[4.0, 2.0, 1.0];

/// The edits of the bias series (module doc), from plain summation density to the issue's
/// variant: label and edits.
fn bias_series() -> Vec<(&'static str, Edits)> {
    let summation = ("sph.density", toml::Value::String("summation".into()));
    let corrected = (
        "sph.fluid_gradient",
        toml::Value::String("corrected".into()),
    );
    let compatible = ("sph.compatible_energy", toml::Value::Boolean(true));
    let mut k = toml::Table::new();
    k.insert("alpha".into(), toml::Value::Float(1.0));
    let conductivity = ("sph.conductivity", toml::Value::Table(k));
    vec![
        ("summation", vec![summation.clone()]),
        (
            "summation+corrected",
            vec![summation.clone(), corrected.clone()],
        ),
        (
            "summation+corrected+compatible",
            vec![summation.clone(), corrected.clone(), compatible.clone()],
        ),
        (
            CONSISTENT,
            vec![summation, corrected, compatible, conductivity],
        ),
    ]
}

/// Least-squares slope of −log L1 against log n: the order of convergence.
fn fitted_order(ns: &[f64], l1: &[f64]) -> f64 {
    let pts: Vec<(f64, f64)> = ns.iter().zip(l1).map(|(n, e)| (n.ln(), -e.ln())).collect();
    let k = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / k,
        pts.iter().map(|p| p.1).sum::<f64>() / k,
    );
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

/// The switches measured alone at 400 particles: label and deck edits.
fn switches() -> Vec<(&'static str, Edits)> {
    let kernel = |name: &str, h_over_dx: f64| {
        vec![
            ("sph.kernel", toml::Value::String(name.into())),
            ("sph.h_over_dx", toml::Value::Float(h_over_dx)),
        ]
    };
    let mut conductivity = toml::Table::new();
    conductivity.insert("alpha".into(), toml::Value::Float(1.0));
    let balsara = ("sph.viscosity.balsara", toml::Value::Boolean(true));
    let alpha_t = (
        "sph.viscosity.time_dependent",
        toml::Value::Table(toml::Table::new()),
    );
    vec![
        ("wendland_c2", kernel("wendland_c2", 1.22)),
        ("wendland_c4", kernel("wendland_c4", 1.45)),
        ("wendland_c6", kernel("wendland_c6", 1.66)),
        ("quintic", kernel("quintic_spline", 1.59)),
        (
            "conductivity",
            vec![("sph.conductivity", toml::Value::Table(conductivity))],
        ),
        ("balsara", vec![balsara.clone()]),
        ("time_dependent_alpha", vec![alpha_t.clone()]),
        ("balsara+time_dependent_alpha", vec![balsara, alpha_t]),
        (
            "summation_variable_h",
            vec![
                ("sph.density", toml::Value::String("summation".into())),
                ("sph.variable_h", toml::Value::Boolean(true)),
            ],
        ),
    ]
}

/// The figures of one finished run.
struct Figures {
    l1: f64,
    plateau_rel: f64,
    wall_rho: f64,
    wall_e: f64,
    energy_drift: f64,
    /// Plateau density from the particle spacing, relative error.
    spacing_rel: f64,
    /// Shock position from the spacing density (last cell above (ρ0 + ρ2)/2).
    shock_x: f64,
}

/// Each particle's density from the spacing: m_i over its cell, from the wall (x = 0) or the
/// midpoint to the left neighbour to the midpoint to the right one (the last cell mirrored);
/// `sorted` by x. Returns (x, m, cell length) per particle in that order.
fn spacing_cells(sim: &crate::sim::Simulation<1>, sorted: &[usize]) -> Vec<(f64, f64, f64)> {
    let p = &sim.particles;
    let x: Vec<f64> = sorted.iter().map(|&i| p.x[i][0]).collect();
    let n = x.len();
    (0..n)
        .map(|k| {
            let left = if k == 0 { 0.0 } else { 0.5 * (x[k - 1] + x[k]) };
            let right = if k + 1 < n {
                0.5 * (x[k] + x[k + 1])
            } else {
                2.0 * x[k] - left
            };
            (x[k], p.m[sorted[k]], right - left)
        })
        .collect()
}

fn measure(sim: &crate::sim::Simulation<1>, e0: f64, rho2: f64, lo: f64, hi: f64) -> Figures {
    let p = &sim.particles;
    let sorted = sorted_by_x(sim);
    let region: Vec<usize> = sorted
        .iter()
        .copied()
        .filter(|&i| (lo..=hi).contains(&p.x[i][0].abs()))
        .collect();
    let vol: f64 = region.iter().map(|&i| p.m[i] / p.rho[i]).sum();
    let l1 = region
        .iter()
        .map(|&i| (p.rho[i] - rho2).abs() * p.m[i] / p.rho[i])
        .sum::<f64>()
        / vol.max(f64::MIN_POSITIVE);
    let mean = region.iter().map(|&i| p.m[i]).sum::<f64>() / vol.max(f64::MIN_POSITIVE);
    let wall = sorted.first().copied().unwrap_or(0);
    let cells = spacing_cells(sim, &sorted);
    let in_region = cells.iter().filter(|c| (lo..=hi).contains(&c.0));
    let (mass, span) = in_region.fold((0.0, 0.0), |(m, l), c| (m + c.1, l + c.2));
    let half = 0.5 * (1.0 + rho2);
    let shock_x = cells
        .iter()
        .rev()
        .find(|c| c.1 / c.2 > half)
        .map_or(f64::NAN, |c| c.0);
    Figures {
        spacing_rel: (mass / span.max(f64::MIN_POSITIVE) - rho2) / rho2,
        shock_x,
        l1,
        plateau_rel: (mean - rho2).abs() / rho2,
        wall_rho: p.rho.get(wall).copied().unwrap_or(f64::NAN),
        wall_e: p.e.get(wall).copied().unwrap_or(f64::NAN),
        energy_drift: (sim.energy().total - e0).abs() / e0,
    }
}

pub fn run(level: Level) -> Result<Vec<Row>, ValidateError> {
    let (gamma, t_end) = (5.0 / 3.0, 0.6);
    let rho2 = noh_post_shock_density(gamma, 1.0);
    let xs = noh_shock_position(t_end, gamma, -1.0);
    let (lo, hi) = (0.05, 0.8 * xs);
    let mut rows = Vec::new();
    let fs = if level == Level::Full { FULL } else { QUICK };
    let mut runs: Vec<(String, f64, Edits)> =
        fs.iter().map(|&f| (String::new(), f, Vec::new())).collect();
    if level == Level::Full {
        for (label, edits) in switches() {
            runs.push((label.to_string(), 1.0, edits));
        }
    }
    // Compatible energy at every resolution of the level, its drift held to 1e-10.
    for &f in fs {
        let on = ("sph.compatible_energy", toml::Value::Boolean(true));
        runs.push((COMPATIBLE.to_string(), f, vec![on]));
    }
    // The bias series: at every resolution at the full level; the quick level runs the
    // issue's variant alone, at n = 100, 200, 400.
    for (label, edits) in bias_series() {
        let factors = match level {
            Level::Full => FULL,
            Level::Quick if label == CONSISTENT => QUICK_CONSISTENT,
            Level::Quick => continue,
        };
        for &f in factors {
            runs.push((label.to_string(), f, edits.clone()));
        }
    }
    let mut consistent: Vec<(f64, f64)> = Vec::new();
    for (k, (label, f, edits)) in runs.iter().enumerate() {
        let scene = scene_with(FILE, DECK, *f, edits)?;
        let mut sim = simulation::<1>(&scene)?;
        let e0 = sim.energy().total;
        let wall = advance(&mut sim, t_end)?;
        let fig = measure(&sim, e0, rho2, lo, hi);
        let n = sim.particles.len();
        let rb = RowBuilder {
            case: "noh",
            resolution: if label.is_empty() {
                format!("n={n}")
            } else {
                format!("{label}/n={n}")
            },
            sim: &sim,
            wall_s: wall,
        };
        let finest = k + 1 == fs.len() && level == Level::Full;
        let tol = if finest { L1_TOLERANCE } else { f64::INFINITY };
        rows.push(rb.row("L1_density_post_shock", fig.l1, tol, fig.l1 <= tol));
        let target = label == CONSISTENT;
        // The plateau target from n = 400 on its variant; 5 % elsewhere.
        let plateau_tol = if target && n >= 400 {
            CONSISTENT_PLATEAU
        } else {
            PLATEAU_TOLERANCE
        };
        rows.push(rb.row(
            "post_shock_density_rel_err",
            fig.plateau_rel,
            plateau_tol,
            fig.plateau_rel <= plateau_tol,
        ));
        let inf = f64::INFINITY;
        rows.push(rb.row("spacing_density_rel_err", fig.spacing_rel, inf, true));
        rows.push(rb.row("shock_position", fig.shock_x, inf, true));
        let (ew_rho, ew_e) = ((fig.wall_rho - rho2) / rho2, (fig.wall_e - 0.5) / 0.5);
        let (wtol, wall_ok) = if target {
            let ok = ew_rho.abs() <= WALL_TOLERANCE && ew_e.abs() <= WALL_TOLERANCE;
            (WALL_TOLERANCE, ok)
        } else {
            (inf, true)
        };
        rows.push(rb.row("wall_particle_density", fig.wall_rho, inf, true));
        rows.push(rb.row("wall_particle_energy", fig.wall_e, inf, true));
        rows.push(rb.row("wall_density_rel_err", ew_rho, wtol, wall_ok));
        rows.push(rb.row("wall_energy_rel_err", ew_e, wtol, wall_ok));
        if target {
            consistent.push((n as f64, fig.l1));
        }
        if label == COMPATIBLE || label.ends_with("compatible") || target {
            let ok = fig.energy_drift <= COMPATIBLE_DRIFT;
            rows.push(rb.row("energy_drift_rel", fig.energy_drift, COMPATIBLE_DRIFT, ok));
        } else {
            rows.push(rb.row("energy_drift_rel", fig.energy_drift, f64::INFINITY, true));
        }
    }
    if let Some(last) = rows.last().cloned() {
        let (ns, l1): (Vec<f64>, Vec<f64>) = consistent.iter().copied().unzip();
        let order = fitted_order(&ns, &l1);
        let falling = l1.windows(2).all(|w| w[1] < w[0]);
        rows.push(Row {
            resolution: format!("{CONSISTENT}/n=100..{}", ns.last().copied().unwrap_or(0.0)),
            metric: "L1_order_at_least".into(),
            value: order,
            tolerance: CONSISTENT_ORDER,
            pass: falling && order >= CONSISTENT_ORDER,
            ..last
        });
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::fitted_order;

    #[test]
    fn fitted_order_of_a_power_law() {
        let ns = [100.0, 200.0, 400.0, 800.0];
        let l1: Vec<f64> = ns.iter().map(|n: &f64| 3.0 * n.powf(-1.5)).collect();
        assert!((fitted_order(&ns, &l1) - 1.5).abs() < 1e-12);
    }
}
