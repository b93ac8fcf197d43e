//! `magi_figure5_ensemble`: the plug of Figure 5's thick plate over an ensemble of runs that
//! differ only in where the steps land, without and with Johnson–Cook damage
//! (`decks/magi_figure5.toml`, `decks/magi_figure5_damage.toml`). Issue 22: one run's plug
//! without damage is a coin toss, so the check is made on the ensemble.
//!
//! Members: the deck as shipped, with its outputs replaced by one every 10, 15, 20 (the deck's),
//! 25, 30 or 40 µs, or by the four frames alone. Every step that an output cuts short changes
//! the steps after it, so the members are the same physics with a perturbation at round-off
//! level of the time stepping (the decks' Johnson–Cook damage draws no flaws: there is no seed
//! to vary). Each member is run to 647 µs and its plug found as in `magi_figure5`
//! ([`super::figure5::plug`]).
//!
//! Rows: per member, the plug's mass fraction and relative speed (reported); per deck, the
//! fraction of the members with a plug, checked against [`ENSEMBLE_MIN`] (the paper shows the
//! plug as the outcome of the calculation, so every member must have one), the least and
//! largest plug mass fraction over the members that have one, and the summed wall time. Full
//! level only: the quick level has no plate break-up to look at and gives no rows.

use super::figure5::{plug, DECK, DECK_DAMAGE, FILE, FILE_DAMAGE};
use super::{run_sampled, scene, tag_by_initial};
use crate::validate::{Level, Row, ValidateError};

/// Output intervals of the members, µs (`None`: the four frames only).
const MEMBERS: [Option<f64>; 7] = [
    Some(10.0),
    Some(15.0),
    Some(20.0),
    Some(25.0),
    Some(30.0),
    Some(40.0),
    None,
];
/// The deck's frame times, s.
const FRAMES: [f64; 4] = [20e-6, 180e-6, 325e-6, 647e-6];
/// Least fraction of the members with a plug.
pub const ENSEMBLE_MIN: f64 = 1.0;

/// The ensemble without and with damage.
pub fn run(level: Level) -> Result<Vec<Row>, ValidateError> {
    if level == Level::Quick {
        return Ok(Vec::new());
    }
    let mut rows = run_ensemble("magi_figure5_ensemble", FILE, DECK)?;
    rows.extend(run_ensemble(
        "magi_figure5_damage_ensemble",
        FILE_DAMAGE,
        DECK_DAMAGE,
    )?);
    Ok(rows)
}

/// The output times of a member: every `interval` µs up to the end, with the frames.
fn outputs(interval: Option<f64>, end: f64) -> Vec<f64> {
    let mut t: Vec<f64> = FRAMES.to_vec();
    if let Some(dt) = interval {
        let n = (end / (dt * 1e-6)).floor() as u64;
        t.extend((1..=n).map(|k| k as f64 * dt * 1e-6));
    }
    t.sort_by(f64::total_cmp);
    t.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * end);
    t
}

fn run_ensemble(case: &str, file: &str, text: &str) -> Result<Vec<Row>, ValidateError> {
    let mut rows = Vec::new();
    let (mut plugs, mut wall) = (Vec::new(), 0.0);
    let mut last = None;
    for interval in MEMBERS {
        let mut sc = scene(file, text, 1.0, None)?;
        sc.output_times = outputs(interval, sc.end_time());
        let label = interval.map_or("frames".to_string(), |dt| format!("out={dt:.0}us"));
        let mut thick = Vec::new();
        let run = run_sampled(&sc, sc.end_time(), |sim| {
            if sim.step == 0 {
                thick = tag_by_initial(sim, |b, _| b == 3);
            }
        })?;
        let reached = run.sim.time >= run.end;
        let (frac, speed) = if reached {
            plug(&run.sim, &thick)
        } else {
            (0.0, f64::NAN)
        };
        let inf = f64::INFINITY;
        rows.push(run.row(case, &label, "reached_end_time", 1.0, 1.0, reached));
        rows.push(run.row(case, &label, "plug_mass_frac", frac, inf, true));
        rows.push(run.row(case, &label, "plug_rel_speed_m_s", speed, inf, true));
        plugs.push(frac);
        wall += run.wall_s;
        last = Some(run);
    }
    let run = last.expect("the ensemble has members");
    let with: Vec<f64> = plugs.iter().copied().filter(|&f| f > 0.0).collect();
    let share = with.len() as f64 / plugs.len() as f64;
    let lo = with.iter().copied().fold(f64::NAN, f64::min);
    let hi = with.iter().copied().fold(f64::NAN, f64::max);
    let res = format!("{} runs", plugs.len());
    let mut total = |metric: &str, value: f64, tolerance: f64, pass: bool| {
        let mut r = run.row(case, &res, metric, value, tolerance, pass);
        r.wall_s = wall;
        rows.push(r);
    };
    total(
        "runs_with_plug_frac",
        share,
        ENSEMBLE_MIN,
        share >= ENSEMBLE_MIN,
    );
    total("plug_mass_frac_min", lo, f64::INFINITY, true);
    total("plug_mass_frac_max", hi, f64::INFINITY, true);
    total("wall_s_total", wall, f64::INFINITY, true);
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::outputs;

    #[test]
    fn a_member_outputs_on_its_interval_and_the_frames() {
        let t = outputs(Some(200.0), 647e-6);
        assert_eq!(t.len(), 7, "{t:?}"); // 200, 400, 600 µs and the four frames
        assert_eq!(outputs(None, 647e-6).len(), 4);
        // 9 × 20 µs is a float from the 180 µs frame: one output.
        assert_eq!(outputs(Some(20.0), 647e-6).len(), 32 + 2);
    }
}
