//! The `handover` group of `breakup validate` (`validation/handover/README.md`): a deck run
//! hybrid (its `[handover]`: debris frozen into rigid bodies between impacts) beside the same
//! deck run all-SPH (the table removed), compared on what the second impact did.
//!
//! - `handover_two_plates` (`decks/two_plates_hybrid.toml`): a 7 km/s Al disc through a 1 mm
//!   bumper; the rear plate, 40 cm wide (wider than the debris footprint), stands 50 cm
//!   behind. Compared at the end time, over every particle (frozen ones at their bodies'
//!   poses):
//!   1. SPH particle-steps, all-SPH / hybrid (issue: ≥ 20) and wall time (hybrid must be less);
//!   2. rear-plate mass set moving faster than [`MOVING_SPEED`] (at any sample, the first
//!      step after every [`SAMPLE_S`]: the plate rings, so the set moving at one instant flickers):
//!      |hybrid − SPH| / SPH ≤ 20 %;
//!   3. rear-plate opening (largest gap along x of rear-plate particles within its thickness
//!      band, as for MAGI Figure 3), ≤ 15 %; reported as 0 when the plate is not perforated,
//!      which fails the row unless both runs agree on that;
//!   4. fragments of at least [`RESOLVED`] particles (friends-of-friends), ≤ 20 %;
//!   5. the hybrid ledger's largest drift of mass and momentum (≤ 1e-10) and of angular
//!      momentum (≤ 1e-3, the SPH solver's own; the all-SPH run's beside it).
//!
//! The quick level (CI) runs the same scene with an 8 cm rear plate 20 cm behind the bumper,
//! 0.4 mm spacing and an end time scaled to the shorter flight (35 µs).

use crate::coupling::fragments::{find_fragments, FragmentOptions};
use crate::deck::{self, Scene};
use crate::driver::{Run, RunOptions};
use crate::sph::Particles;
use crate::validate::{Level, Row, ValidateError};
use std::path::Path;

const DECK: &str = include_str!("../../../decks/two_plates_hybrid.toml");
const FILE: &str = "decks/two_plates_hybrid.toml";
/// Rear-plate particles faster than this count as set moving, m/s (issue).
pub const MOVING_SPEED: f64 = 10.0;
/// Sampling interval of the rear plate's moving set, s.
pub const SAMPLE_S: f64 = 0.25e-6;
/// Fragments of at least this many particles count as resolved debris (the report's limit).
pub const RESOLVED: usize = 5;
/// Tolerances (issue).
pub const STEPS_RATIO: f64 = 20.0;
/// The quick level's ratio (a 20 cm flight instead of 50 cm, 8 cm of rear plate).
pub const QUICK_STEPS_RATIO: f64 = 3.0;
/// Relative tolerance of the rear plate's moving mass.
pub const MOVING_TOLERANCE: f64 = 0.20;
/// Relative tolerance of the rear plate's opening.
pub const OPENING_TOLERANCE: f64 = 0.15;
/// Relative tolerance of the resolved fragment count.
pub const COUNT_TOLERANCE: f64 = 0.20;
/// Largest ledger drift of mass and momentum (the SPH pair forces and the handover conserve
/// both to round-off).
pub const DRIFT_TOLERANCE: f64 = 1e-10;
/// Largest ledger drift of angular momentum: the handover conserves it to round-off (tests),
/// the SPH solid pair loop with the corrected gradient does not exactly, so the run's drift
/// is the SPH one.
pub const ANGULAR_TOLERANCE: f64 = 1e-3;

/// What one run measured at its end.
#[derive(Clone, Debug)]
pub struct PlatesRun {
    /// Σ over SPH steps of the particles stepped.
    pub particle_steps: u64,
    /// SPH steps.
    pub steps: u64,
    /// Wall time, s.
    pub wall: f64,
    /// Rear-plate mass faster than [`MOVING_SPEED`], kg/m.
    pub moving_mass: f64,
    /// Rear-plate opening, m (0 when not perforated).
    pub opening: f64,
    /// Fragments of at least [`RESOLVED`] particles.
    pub fragments: usize,
    /// Largest of the ledger's mass and momentum drifts.
    pub drift: f64,
    /// The ledger's angular-momentum drift.
    pub angular_drift: f64,
    /// Freezes and wakes (hybrid only).
    pub freezes: u64,
    /// Wakes.
    pub wakes: u64,
    /// Particles at the end (all representations).
    pub particles: usize,
}

/// The two-plates scene: `quick` moves the rear plate to 20 cm and coarsens the lattice;
/// `hybrid = false` removes `[handover]`.
pub fn plates_scene(quick: bool, hybrid: bool) -> Result<Scene, ValidateError> {
    let path = Path::new(FILE);
    let mut v = deck::parse_value(path, DECK)?;
    let set = |v: &mut toml::Value, k: &str, x: toml::Value| {
        deck::set_key(v, k, x).map_err(|m| ValidateError::Rigid(format!("{k}: {m}")))
    };
    if quick {
        for b in 0..3 {
            set(&mut v, &format!("bodies[{b}].spacing"), "0.4 mm".into())?;
        }
        set(
            &mut v,
            "bodies[2].shape.min",
            toml::Value::Array(vec!["-4 cm".into(), "-20.3 cm".into()]),
        )?;
        set(
            &mut v,
            "bodies[2].shape.max",
            toml::Value::Array(vec!["4 cm".into(), "-20.0 cm".into()]),
        )?;
        set(&mut v, "simulation.end_time", "35 us".into())?;
    }
    if let Some(t) = v.as_table_mut() {
        t.remove("output");
        if !hybrid {
            t.remove("handover");
        }
    }
    Ok(deck::build_scene(path, deck::from_value(path, v)?)?)
}

/// Runs a two-plates scene to its end and measures it.
pub fn run_plates(scene: &Scene) -> Result<PlatesRun, ValidateError> {
    let end = scene.end_time();
    let (y_lo, y_hi) = match scene.body_shape(2) {
        crate::geometry::Shape::Box { min, max, .. } => (min[1], max[1]),
        _ => return Err(ValidateError::Rigid("rear plate is not a rectangle".into())),
    };
    // The all-SPH run keeps the conservation ledger too.
    let opts = RunOptions {
        ledger: true,
        ..Default::default()
    };
    let mut run = Run::<2>::start(scene, &opts)?;
    run.ledger_drift();
    // Rear-plate particles set moving: faster than MOVING_SPEED at any sample (the plate rings,
    // so the moving set at one instant flickers with the phase of its vibration).
    let mut moved = std::collections::BTreeSet::new();
    let mut next_sample = SAMPLE_S;
    run.advance_to(end, |r| {
        if r.sim.time >= next_sample || r.sim.time >= end {
            // Frozen plate particles count with their body's velocity field.
            let p = r.all_particles();
            moved.extend(
                (0..p.len())
                    .filter(|&i| p.body[i] == 2 && p.v[i].norm() > MOVING_SPEED)
                    .map(|i| p.id[i]),
            );
            next_sample = r.sim.time + SAMPLE_S;
        }
    })?;
    let d = run.ledger_drift().unwrap_or_default();
    let all = run.all_particles();
    let (drift, angular_drift) = (d.mass.max(d.momentum), d.angular_momentum);
    let (freezes, wakes) = run
        .rigid()
        .map_or((0, 0), |h| (h.state.stats.freezes, h.state.stats.wakes));
    let (steps, particle_steps) = run.sph_steps();
    let wall = run.wall_s();
    let band = (y_hi - y_lo) * 0.5;
    let mid = 0.5 * (y_lo + y_hi);
    let plate: Vec<usize> = (0..all.len()).filter(|&i| all.body[i] == 2).collect();
    let moving_mass = plate
        .iter()
        .filter(|&&i| moved.contains(&all.id[i]))
        .map(|&i| all.m[i])
        .sum();
    let xs: Vec<f64> = plate
        .iter()
        .filter(|&&i| (all.x[i][1] - mid).abs() < 1.5 * band)
        .map(|&i| all.x[i][0])
        .collect();
    let spacing = scene.body_spacing(2);
    let gap = super::magi::largest_gap(xs);
    let opening = if gap > 3.0 * spacing { gap } else { 0.0 };
    Ok(PlatesRun {
        particle_steps,
        steps,
        wall,
        moving_mass,
        opening,
        fragments: resolved_fragments(&all, scene)?,
        drift,
        angular_drift,
        freezes,
        wakes,
        particles: all.len(),
    })
}

/// Friends-of-friends fragments of at least [`RESOLVED`] particles.
fn resolved_fragments(p: &Particles<2>, scene: &Scene) -> Result<usize, ValidateError> {
    let rho0: Vec<f64> = p
        .material
        .iter()
        .map(|&k| scene.materials[k as usize].rho0)
        .collect();
    let damage = p.stress.as_ref().map(|s| s.damage.as_slice());
    let f = find_fragments(
        &p.x,
        &p.m,
        &p.rho,
        &rho0,
        damage,
        &FragmentOptions::default(),
    )
    .map_err(|e| ValidateError::Rigid(e.to_string()))?;
    let mut count = vec![0usize; f.count];
    for &l in &f.label {
        count[l as usize] += 1;
    }
    Ok(count.iter().filter(|&&c| c >= RESOLVED).count())
}

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
    }
}

/// The `handover_two_plates` rows.
pub fn two_plates(level: Level) -> Result<Vec<Row>, ValidateError> {
    let quick = level == Level::Quick;
    let res = if quick {
        "quick, 20 cm, dx=0.4 mm"
    } else {
        "50 cm, dx=0.2 mm"
    };
    let sph = run_plates(&plates_scene(quick, false)?)?;
    let hyb = run_plates(&plates_scene(quick, true)?)?;
    let row = |metric: String, value: f64, tolerance: f64, pass: bool, r: &PlatesRun| Row {
        case: "handover_two_plates".into(),
        resolution: res.into(),
        metric,
        value,
        tolerance,
        pass: pass && value.is_finite(),
        wall_s: r.wall,
        particles: r.particles,
        steps: r.steps,
    };
    let ratio = sph.particle_steps as f64 / hyb.particle_steps.max(1) as f64;
    let moving = rel(hyb.moving_mass, sph.moving_mass);
    let opening = rel(hyb.opening, sph.opening);
    let count = rel(hyb.fragments as f64, sph.fragments as f64);
    Ok(vec![
        row(
            format!(
                "SPH particle-steps all-SPH/hybrid ({} / {}; {} freezes, {} wakes)",
                sph.particle_steps, hyb.particle_steps, hyb.freezes, hyb.wakes
            ),
            ratio,
            if quick {
                QUICK_STEPS_RATIO
            } else {
                STEPS_RATIO
            },
            ratio
                >= if quick {
                    QUICK_STEPS_RATIO
                } else {
                    STEPS_RATIO
                },
            &hyb,
        ),
        row(
            format!(
                "wall s hybrid / all-SPH ({:.1} / {:.1})",
                hyb.wall, sph.wall
            ),
            hyb.wall / sph.wall,
            1.0,
            hyb.wall < sph.wall,
            &hyb,
        ),
        row(
            format!(
                "rear plate mass set moving > 10 m/s rel. diff ({:.4e} / {:.4e} kg/m)",
                hyb.moving_mass, sph.moving_mass
            ),
            moving,
            MOVING_TOLERANCE,
            moving <= MOVING_TOLERANCE,
            &hyb,
        ),
        row(
            format!(
                "rear plate opening rel. diff ({:.2} / {:.2} mm)",
                hyb.opening * 1e3,
                sph.opening * 1e3
            ),
            opening,
            OPENING_TOLERANCE,
            opening <= OPENING_TOLERANCE,
            &hyb,
        ),
        row(
            format!(
                "fragments >= {RESOLVED} particles rel. diff ({} / {})",
                hyb.fragments, sph.fragments
            ),
            count,
            COUNT_TOLERANCE,
            count <= COUNT_TOLERANCE,
            &hyb,
        ),
        row(
            "hybrid ledger drift of mass and momentum".into(),
            hyb.drift,
            DRIFT_TOLERANCE,
            hyb.drift <= DRIFT_TOLERANCE,
            &hyb,
        ),
        row(
            format!(
                "hybrid ledger drift of angular momentum (all-SPH {:.2e})",
                sph.angular_drift
            ),
            hyb.angular_drift,
            ANGULAR_TOLERANCE,
            hyb.angular_drift <= ANGULAR_TOLERANCE,
            &hyb,
        ),
    ])
}

/// MAGI Figure 4 (`decks/magi_figure4.toml`) run hybrid (`[handover]` with its defaults
/// added) beside all-SPH: the upper panel's mass moving faster than 50 m/s at the end (within
/// 20 %) and the SPH particle-steps saved (reported). The quick level runs it at twice the
/// spacing with h = 1.3 Δx to 12 µs.
pub fn figure4(level: Level) -> Result<Vec<Row>, ValidateError> {
    const FIG4: &str = include_str!("../../../decks/magi_figure4.toml");
    const FIG4_FILE: &str = "decks/magi_figure4.toml";
    let quick = level == Level::Quick;
    let res = if quick {
        "quick, 2 dx, 12 us"
    } else {
        "paper, 30 us"
    };
    let build = |hybrid: bool| -> Result<Scene, ValidateError> {
        let mut sc = if quick {
            super::magi::quick_h13(FIG4_FILE, FIG4, 2.0, 12e-6)?
        } else {
            super::magi::scene(FIG4_FILE, FIG4, 1.0, None)?
        };
        if hybrid {
            sc.handover = Some(crate::coupling::HandoverOptions::default());
        }
        Ok(sc)
    };
    let run = |sc: &Scene| -> Result<(f64, f64, u64, u64, u64, f64), ValidateError> {
        let mut run = Run::<2>::start(sc, &RunOptions::default())?;
        let p = &run.sim.particles;
        let upper: std::collections::BTreeSet<u64> = (0..p.len())
            .filter(|&i| p.body[i] == 1 && p.x[i][1] > 0.045 && p.x[i][0] > -0.075)
            .map(|i| p.id[i])
            .collect();
        run.advance_to(sc.end_time(), |_| {})?;
        let wall = run.wall_s();
        let (_, particle_steps) = run.sph_steps();
        let all = run.all_particles();
        let (mut total, mut moving) = (0.0, 0.0);
        for i in 0..all.len() {
            if upper.contains(&all.id[i]) {
                total += all.m[i];
                if all.v[i].norm() > super::magi::MOTION_SPEED {
                    moving += all.m[i];
                }
            }
        }
        let (freezes, wakes) = run
            .rigid()
            .map_or((0, 0), |h| (h.state.stats.freezes, h.state.stats.wakes));
        Ok((moving / total, wall, particle_steps, freezes, wakes, total))
    };
    let (f_sph, w_sph, ps_sph, _, _, _) = run(&build(false)?)?;
    let (f_hyb, w_hyb, ps_hyb, freezes, wakes, _) = run(&build(true)?)?;
    let diff = rel(f_hyb, f_sph);
    let row = |metric: String, value: f64, tolerance: f64, pass: bool| Row {
        case: "handover_figure4".into(),
        resolution: res.into(),
        metric,
        value,
        tolerance,
        pass: pass && value.is_finite(),
        wall_s: w_hyb,
        particles: 0,
        steps: 0,
    };
    Ok(vec![
        row(
            format!(
                "upper panel mass fraction > 50 m/s rel. diff ({f_hyb:.4} / {f_sph:.4}; {freezes} freezes, {wakes} wakes)"
            ),
            diff,
            MOVING_TOLERANCE,
            diff <= MOVING_TOLERANCE,
        ),
        row(
            format!(
                "SPH particle-steps all-SPH/hybrid ({ps_sph} / {ps_hyb}), wall {w_hyb:.1} / {w_sph:.1} s (reported)"
            ),
            ps_sph as f64 / ps_hyb.max(1) as f64,
            1.0,
            true,
        ),
    ])
}
