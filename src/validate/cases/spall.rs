//! `spall`: 1D plate-impact spall with Grady–Kipp / Benz–Asphaug damage
//! (`validation/spall/deck.toml`; model in `material::damage::grady_kipp`).
//!
//! A 2 mm basalt flyer at 200 m/s strikes a 6 mm basalt target. In linear-acoustic theory
//! (Meyers 1994, Dynamic Behavior of Materials, §16.2) the release from the flyer's rear face
//! meets the tension reflected from the target's rear face one flyer thickness inside the
//! target, so the spalled layer is exactly as thick as the flyer (2 mm) and flies off at the
//! free-surface speed 2 u_p = 200 m/s less the pull-back of the spall strength.
//!
//! Metrics at 2.4 µs: the spall plane is the centre of the longest run of fully damaged target
//! particles; the spalled layer's thickness (target mass beyond it, over ρ0) against the flyer
//! thickness, tolerance 5 %, and its mean speed against 200 m/s, tolerance 10 %, both at the
//! finest resolution. Control: the same impact without the damage model keeps the rear layer
//! under half that speed (the intact basalt pulls it back).

use super::RowBuilder;
use crate::sim::Simulation;
use crate::validate::{advance, factors, scene_at, simulation, Level, Row, ValidateError};

const DECK: &str = include_str!("../../../validation/spall/deck.toml");
const FILE: &str = "validation/spall/deck.toml";
/// Flyer thickness, m: the acoustic spall thickness.
pub const FLYER: f64 = 0.002;
/// Free-surface speed 2 u_p of the symmetric impact at 200 m/s, m/s.
pub const FREE_SURFACE_SPEED: f64 = 200.0;
/// Relative tolerance of the spalled thickness.
pub const THICKNESS_TOLERANCE: f64 = 0.05;
/// Relative tolerance of the spalled layer's speed against 2 u_p (the pull-back of a finite
/// spall strength slows it by σ_spall/(ρ0 c_l)).
pub const SPEED_TOLERANCE: f64 = 0.1;
const RHO0: f64 = 2700.0;

/// The spall plane: the centre of the longest run of fully damaged (D ≥ 0.99) neighbouring
/// target particles, or `None` when no target particle is fully damaged.
fn spall_plane(sim: &Simulation<1>, idx: &[usize]) -> Option<f64> {
    let st = sim.particles.stress.as_ref()?;
    let (mut best, mut run_start, mut best_range) = (0, None, (0, 0));
    for (j, &i) in idx.iter().enumerate() {
        match (st.damage[i] >= 0.99, run_start) {
            (true, None) => run_start = Some(j),
            (false, Some(a)) => {
                if j - a > best {
                    best = j - a;
                    best_range = (a, j);
                }
                run_start = None;
            }
            _ => {}
        }
    }
    if let Some(a) = run_start {
        if idx.len() - a > best {
            best = idx.len() - a;
            best_range = (a, idx.len());
        }
    }
    if best == 0 {
        return None;
    }
    let x = &sim.particles.x;
    Some(0.5 * (x[idx[best_range.0]][0] + x[idx[best_range.1 - 1]][0]))
}

/// Thickness (mass/ρ0) and mean speed of the target beyond `plane`.
fn layer_beyond(sim: &Simulation<1>, idx: &[usize], plane: f64) -> (f64, f64) {
    let p = &sim.particles;
    let (m, mv) = idx
        .iter()
        .filter(|&&i| p.x[i][0] > plane)
        .fold((0.0, 0.0), |(m, mv), &i| {
            (m + p.m[i], mv + p.m[i] * p.v[i][0])
        });
    (m / RHO0, if m > 0.0 { mv / m } else { 0.0 })
}

/// Target particle slots sorted by position.
fn target(sim: &Simulation<1>) -> Vec<usize> {
    let p = &sim.particles;
    let mut idx: Vec<usize> = (0..p.len()).filter(|&i| p.body[i] == 1).collect();
    idx.sort_by(|&a, &b| p.x[a][0].total_cmp(&p.x[b][0]));
    idx
}

pub fn run(level: Level) -> Result<Vec<Row>, ValidateError> {
    let mut rows = Vec::new();
    let fs = factors(level);
    let t_end = |s: &crate::deck::Scene| s.end_time();
    for (k, &f) in fs.iter().enumerate() {
        let finest = k + 1 == fs.len() && level == Level::Full;
        let scene = scene_at(FILE, DECK, f)?;
        let dx = scene.body_spacing(1);
        let mut sim = simulation::<1>(&scene)?;
        let wall = advance(&mut sim, t_end(&scene))?;
        let idx = target(&sim);
        let plane = spall_plane(&sim, &idx);
        let (thickness, speed) = layer_beyond(&sim, &idx, plane.unwrap_or(FLYER + FLYER));
        let rb = RowBuilder {
            case: "spall",
            resolution: format!("dx={:.1}um", dx * 1e6),
            sim: &sim,
            wall_s: wall,
        };
        let (tol, speed_tol) = if finest {
            (THICKNESS_TOLERANCE, SPEED_TOLERANCE)
        } else {
            (f64::INFINITY, f64::INFINITY)
        };
        let err = (thickness - FLYER).abs() / FLYER;
        let opened = plane.is_some();
        rows.push(rb.row("spall_thickness_rel_err", err, tol, opened && err <= tol));
        rows.push(rb.row(
            "spall_plane_mm",
            plane.unwrap_or(f64::NAN) * 1e3,
            f64::INFINITY,
            opened,
        ));
        let dv = (speed - FREE_SURFACE_SPEED).abs() / FREE_SURFACE_SPEED;
        rows.push(rb.row("spall_speed_rel_err", dv, speed_tol, dv <= speed_tol));
        if k == 0 {
            // Control: without the damage model the basalt carries the tension, which pulls
            // the same rear layer back: it does not fly off at the free-surface speed.
            let control = remove_damage(f)?;
            let mut sim = simulation::<1>(&control)?;
            let wall = advance(&mut sim, t_end(&control))?;
            let idx = target(&sim);
            let (_, speed) = layer_beyond(&sim, &idx, plane.unwrap_or(FLYER + FLYER));
            let rb = RowBuilder {
                case: "spall",
                resolution: format!("dx={:.1}um, no damage", dx * 1e6),
                sim: &sim,
                wall_s: wall,
            };
            let ratio = speed / FREE_SURFACE_SPEED;
            rows.push(rb.row("control_layer_speed_over_2up", ratio, 0.5, ratio <= 0.5));
        }
    }
    Ok(rows)
}

/// The deck without its damage model.
fn remove_damage(f: f64) -> Result<crate::deck::Scene, ValidateError> {
    let text: String = DECK
        .lines()
        .filter(|l| !l.starts_with("damage ="))
        .collect::<Vec<_>>()
        .join("\n");
    Ok(scene_at(FILE, &text, f)?)
}
