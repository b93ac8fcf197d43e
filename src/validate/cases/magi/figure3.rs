//! `magi_figure3`, `magi_figure3_h13`: the tantalum cube through the first arm of the aluminium
//! L-frame at 60° obliquity (`decks/magi_figure3.toml`, h = 0.08333 cm ≈ 2 Δx, and
//! `decks/magi_figure3_h13.toml`, h = 1.3 Δx), checked at 20 µs against the paper's words:
//!
//! - **opening**: "a very large opening … approximately 7 times the initial projectile size":
//!   the largest gap between the x of the first arm's particles (by initial position) still
//!   within one thickness (0.5 cm) of the arm's mid-line y = 0; tolerance 4–10 cm;
//! - **splash**: "a large splash of material moving upward and away from the structure": the
//!   mass of projectile and frame particles above the arm (y > 0.25 cm) moving upward, over the
//!   projectile's mass; must be at least [`SPLASH_MIN`];
//! - **debris cloud**: "a debris cloud expanding towards the other arm … most of the mass … in
//!   the part of the cloud that is about to impact the second arm": of the mass below the arm
//!   (y < −0.25 cm, left of the second arm), the fraction moving towards the second arm
//!   (v_x > 0); must be above one half; its mass over the projectile's is reported.
//!
//! Paper's CPU time: the paper gives about 1 CPU-hour per 10 µs on a 1-megaflop machine for
//! "these calculations" (Figures 3 and 4), so 2 hours for Figure 3's 20 µs.

use super::{largest_gap, quick_h13, resolution, run_sampled, scene, tag_by_initial, tagged_mass};
use crate::validate::{Level, Row, ValidateError};

const DECK: &str = include_str!("../../../../decks/magi_figure3.toml");
const FILE: &str = "decks/magi_figure3.toml";
const DECK_H13: &str = include_str!("../../../../decks/magi_figure3_h13.toml");
const FILE_H13: &str = "decks/magi_figure3_h13.toml";
/// Accepted width of the opening, m (the paper: about 7 projectile sizes of 1 cm).
pub const OPENING_RANGE: (f64, f64) = (0.04, 0.10);
/// Least upward splash mass over the projectile mass.
pub const SPLASH_MIN: f64 = 0.01;
/// Quick runs ([`quick_h13`]): to the full 20 µs.
const QUICK: f64 = 20e-6;
/// Paper's CPU time for 20 µs, s.
pub const PAPER_CPU_S: f64 = 7200.0;

/// The Figure 3 checks on the paper's deck.
pub fn run(level: Level) -> Result<Vec<Row>, ValidateError> {
    run_deck("magi_figure3", FILE, DECK, level)
}

/// The Figure 3 checks at h = 1.3 Δx (quick: spacing × 4 to the full 20 µs, which runs clean).
pub fn run_h13(level: Level) -> Result<Vec<Row>, ValidateError> {
    run_deck("magi_figure3_h13", FILE_H13, DECK_H13, level)
}

fn run_deck(case: &str, file: &str, text: &str, level: Level) -> Result<Vec<Row>, ValidateError> {
    let sc = match (level, file == FILE_H13) {
        (Level::Full, _) => scene(file, text, 1.0, None)?,
        (Level::Quick, false) => quick_h13(file, text, 4.0, QUICK)?,
        (Level::Quick, true) => scene(file, text, 4.0, None)?,
    };
    let (arm_y, arm_end) = (0.0025, 0.0825);
    let mut arm = Vec::new();
    let mut projectile = Vec::new();
    let run = run_sampled(&sc, sc.end_time(), |sim| {
        if sim.step == 0 {
            arm = tag_by_initial(sim, |b, x| b == 1 && x[1] > -arm_y - 1e-4 && x[0] < arm_end);
            projectile = tag_by_initial(sim, |b, _| b == 0);
        }
    })?;
    let mut rows = run.common_rows(case, level, PAPER_CPU_S);
    if level == Level::Quick {
        return Ok(rows);
    }
    let (sim, res) = (&run.sim, resolution(level));
    let p = &sim.particles;
    let m_proj = tagged_mass(sim, &projectile);
    let opening = largest_gap(
        (0..p.len())
            .filter(|&i| arm[p.id[i] as usize] && p.x[i][1].abs() <= 0.005)
            .map(|i| p.x[i][0])
            .collect(),
    );
    let splash: f64 = (0..p.len())
        .filter(|&i| p.x[i][1] > arm_y && p.v[i][1] > 0.0)
        .map(|i| p.m[i])
        .sum();
    let below: Vec<usize> = (0..p.len())
        .filter(|&i| p.x[i][1] < -arm_y && p.x[i][0] < arm_end && !is_second_arm(sim, &arm, i))
        .collect();
    let m_below: f64 = below.iter().map(|&i| p.m[i]).sum();
    let m_towards: f64 = below
        .iter()
        .filter(|&&i| p.v[i][0] > 0.0)
        .map(|&i| p.m[i])
        .sum();
    let (lo, hi) = OPENING_RANGE;
    rows.push(run.row(
        case,
        res,
        "opening_width_cm",
        opening * 100.0,
        hi * 100.0,
        opening >= lo && opening <= hi,
    ));
    rows.push(run.row(
        case,
        res,
        "splash_up_mass_over_projectile",
        splash / m_proj,
        SPLASH_MIN,
        splash / m_proj >= SPLASH_MIN,
    ));
    rows.push(run.row(
        case,
        res,
        "debris_below_mass_over_projectile",
        m_below / m_proj,
        f64::INFINITY,
        true,
    ));
    let frac = m_towards / m_below;
    rows.push(run.row(
        case,
        res,
        "debris_below_frac_towards_arm2",
        frac,
        0.5,
        frac > 0.5,
    ));
    Ok(rows)
}

/// Whether slot `i` is a frame particle of the second arm (not of the first): those stay below
/// the first arm from the start and are not debris.
fn is_second_arm(sim: &crate::sim::Simulation<2>, arm: &[bool], i: usize) -> bool {
    let p = &sim.particles;
    p.body[i] == 1 && !arm[p.id[i] as usize] && p.x[i][0] > 0.08
}
