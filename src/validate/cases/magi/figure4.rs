//! `magi_figure4`: the Figure 3 cube onto the aluminium A-frame (`decks/magi_figure4.toml`:
//! first member along y = 0, upper panel along y = 5 cm, joined by a strut and a side arm, and
//! an outside panel beyond the side arm). The paper: "the debris cloud, resulting from the
//! impact upon one member … is seen impacting other structural elements. Severe damage is seen on
//! the upper panel … a secondary debris cloud has been produced".
//!
//! Sampled every [`SAMPLE_S`]:
//! - **debris arrival**: the first time a projectile or first-member particle is within 2h of
//!   the upper panel's lower face (y > 4.75 cm − 2h) inside the panel's span (−7.5 < x < 8 cm);
//! - **panel in motion**: the first time at least [`MOVING_COUNT`] upper-panel particles move
//!   faster than [`super::MOTION_SPEED`] (50 m/s);
//!
//! both must come before 30 µs, and the motion no earlier than the arrival less one sample
//! (the panel is set moving by the debris, not by the wave through the strut). Reported at
//! 30 µs: the mass fraction of the upper panel faster than 50 m/s (the secondary debris) and the
//! number of outside-panel particles faster than 50 m/s. Paper's CPU time: about 1 hour per
//! 10 µs on a 1-megaflop machine, 3 hours for 30 µs.

use super::{quick_h13, resolution, run_sampled, scene, tag_by_initial, MOTION_SPEED};
use crate::validate::{Level, Row, ValidateError};

const DECK: &str = include_str!("../../../../decks/magi_figure4.toml");
const FILE: &str = "decks/magi_figure4.toml";
/// Sampling interval of the arrival and motion times, s.
pub const SAMPLE_S: f64 = 0.5e-6;
/// Upper-panel particles that must exceed the motion speed for the panel to count as moving.
pub const MOVING_COUNT: usize = 10;
/// Quick runs ([`quick_h13`], spacing × 2: at × 4 the cube meets a first member 3 particles
/// thick whose lattice rows sit off-centre, and the run blows up at 0.8 µs): to 3 µs.
const QUICK: f64 = 3e-6;
/// Paper's CPU time for 30 µs, s.
pub const PAPER_CPU_S: f64 = 10800.0;
/// The time by which debris must reach and move the upper panel, s.
pub const DEADLINE_S: f64 = 30e-6;

/// The Figure 4 checks.
pub fn run(level: Level) -> Result<Vec<Row>, ValidateError> {
    let case = "magi_figure4";
    let sc = match level {
        Level::Full => scene(FILE, DECK, 1.0, None)?,
        Level::Quick => quick_h13(FILE, DECK, 2.0, QUICK)?,
    };
    let h = sc.body_h(1);
    let (x_lo, x_hi, face) = (-0.075, 0.08, 0.0475 - 2.0 * h);
    let (mut upper, mut outside, mut debris) = (Vec::new(), Vec::new(), Vec::new());
    let (mut arrival, mut motion) = (f64::NAN, f64::NAN);
    let run = run_sampled(&sc, SAMPLE_S, |sim| {
        if sim.step == 0 {
            upper = tag_by_initial(sim, |b, x| b == 1 && x[1] > 0.045 && x[0] > x_lo);
            outside = tag_by_initial(sim, |b, _| b == 2);
            debris = tag_by_initial(sim, |b, x| {
                b == 0 || (b == 1 && x[1].abs() < 0.003 && x[0] < 0.0825)
            });
            return;
        }
        let p = &sim.particles;
        if arrival.is_nan()
            && (0..p.len()).any(|i| {
                debris[p.id[i] as usize] && p.x[i][1] > face && p.x[i][0] > x_lo && p.x[i][0] < x_hi
            })
        {
            arrival = sim.time;
        }
        if motion.is_nan()
            && (0..p.len())
                .filter(|&i| upper[p.id[i] as usize] && p.v[i].norm() > MOTION_SPEED)
                .count()
                >= MOVING_COUNT
        {
            motion = sim.time;
        }
    })?;
    let mut rows = run.common_rows(case, level, PAPER_CPU_S);
    if level == Level::Quick {
        return Ok(rows);
    }
    let (sim, res) = (&run.sim, resolution(level));
    let p = &sim.particles;
    let (mut m_upper, mut m_moving, mut n_outside) = (0.0, 0.0, 0usize);
    for i in 0..p.len() {
        let id = p.id[i] as usize;
        let moving = p.v[i].norm() > MOTION_SPEED;
        if upper[id] {
            m_upper += p.m[i];
            if moving {
                m_moving += p.m[i];
            }
        }
        if outside[id] && moving {
            n_outside += 1;
        }
    }
    let us = 1e6;
    rows.push(run.row(
        case,
        res,
        "debris_reaches_upper_panel_us",
        arrival * us,
        DEADLINE_S * us,
        arrival < DEADLINE_S,
    ));
    rows.push(run.row(
        case,
        res,
        "upper_panel_in_motion_us",
        motion * us,
        DEADLINE_S * us,
        motion < DEADLINE_S && motion >= arrival - SAMPLE_S,
    ));
    rows.push(run.row(
        case,
        res,
        "upper_panel_moving_mass_frac",
        m_moving / m_upper,
        f64::INFINITY,
        true,
    ));
    rows.push(run.row(
        case,
        res,
        "outside_panel_moving_particles",
        n_outside as f64,
        f64::INFINITY,
        true,
    ));
    Ok(rows)
}
