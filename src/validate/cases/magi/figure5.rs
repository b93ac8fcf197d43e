//! `magi_figure5`: the CCl4-filled steel pellet through an aluminium plate and two steel plates
//! at 2 km/s (the caption's speed; the text says 1.6 km/s) and 60° obliquity, Δx = h
//! (`decks/magi_figure5.toml`, no failure model, as the paper; `decks/magi_figure5_damage.toml`,
//! Johnson–Cook failure on the steel). Checked:
//!
//! - **aluminium perforated and set in motion**: at 647 µs at least [`AL_TORN_MIN`] of the
//!   aluminium plate's mass is off its largest friends-of-friends fragment
//!   ([`crate::coupling::fragments`], default link factor), and at least half the pellet's mass
//!   (casing and liquid) lies more than 1 cm below the plate's mean height; at 180 µs ("the lower
//!   aluminium plate which was set in motion") at least half the plate's mass moves faster than
//!   [`super::MOTION_SPEED`];
//! - **plug of the thick plate** ("an obvious key feature … the plug of steel plate seen in
//!   Figure 5d"): at 647 µs, among the friends-of-friends fragments of the thick plate's own
//!   particles (with the damage model, failed particles link to nobody), a fragment other than
//!   the largest, of at least [`PLUG_MIN_FRAC`] of the plate's mass, whose mean velocity differs
//!   from the largest fragment's by more than 50 m/s. Reported: the heaviest such fragment's
//!   mass fraction and relative speed; when there is none, a mass fraction of 0 and the
//!   relative speed of the fastest other piece of at least [`PLUG_MIN_FRAC`] (NaN when the plate
//!   is one piece), and both rows fail.
//!
//! Paper's CPU time: 2 hours on the CRAY-2. The project's target for this deck, under 30 s on
//! 2 cores, is reported as its own row.

use super::{resolution, run_sampled, scene, tag_by_initial, MOTION_SPEED};
use crate::coupling::fragments::{find_fragments, FragmentOptions};
use crate::sim::Simulation;
use crate::sph::Vector;
use crate::validate::{Level, Row, ValidateError};

pub(super) const DECK: &str = include_str!("../../../../decks/magi_figure5.toml");
pub(super) const FILE: &str = "decks/magi_figure5.toml";
pub(super) const DECK_DAMAGE: &str = include_str!("../../../../decks/magi_figure5_damage.toml");
pub(super) const FILE_DAMAGE: &str = "decks/magi_figure5_damage.toml";
/// Least mass fraction of the aluminium plate torn off its largest piece.
pub const AL_TORN_MIN: f64 = 0.05;
/// Least mass of a plug, as a fraction of the thick plate.
pub const PLUG_MIN_FRAC: f64 = 0.01;
/// Paper's CPU time, s.
pub const PAPER_CPU_S: f64 = 7200.0;
/// The project's wall-time target on 2 cores, s.
pub const WALL_TARGET_S: f64 = 30.0;
/// Quick runs: the deck's spacing (at × 2 the aluminium plate is one particle thick and its
/// particles run into the steel plate's: the time step collapses at 61 µs), to 20 µs.
const QUICK: (f64, f64) = (1.0, 20e-6);

/// The Figure 5 checks, without and with the damage model.
pub fn run(level: Level) -> Result<Vec<Row>, ValidateError> {
    let mut rows = run_deck("magi_figure5", FILE, DECK, level)?;
    rows.extend(run_deck(
        "magi_figure5_damage",
        FILE_DAMAGE,
        DECK_DAMAGE,
        level,
    )?);
    Ok(rows)
}

fn run_deck(case: &str, file: &str, text: &str, level: Level) -> Result<Vec<Row>, ValidateError> {
    let sc = match level {
        Level::Full => scene(file, text, 1.0, None)?,
        Level::Quick => scene(file, text, QUICK.0, Some(QUICK.1))?,
    };
    let (mut al, mut pellet, mut thick) = (Vec::new(), Vec::new(), Vec::new());
    let mut al_moving = f64::NAN;
    let run = run_sampled(&sc, 180e-6, |sim| {
        if sim.step == 0 {
            pellet = tag_by_initial(sim, |b, _| b == 0);
            al = tag_by_initial(sim, |b, _| b == 1);
            thick = tag_by_initial(sim, |b, _| b == 3);
        } else if al_moving.is_nan() {
            let p = &sim.particles;
            let (mut all, mut moving) = (0.0, 0.0);
            for i in (0..p.len()).filter(|&i| al[p.id[i] as usize]) {
                all += p.m[i];
                if p.v[i].norm() > MOTION_SPEED {
                    moving += p.m[i];
                }
            }
            al_moving = moving / all;
        }
    })?;
    let mut rows = run.common_rows(case, level, PAPER_CPU_S);
    let res = resolution(level);
    if level == Level::Quick {
        return Ok(rows);
    }
    rows.push(run.row(
        case,
        res,
        "wall_s_vs_issue_target_s",
        run.wall_s,
        WALL_TARGET_S,
        run.wall_s <= WALL_TARGET_S,
    ));
    let sim = &run.sim;
    let al_pieces = pieces(sim, &al);
    let torn = 1.0
        - al_pieces.first().map_or(0.0, |f| f.mass) / al_pieces.iter().map(|f| f.mass).sum::<f64>();
    let p = &sim.particles;
    let (mut y_al, mut m_al) = (0.0, 0.0);
    for i in (0..p.len()).filter(|&i| al[p.id[i] as usize]) {
        y_al += p.m[i] * p.x[i][1];
        m_al += p.m[i];
    }
    y_al /= m_al;
    let (mut below, mut m_pellet) = (0.0, 0.0);
    for i in (0..p.len()).filter(|&i| pellet[p.id[i] as usize]) {
        m_pellet += p.m[i];
        if p.x[i][1] < y_al - 0.01 {
            below += p.m[i];
        }
    }
    rows.push(run.row(
        case,
        res,
        "al_torn_mass_frac",
        torn,
        AL_TORN_MIN,
        torn >= AL_TORN_MIN,
    ));
    rows.push(run.row(
        case,
        res,
        "pellet_mass_frac_past_al",
        below / m_pellet,
        0.5,
        below / m_pellet >= 0.5,
    ));
    rows.push(run.row(
        case,
        res,
        "al_moving_mass_frac_180us",
        al_moving,
        0.5,
        al_moving >= 0.5,
    ));
    let (frac, speed) = plug(sim, &thick);
    rows.push(run.row(
        case,
        res,
        "thick_plate_plug_mass_frac",
        frac,
        PLUG_MIN_FRAC,
        frac >= PLUG_MIN_FRAC,
    ));
    rows.push(run.row(
        case,
        res,
        "thick_plate_plug_rel_speed_m_s",
        speed,
        MOTION_SPEED,
        speed > MOTION_SPEED,
    ));
    Ok(rows)
}

/// The plug of the thick plate (the particles whose id is tagged): the mass fraction and the
/// speed relative to the largest piece of the heaviest other piece of at least
/// [`PLUG_MIN_FRAC`] moving faster than [`MOTION_SPEED`] relative to it; when there is none, a
/// fraction of 0 and the speed of the fastest other piece of at least [`PLUG_MIN_FRAC`] (NaN
/// when the plate is one piece).
pub(super) fn plug(sim: &Simulation<2>, thick: &[bool]) -> (f64, f64) {
    let plate = pieces(sim, thick);
    let m_plate: f64 = plate.iter().map(|f| f.mass).sum();
    // (mass fraction, speed relative to the largest piece) of every other piece of PLUG_MIN_FRAC
    // or more, heaviest first.
    let others: Vec<(f64, f64)> = plate.first().map_or(Vec::new(), |main| {
        plate
            .iter()
            .skip(1)
            .filter(|f| f.mass >= PLUG_MIN_FRAC * m_plate)
            .map(|f| (f.mass / m_plate, (f.velocity - main.velocity).norm()))
            .collect()
    });
    let plug = others.iter().find(|&&(_, v)| v > MOTION_SPEED);
    let frac = plug.map_or(0.0, |&(m, _)| m);
    // The plug's speed, or the fastest other piece's when none moves fast enough (NaN when the
    // plate is one piece).
    let speed = plug
        .or_else(|| others.iter().max_by(|a, b| a.1.total_cmp(&b.1)))
        .map_or(f64::NAN, |&(_, v)| v);
    (frac, speed)
}

/// A friends-of-friends piece of a tagged particle group.
struct Piece {
    mass: f64,
    velocity: Vector<2>,
}

/// The pieces of the particles whose id is tagged, heaviest first (failed particles, with a
/// damage model, are pieces of their own).
fn pieces(sim: &Simulation<2>, tag: &[bool]) -> Vec<Piece> {
    let p = &sim.particles;
    let idx: Vec<usize> = (0..p.len()).filter(|&i| tag[p.id[i] as usize]).collect();
    let x: Vec<Vector<2>> = idx.iter().map(|&i| p.x[i]).collect();
    let m: Vec<f64> = idx.iter().map(|&i| p.m[i]).collect();
    let rho: Vec<f64> = idx.iter().map(|&i| p.rho[i]).collect();
    let rho0: Vec<f64> = idx
        .iter()
        .map(|&i| sim.materials[p.material[i] as usize].rho0)
        .collect();
    let damage: Option<Vec<f64>> = p
        .stress
        .as_ref()
        .filter(|_| sim.has_damage())
        .map(|st| idx.iter().map(|&i| st.damage[i]).collect());
    let Ok(f) = find_fragments(
        &x,
        &m,
        &rho,
        &rho0,
        damage.as_deref(),
        &FragmentOptions::default(),
    ) else {
        return Vec::new();
    };
    let mut out: Vec<Piece> = (0..f.count)
        .map(|_| Piece {
            mass: 0.0,
            velocity: Vector::<2>::zeros(),
        })
        .collect();
    for (k, &i) in idx.iter().enumerate() {
        let piece = &mut out[f.label[k] as usize];
        piece.mass += p.m[i];
        piece.velocity += p.v[i] * p.m[i];
    }
    for piece in &mut out {
        piece.velocity /= piece.mass;
    }
    out
}
