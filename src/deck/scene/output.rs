//! Checks of a deck's `[output]` and the output times of its run: every `interval`, the
//! explicit `times` and the `frames` (a frame is drawn from a snapshot), and end_time itself.

use super::super::schema::{OutputSection, SimulationSection};
use super::super::DeckError;
use super::{err, FIELDS};
use std::path::Path;

/// The sorted output times of a run (end_time last, near-duplicates merged), after checking
/// `[output]`; the error names the key.
pub(super) fn output_times(
    file: &Path,
    out: &OutputSection,
    sim: &SimulationSection,
) -> Result<Vec<f64>, DeckError> {
    let mut output_times = Vec::new();
    if let Some(dt) = out.interval {
        if !(dt > 0.0) {
            return Err(err(file, "output.interval", "a positive time", dt));
        }
        let n = (sim.end_time / dt).floor() as u64;
        if n > 100_000 {
            return Err(err(file, "output.interval", "at most 100000 snapshots", n));
        }
        output_times.extend((1..=n).map(|k| k as f64 * dt));
    }
    if let Some(times) = &out.times {
        for (k, &t) in times.iter().enumerate() {
            if !(t >= 0.0 && t <= sim.end_time) {
                return Err(err(
                    file,
                    format!("output.times[{k}]"),
                    "a time in [0, end_time]",
                    t,
                ));
            }
            if t > 0.0 {
                output_times.push(t);
            }
        }
    }
    // PNG frames are drawn from snapshots, so every frame time is a snapshot time.
    for (k, &t) in out.frames.iter().flatten().enumerate() {
        if !(t >= 0.0 && t <= sim.end_time) {
            let key = format!("output.frames[{k}]");
            return Err(err(file, key, "a time in [0, end_time]", t));
        }
        if t > 0.0 {
            output_times.push(t);
        }
    }
    if let Some(f) = &out.frame_field {
        let scalar = |n: &&str| *n == f && !matches!(*n, "id" | "position" | "velocity");
        if !(f == "speed" || f == "velocity" || FIELDS.iter().any(scalar)) {
            let expected = "material, speed or a scalar dataset (density, pressure, …)";
            return Err(err(file, "output.frame_field", expected, format!("{f:?}")));
        }
    }
    if let Some(w) = &out.frame_window {
        if sim.dimension < 2 {
            let key = "output.frame_window";
            return Err(err(
                file,
                key,
                "no window in 1D (frames are profiles)",
                "a window",
            ));
        }
        for (axis, r) in [("x", &w.x), ("y", &w.y)] {
            if !(r.len() == 2 && r[0].is_finite() && r[1].is_finite() && r[0] < r[1]) {
                let key = format!("output.frame_window.{axis}");
                return Err(err(
                    file,
                    key,
                    "two lengths, the first below the second",
                    format!("{r:?}"),
                ));
            }
        }
    }
    // The run ends on end_time itself, not on an output a rounding error before it.
    output_times.retain(|&t| t < sim.end_time * (1.0 - 1e-12));
    output_times.push(sim.end_time);
    output_times.sort_by(f64::total_cmp);
    output_times.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * sim.end_time);
    if let Some(fields) = &out.fields {
        for (k, f) in fields.iter().enumerate() {
            if !FIELDS.contains(&f.as_str()) {
                return Err(err(
                    file,
                    format!("output.fields[{k}]"),
                    &format!("one of: {}", FIELDS.join(", ")),
                    format!("{f:?}"),
                ));
            }
        }
    }
    Ok(output_times)
}
