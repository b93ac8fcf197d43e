//! `flyer_plate`: 1D symmetric plate impact with the Mie–Grüneisen EOS, against the
//! Rankine–Hugoniot state of the same linear Us–up Hugoniot
//! (symmetric impacts at 1 and 6.7 km/s; Meyers 1994, Dynamic Behavior of Materials, ch. 4).
//!
//! Two 1 cm plates of one material meet at x = 0 with velocities ±V/2, so the contact is at rest
//! and up = V/2. Metrics, in the right plate: the shock speed Us from the half-pressure crossing
//! at t = 0.4 µs and 0.8 µs (lab speed + up), and the mean pressure of the shocked plateau
//! (0.25–0.75 of the shocked length) at 0.8 µs. Tolerance 1 % each.

use super::{sorted_by_x, RowBuilder};
use crate::material::eos::Eos;
use crate::sim::Simulation;
use crate::validate::exact::hugoniot::{symmetric_impact, LinearHugoniot};
use crate::validate::{advance, factors, scene_with, simulation, Level, Row, ValidateError};

const DECK: &str = include_str!("../../../validation/flyer_plate/deck.toml");
const FILE: &str = "validation/flyer_plate/deck.toml";
/// Relative tolerance of shock speed and shocked pressure (issue: within 1 %).
pub const TOLERANCE: f64 = 0.01;

/// Lab position of the half-pressure crossing in the right plate.
fn shock_position(sim: &Simulation<1>, p_half: f64) -> f64 {
    let p = &sim.particles;
    let idx: Vec<usize> = sorted_by_x(sim)
        .into_iter()
        .filter(|&i| p.x[i][0] > 0.0)
        .collect();
    let mut last = 0.0;
    for w in idx.windows(2) {
        let (a, b) = (w[0], w[1]);
        if p.p[a] >= p_half && p.p[b] < p_half {
            let f = (p.p[a] - p_half) / (p.p[a] - p.p[b]);
            last = p.x[a][0] + f * (p.x[b][0] - p.x[a][0]);
        }
    }
    last
}

pub fn run(level: Level) -> Result<Vec<Row>, ValidateError> {
    let mut rows = Vec::new();
    for (label, material, v) in [
        ("al2024_1kmps", "al2024", 1000.0),
        ("al2024_6.7kmps", "al2024", 6700.0),
        ("ta_1kmps", "tantalum", 1000.0),
    ] {
        let up = 0.5 * v;
        let edits = [
            ("materials.plate.base", toml::Value::String(material.into())),
            (
                "bodies[0].velocity.vector",
                toml::Value::Array(vec![(-up).into()]),
            ),
        ];
        for &f in factors(level) {
            let scene = scene_with(FILE, DECK, f, &edits)?;
            let Eos::MieGruneisen(g) = &scene.materials[0].eos else {
                continue;
            };
            let exact = symmetric_impact(
                &LinearHugoniot {
                    rho0: g.rho0,
                    c0: g.c0,
                    s: g.s,
                },
                v,
            );
            let mut sim = simulation::<1>(&scene)?;
            let (t1, t2) = (0.4e-6, 0.8e-6);
            let mut wall = advance(&mut sim, t1)?;
            let x1 = shock_position(&sim, 0.5 * exact.p);
            wall += advance(&mut sim, t2)?;
            let x2 = shock_position(&sim, 0.5 * exact.p);
            let us = (x2 - x1) / (t2 - t1) + up;
            let p = &sim.particles;
            let plateau: Vec<usize> = (0..p.len())
                .filter(|&i| (0.25 * x2..=0.75 * x2).contains(&p.x[i][0]))
                .collect();
            let p_mean = plateau.iter().map(|&i| p.p[i]).sum::<f64>() / plateau.len().max(1) as f64;
            let us_err = (us - exact.us).abs() / exact.us;
            let p_err = (p_mean - exact.p).abs() / exact.p;
            let rb = RowBuilder {
                case: "flyer_plate",
                resolution: format!("{label}/n={}", p.len()),
                sim: &sim,
                wall_s: wall,
            };
            rows.push(rb.row(
                "shock_speed_rel_err",
                us_err,
                TOLERANCE,
                us_err <= TOLERANCE,
            ));
            rows.push(rb.row(
                "shock_pressure_rel_err",
                p_err,
                TOLERANCE,
                p_err <= TOLERANCE,
            ));
        }
    }
    Ok(rows)
}
