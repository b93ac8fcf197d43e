//! `rubber_rings`: two elastic rings colliding at 2 × 0.059 c0 (Gray, Monaghan & Swift 2001;
//! set-up of pypr/pysph `pysph/examples/solid_mech/rings.py`, c0 = √(K/ρ0)).
//!
//! The rings are two bodies in frictionless contact (`sph.body_contact`, `sph::solid`): with the
//! continuum treatment the contact line carried tension, the rings stuck at Δx = 1 mm and two
//! particles were torn out. With artificial stress the rings must bounce and separate (each ring's mean velocity has
//! reversed and no pair of particles of different rings is within 2h), each still one body (no
//! particle farther than 2h from all others of its ring; the number of connected pieces found
//! by friends-of-friends with link 2h is reported), with the total energy within 1 %. Without
//! artificial stress (middle resolution) the number of pieces the rings break into is reported,
//! not asserted: SPH's tensile instability.

use super::RowBuilder;
use crate::coupling::{find_fragments, FragmentOptions};
use crate::sim::Simulation;
use crate::validate::{advance, coarse_only, scene_with, simulation, Level, Row, ValidateError};

const DECK: &str = include_str!("../../../validation/rubber_rings/deck.toml");
const FILE: &str = "validation/rubber_rings/deck.toml";
/// Relative tolerance of the total energy.
pub const ENERGY_TOLERANCE: f64 = 0.01;

/// (pieces of ring 0, pieces of ring 1, mean x-velocity of ring 0, closest approach / 2h,
/// particles farther than 2h from all others of their ring).
fn rings(sim: &Simulation<2>) -> (usize, usize, f64, f64, usize) {
    let p = &sim.particles;
    let mut pieces = [0usize; 2];
    let mut vx = 0.0;
    let mut m0 = 0.0;
    for ring in 0..2u32 {
        let idx: Vec<usize> = (0..p.len()).filter(|&i| p.body[i] == ring).collect();
        let x: Vec<_> = idx.iter().map(|&i| p.x[i]).collect();
        let m: Vec<f64> = idx.iter().map(|&i| p.m[i]).collect();
        // Link length 2h: b · s with s = (m/ρ)^(1/2); use ρ = ρ0 = the lattice density so s = Δx.
        let rho0 = vec![1.0; idx.len()];
        let h = p.h[idx[0]];
        let dx = m[0].sqrt();
        let opt = FragmentOptions {
            link_factor: 2.0 * h / dx,
            min_density_fraction: 0.0,
            damage_threshold: 1.0,
        };
        pieces[ring as usize] = find_fragments(&x, &m, &rho0, &rho0, None, &opt)
            .map(|f| f.count)
            .unwrap_or(usize::MAX);
        if ring == 0 {
            for &i in &idx {
                vx += p.m[i] * p.v[i][0];
                m0 += p.m[i];
            }
        }
    }
    let (a, b): (Vec<usize>, Vec<usize>) = (0..p.len()).partition(|&i| p.body[i] == 0);
    let mut closest = f64::MAX;
    for &i in &a {
        for &j in &b {
            closest = closest.min((p.x[i] - p.x[j]).norm() / (p.h[i] + p.h[j]));
        }
    }
    // Isolated particles: farther than 2h from every other particle of their ring.
    let isolated = |ring: &Vec<usize>| {
        ring.iter()
            .filter(|&&i| {
                !ring
                    .iter()
                    .any(|&j| j != i && (p.x[i] - p.x[j]).norm() < p.h[i] + p.h[j])
            })
            .count()
    };
    let lonely = isolated(&a) + isolated(&b);
    (pieces[0], pieces[1], vx / m0, closest, lonely)
}

/// The rows of one resolution (spacing × `f`), after the deck `edits`.
pub fn run_at(f: f64, edits: &[(&str, toml::Value)]) -> Result<Vec<Row>, ValidateError> {
    let mut rows = Vec::new();
    let scene = scene_with(FILE, DECK, f, edits)?;
    let mut sim = simulation::<2>(&scene)?;
    let e0 = sim.energy().total;
    let wall = advance(&mut sim, T_END)?;
    let (p0, p1, vx, closest, lonely) = rings(&sim);
    let de = (sim.energy().total - e0).abs() / e0;
    let rb = RowBuilder {
        case: "rubber_rings",
        resolution: format!("dx={:.1}mm", scene.body_spacing(0) * 1e3),
        sim: &sim,
        wall_s: wall,
    };
    rows.push(rb.row("isolated_particles", lonely as f64, 0.0, lonely == 0));
    rows.push(rb.row(
        "pieces_per_ring_max",
        p0.max(p1) as f64,
        f64::INFINITY,
        true,
    ));
    rows.push(rb.row("left_ring_vx_after_bounce_m_s", vx, 0.0, vx < 0.0));
    rows.push(rb.row("closest_approach_over_2h", closest, 1.0, closest > 1.0));
    rows.push(rb.row(
        "energy_rel_err",
        de,
        ENERGY_TOLERANCE,
        de <= ENERGY_TOLERANCE,
    ));
    Ok(rows)
}

/// End time, s: after the bounce, long enough for the rings to part.
const T_END: f64 = 4e-4;

pub fn run(level: Level) -> Result<Vec<Row>, ValidateError> {
    let t_end = T_END;
    let mut rows = Vec::new();
    let fs = coarse_only(level);
    for &f in fs {
        rows.extend(run_at(f, &[])?);
    }
    // Without artificial stress: the known fracture, reported.
    let f = fs[fs.len() / 2];
    let value_scene = scene_with(FILE, DECK, f, &[])?;
    let mut opts = value_scene.sph_options();
    opts.solid.artificial_stress = None;
    let p = value_scene.particles::<2>()?;
    let mut sim = Simulation::new(p, value_scene.materials.clone(), opts)?;
    let wall = advance(&mut sim, t_end)?;
    let (p0, p1, _, _, _) = rings(&sim);
    let rb = RowBuilder {
        case: "rubber_rings",
        resolution: format!("dx={:.1}mm/no_AS", value_scene.body_spacing(0) * 1e3),
        sim: &sim,
        wall_s: wall,
    };
    rows.push(rb.row(
        "pieces_without_artificial_stress",
        (p0 + p1) as f64,
        f64::INFINITY,
        true,
    ));
    Ok(rows)
}
