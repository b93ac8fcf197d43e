//! `magi_figure3` … `magi_figure6` (`breakup validate magi` runs the group): the four impact
//! calculations of the MAGI paper (Libersky, Allahdadi & Carney, "Simulating Hypervelocity
//! Impact Effects on Structures Using the Smoothed Particle Hydrodynamics Code MAGI", Figures
//! 3–6) run from their shipped decks (`decks/magi_figure*.toml`, embedded) and checked against
//! what the paper says of them; `validation/magi/README.md` holds the frames beside the paper's
//! frame times and the table of checks.
//!
//! Every figure reports, from its own run: whether it reached its end time (a NaN, a
//! non-physical state or a time-step collapse stops the run early and fails this row), the
//! total-energy error |E − E0|/|E0| (tolerance [`ENERGY_TOLERANCE`]), the momentum error
//! |P − P0|/|P0| (tolerance [`MOMENTUM_TOLERANCE`]) and, at [`Level::Full`], the wall time
//! beside the paper's CPU time. The physics checks of each figure (its own module doc) are
//! asserted at [`Level::Full`] only; [`Level::Quick`] runs every deck coarsened (spacing and h
//! × 4 at h = 1.3 Δx for Figures 3 and 4 (`quick_h13`), × 2 for Figure 6; Figure 5 at its
//! own spacing, as its aluminium plate is 3 particles thick) to a shorter end time, and asserts
//! the end time and conservation rows.

mod figure3;
mod figure4;
mod figure5;
mod figure5_ensemble;
mod figure6;

pub use figure3::{run as figure3, run_h13 as figure3_h13};
pub use figure4::run as figure4;
pub use figure5::run as figure5;
pub use figure5_ensemble::run as figure5_ensemble;
pub use figure6::run as figure6;

use crate::deck::{self, Scene};
use crate::driver::{RunError, RunOptions};
use crate::sim::{SimError, Simulation};
use crate::sph::Vector;
use crate::validate::{Level, Row, ValidateError};
use std::path::Path;

/// Tolerance of the relative total-energy error of a run.
pub const ENERGY_TOLERANCE: f64 = 1e-3;
/// Tolerance of the relative momentum error of a run (pair forces are antisymmetric: round-off).
pub const MOMENTUM_TOLERANCE: f64 = 1e-9;
/// Speed above which a particle counts as set in motion, m/s: well above the particle velocity
/// of the elastic precursor that runs ahead through the structure (σ_HEL/(ρ c) ≈ 35 m/s for
/// Al 2024 at 0.6 GPa), well below the debris speeds (km/s).
pub const MOTION_SPEED: f64 = 50.0;

/// Builds the scene of an embedded deck with every body's spacing and the deck's explicit
/// smoothing length (if any) multiplied by `factor`, and the end time set to `end` if given.
pub(crate) fn scene(
    file: &str,
    text: &str,
    factor: f64,
    end: Option<f64>,
) -> Result<Scene, ValidateError> {
    let path = Path::new(file);
    let d = deck::from_value(path, deck::parse_value(path, text)?)?;
    let mut scene = deck::build_scene(path, d)?;
    scene.coarsen(factor);
    if let Some(t) = end {
        scene.set_end_time(t);
    }
    Ok(scene)
}

/// A finished (or stopped) run of a figure.
pub(crate) struct Run {
    /// The simulation at the end.
    pub sim: Simulation<2>,
    /// Wall time of the step loop, s.
    pub wall_s: f64,
    /// End time asked for, s.
    pub end: f64,
    /// Total energy at t = 0, J/m.
    pub e0: f64,
    /// Momentum at t = 0, kg/s.
    pub p0: Vector<2>,
    /// The step error that stopped the run before its end, if any (a failing row).
    pub error: Option<SimError>,
}

/// Runs `scene` ([`crate::driver::Run`], without outputs) to its end time, calling `observe`
/// at t = 0 and every `sample` s of simulated time; a simulation error stops the run and is
/// kept in [`Run::error`] (a failing row of [`Run::common_rows`]). The steps also land on the
/// deck's output times, as `breakup run` does: where every sample is an output time the run
/// checked is the run a user gets from the deck, step for step (a fracture can turn on a
/// step's length: the Figure 5 plug, `validation/magi/README.md`).
pub(crate) fn run_sampled(
    scene: &Scene,
    sample: f64,
    mut observe: impl FnMut(&Simulation<2>),
) -> Result<Run, ValidateError> {
    let mut run = crate::driver::Run::<2>::start(scene, &RunOptions::default())?;
    let end = scene.end_time();
    let (e0, p0) = (run.sim.energy().total, run.sim.particles.momentum());
    observe(&run.sim);
    let mut error = None;
    for (t, sampled) in stops(&scene.output_times, sample, end) {
        match run.advance_to(t, |_| {}) {
            Ok(_) => {}
            Err(RunError::Sim(e)) => {
                error = Some(e);
                break;
            }
            Err(e) => return Err(e.into()),
        }
        if sampled {
            observe(&run.sim);
        }
    }
    Ok(Run {
        wall_s: run.wall_s(),
        sim: run.into_simulation(),
        end,
        e0,
        p0,
        error,
    })
}

/// The times a sampled run stops at, ascending: the deck's output times before `end`, every
/// `sample` and `end` (always the last, exactly), each with whether it is a sample. A sample
/// within 1e-12 `end` of an output time (a float apart, as 9 × 20 µs and 180 µs) is that output
/// time, so that no step is cut to nothing between the two.
fn stops(outputs: &[f64], sample: f64, end: f64) -> Vec<(f64, bool)> {
    let n = (end / sample).ceil().max(1.0) as u64;
    let mut all: Vec<(f64, bool)> = outputs
        .iter()
        .filter(|&&t| t < end * (1.0 - 1e-12))
        .map(|&t| (t, false))
        .collect();
    all.extend((1..=n).map(|k| ((k as f64 * sample).min(end), true)));
    all.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out: Vec<(f64, bool)> = Vec::with_capacity(all.len());
    for (t, sampled) in all {
        match out.last_mut() {
            Some(last) if (t - last.0).abs() <= 1e-12 * end => {
                if !sampled {
                    last.0 = t;
                }
                last.1 |= sampled;
            }
            _ => out.push((t, sampled)),
        }
    }
    // The last stop is the end itself, not a sample a rounding error before it.
    if let Some(last) = out.last_mut() {
        last.0 = end;
    }
    out
}

impl Run {
    /// A row of this run; `pass` holds when the value is within `tolerance` (and finite).
    pub fn row(
        &self,
        case: &str,
        resolution: &str,
        metric: &str,
        value: f64,
        tolerance: f64,
        pass: bool,
    ) -> Row {
        Row {
            case: case.into(),
            resolution: resolution.into(),
            metric: metric.into(),
            value,
            tolerance,
            pass: pass && value.is_finite(),
            wall_s: self.wall_s,
            particles: self.sim.particles.len(),
            steps: self.sim.step,
        }
    }

    /// The rows every figure has: end time reached, energy and momentum errors and, at
    /// [`Level::Full`], the wall time against the paper's CPU time `paper_cpu_s` (s).
    pub fn common_rows(&self, case: &str, level: Level, paper_cpu_s: f64) -> Vec<Row> {
        let res = resolution(level);
        let reached = self.sim.time / self.end;
        let de = (self.sim.energy().total - self.e0).abs() / self.e0.abs();
        let dp = (self.sim.particles.momentum() - self.p0).norm() / self.p0.norm();
        let mut rows = vec![
            self.row(case, res, "reached_end_time", reached, 1.0, reached >= 1.0),
            self.row(
                case,
                res,
                "energy_rel_err",
                de,
                ENERGY_TOLERANCE,
                de <= ENERGY_TOLERANCE,
            ),
            self.row(
                case,
                res,
                "momentum_rel_err",
                dp,
                MOMENTUM_TOLERANCE,
                dp <= MOMENTUM_TOLERANCE,
            ),
        ];
        if let Some(e) = &self.error {
            rows.push(self.row(case, res, &format!("stopped: {e}"), f64::NAN, 0.0, false));
        }
        if level == Level::Full {
            rows.push(self.row(
                case,
                res,
                "wall_s_vs_paper_cpu_s",
                self.wall_s,
                paper_cpu_s,
                self.wall_s <= paper_cpu_s,
            ));
        }
        rows
    }
}

/// The scene of a quick run of a deck with h ≈ 2 Δx (Figures 3 and 4): spacing × `factor` with
/// h = 1.3 Δx, to `end` s. At × 2 or × 4 with h = 2 Δx the cube's particles run through the
/// arm's and the run blows up within 2 µs; at h = 1.3 Δx the coarse run is clean.
pub(crate) fn quick_h13(
    file: &str,
    text: &str,
    factor: f64,
    end: f64,
) -> Result<Scene, ValidateError> {
    let mut sc = scene(file, text, factor, Some(end))?;
    sc.set_h_over_dx(1.3);
    Ok(sc)
}

/// The resolution label of a level.
pub(crate) fn resolution(level: Level) -> &'static str {
    match level {
        Level::Full => "deck",
        Level::Quick => "coarse",
    }
}

/// Per particle id (ids are 0..n in lattice order and survive the solver's reordering), whether
/// `keep(body, x0)` holds for the initial body and position.
pub(crate) fn tag_by_initial(
    sim: &Simulation<2>,
    keep: impl Fn(u32, Vector<2>) -> bool,
) -> Vec<bool> {
    let p = &sim.particles;
    let mut tag = vec![false; p.len()];
    for i in 0..p.len() {
        tag[p.id[i] as usize] = keep(p.body[i], p.x[i]);
    }
    tag
}

/// Mass of the particles whose id is tagged, kg/m.
pub(crate) fn tagged_mass(sim: &Simulation<2>, tag: &[bool]) -> f64 {
    let p = &sim.particles;
    (0..p.len())
        .filter(|&i| tag[p.id[i] as usize])
        .map(|i| p.m[i])
        .sum()
}

/// Largest gap between consecutive values of `xs` (unsorted), m; NaN with fewer than two.
pub(crate) fn largest_gap(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    xs.windows(2).map(|w| w[1] - w[0]).fold(f64::NAN, f64::max)
}

#[cfg(test)]
mod tests {
    use super::stops;

    #[test]
    fn a_sampled_run_stops_at_the_deck_outputs_and_merges_a_sample_a_float_away() {
        let outputs: Vec<f64> = (1..=3).map(|k| k as f64 * 20e-6).chain([70e-6]).collect();
        let s = stops(&outputs, 60e-6, 70e-6);
        // An output a rounding error before the end (a quick run's shortened end) is the end.
        assert_eq!(stops(&[0.7 - 0.4], 1.0, 0.3), [(0.3, true)]);
        let times: Vec<f64> = s.iter().map(|p| p.0).collect();
        // 3 × 20 µs is 6.000000000000001e-5, a float from the sample at 60 µs: one stop, at the
        // output's time, observed.
        assert_eq!(times, vec![20e-6, 40e-6, 3.0 * 20e-6, 70e-6]);
        assert_eq!(
            s.iter().map(|p| p.1).collect::<Vec<_>>(),
            [false, false, true, true]
        );
    }
}
