//! `taylor_bar`: the copper Taylor impact in 3D, 227 m/s onto a rigid wall (mirror symmetry),
//! against the final length of the Ansys Taylor-bar benchmark (`tecmetalbarprobdesc.html`,
//! `tecmetalbarresults.html`; material of Xiangyu-Hu/SPHinXsys `taylor_bar.h`): 21.4 mm, an
//! unverified recollection, the nearest we have to a measured value for this bilinear copper.
//! The final foot radius is reported.
//!
//! Lengths are lattice extents: (max z − min z) + Δx of the rod's particles, so the initial
//! rod measures exactly L0. Tolerance 3 % at the finest resolution (coarser rows report).
//!
//! Also the 2D plane-strain bar of PySPH's examples (pypr/pysph
//! `pysph/examples/solid_mech/taylor_bar.py`, `validation/taylor_bar/pysph_2d.toml`): its final
//! length and foot half-width are reported (no reference value exists), at the reference spacing and twice
//! and four times coarser.

use super::RowBuilder;
use crate::validate::{advance, coarse_only, scene_at, simulation, Level, Row, ValidateError};

const DECK: &str = include_str!("../../../validation/taylor_bar/deck.toml");
const FILE: &str = "validation/taylor_bar/deck.toml";
const DECK_2D: &str = include_str!("../../../validation/taylor_bar/pysph_2d.toml");
const FILE_2D: &str = "validation/taylor_bar/pysph_2d.toml";
/// Final length of the reference, m.
pub const FINAL_LENGTH: f64 = 0.0214;
/// Relative tolerance of the final length (issue: within 3 %).
pub const LENGTH_TOLERANCE: f64 = 0.03;

/// Length and foot radius of the rod (body 0), whose axis is the last coordinate: the lattice
/// extent (max − min) + Δx along the axis, and the largest distance from the axis of the
/// particles within one spacing of the wall, + Δx/2 (in 2D the foot's half-width).
pub(super) fn rod_shape<const D: usize>(sim: &crate::sim::Simulation<D>, dx: f64) -> (f64, f64) {
    let p = &sim.particles;
    let axis = D - 1;
    let rod: Vec<usize> = (0..p.len()).filter(|&i| p.body[i] == 0).collect();
    let top = rod
        .iter()
        .map(|&i| p.x[i][axis])
        .fold(f64::NEG_INFINITY, f64::max);
    let bottom = rod
        .iter()
        .map(|&i| p.x[i][axis])
        .fold(f64::INFINITY, f64::min);
    let foot = rod
        .iter()
        .filter(|&&i| p.x[i][axis] - bottom < dx)
        .map(|&i| (0..axis).map(|k| p.x[i][k].powi(2)).sum::<f64>().sqrt())
        .fold(0.0, f64::max);
    (top - bottom + dx, foot + 0.5 * dx)
}

pub fn run(level: Level) -> Result<Vec<Row>, ValidateError> {
    let mut rows = Vec::new();
    let fs = coarse_only(level);
    for (k, &f) in fs.iter().enumerate() {
        let scene = scene_at(FILE, DECK, f)?;
        let dx = scene.body_spacing(0);
        let mut sim = simulation::<3>(&scene)?;
        let wall = advance(&mut sim, scene.end_time())?;
        let (length, foot) = rod_shape(&sim, dx);
        let err = (length - FINAL_LENGTH).abs() / FINAL_LENGTH;
        let finest = k + 1 == fs.len() && level == Level::Full;
        let rb = RowBuilder {
            case: "taylor_bar",
            resolution: format!("R0/dx={:.0}", 0.0032 / dx),
            sim: &sim,
            wall_s: wall,
        };
        let tol = if finest {
            LENGTH_TOLERANCE
        } else {
            f64::INFINITY
        };
        rows.push(rb.row("final_length_rel_err", err, tol, err <= tol));
        rows.push(rb.row("final_length_mm", length * 1e3, f64::INFINITY, true));
        rows.push(rb.row("foot_radius_mm", foot * 1e3, f64::INFINITY, true));
    }
    Ok(rows)
}

/// The PySPH 2D bar: final length and foot half-width, reported.
pub fn run_2d(level: Level) -> Result<Vec<Row>, ValidateError> {
    let mut rows = Vec::new();
    for &f in coarse_only(level) {
        let scene = scene_at(FILE_2D, DECK_2D, f)?;
        let dx = scene.body_spacing(0);
        let mut sim = simulation::<2>(&scene)?;
        let wall = advance(&mut sim, scene.end_time())?;
        let (length, foot) = rod_shape(&sim, dx);
        let rb = RowBuilder {
            case: "taylor_bar_2d",
            resolution: format!("W_over_dx={:.0}", 0.0076 / dx),
            sim: &sim,
            wall_s: wall,
        };
        let shortened = length < 0.0254;
        rows.push(rb.row("final_length_mm", length * 1e3, f64::INFINITY, shortened));
        rows.push(rb.row(
            "foot_half_width_mm",
            foot * 1e3,
            f64::INFINITY,
            foot > 0.0038,
        ));
    }
    Ok(rows)
}
