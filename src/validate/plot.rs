//! Error against run time (`breakup validate --plot DIR`): one PNG per case, one panel per
//! metric, each resolution a point at (wall time, value) on log–log axes, the tolerance as a
//! dashed line, and the observed convergence order in the panel's title.
//!
//! The resolutions of a case are its deck's spacing × 4, × 2, × 1 ([`super::factors`]), so
//! consecutive points halve Δx, and the observed order of a metric e is the least-squares slope
//! p of log e against log Δx over its points (e ∝ Δx^p; p = 1 halves the error per halving of
//! Δx). The title also gives q, the slope against wall time (e ∝ t^−q), which is what a user
//! pays for accuracy. An order is stated only for a metric that is an error, i.e. whose
//! tolerance is an upper bound (every row passes exactly when value ≤ tolerance), with at least
//! two positive values at labels that name a resolution (`n=…`, `dx=…`); other metrics (a reported length, a count bounded from below) are drawn
//! without one. Values ≤ 0 cannot be drawn on a log axis and are counted in the title.

use super::Row;
use crate::io::plot::style::{self, FAMILY};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Why a figure could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The directory or a file could not be written, or plotters failed.
    #[error("cannot write `{file}`: {reason}")]
    Write {
        /// The file or directory.
        file: PathBuf,
        /// What failed.
        reason: String,
    },
}

fn werr(file: &Path, e: impl std::fmt::Display) -> PlotError {
    PlotError::Write {
        file: file.to_path_buf(),
        reason: e.to_string(),
    }
}

/// One metric of one case over its resolutions.
#[derive(Clone, Debug)]
pub struct Curve {
    /// The metric's name.
    pub metric: String,
    /// (resolution label, wall time s, value), coarsest first.
    pub points: Vec<(String, f64, f64)>,
    /// The tolerance of the finest resolution.
    pub tolerance: f64,
    /// Whether the tolerance is an upper bound on the value (an error).
    pub is_error: bool,
    /// Observed order in Δx, when stated (module doc).
    pub order_dx: Option<f64>,
    /// Observed slope against wall time, e ∝ t^−q, when stated.
    pub order_time: Option<f64>,
}

/// The sub-case of a resolution label: what precedes its last `/` (`al2024_1kmps/n=200` is
/// sub-case `al2024_1kmps`), empty when there is none.
fn sub_case(resolution: &str) -> &str {
    resolution.rfind('/').map_or("", |k| &resolution[..k])
}

/// Whether a label names a resolution (`n=400`, `dx=10.0um`, `al2024_1kmps/n=200`): its part
/// after the sub-case holds a `=`. Other labels (`one body`, `12 links`) are variants of a
/// case, not a refinement, and get no order.
fn is_resolution(label: &str) -> bool {
    label.rsplit('/').next().is_some_and(|l| l.contains('='))
}

/// The curves of one case, one per (sub-case, metric) in the order they first appear.
pub fn curves(case: &str, rows: &[Row]) -> Vec<Curve> {
    let mine: Vec<&Row> = rows.iter().filter(|r| r.case == case).collect();
    let mut keys: Vec<(&str, &str)> = Vec::new();
    for r in &mine {
        let k = (sub_case(&r.resolution), r.metric.as_str());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    keys.into_iter()
        .map(|(sub, m)| {
            let of: Vec<&&Row> = mine
                .iter()
                .filter(|r| r.metric == m && sub_case(&r.resolution) == sub)
                .collect();
            let points: Vec<(String, f64, f64)> = of
                .iter()
                .map(|r| (r.resolution.clone(), r.wall_s, r.value))
                .collect();
            // Resolutions whose tolerance is not asserted carry none (NaN).
            let judged: Vec<&&&Row> = of.iter().filter(|r| r.tolerance.is_finite()).collect();
            let is_error =
                !judged.is_empty() && judged.iter().all(|r| r.pass == (r.value <= r.tolerance));
            let tolerance = judged.last().map_or(f64::NAN, |r| r.tolerance);
            let metric = if sub.is_empty() {
                m.to_string()
            } else {
                format!("{sub}: {m}")
            };
            let n = points.len();
            // Δx of point k relative to the finest: 2^(n−1−k).
            let dx: Vec<f64> = (0..n).map(|k| ((n - 1 - k) as f64).exp2()).collect();
            let positive = points.iter().all(|p| p.2 > 0.0 && p.1 > 0.0);
            let refined = points.iter().all(|p| is_resolution(&p.0));
            let (order_dx, order_time) = if is_error && n >= 2 && positive && refined {
                let le: Vec<f64> = points.iter().map(|p| p.2.ln()).collect();
                let lt: Vec<f64> = points.iter().map(|p| p.1.ln()).collect();
                let ldx: Vec<f64> = dx.iter().map(|d| d.ln()).collect();
                (slope(&ldx, &le), slope(&lt, &le).map(|s| -s))
            } else {
                (None, None)
            };
            Curve {
                metric,
                points,
                tolerance,
                is_error,
                order_dx,
                order_time,
            }
        })
        .collect()
}

/// Least-squares slope of y against x (None when x does not vary).
fn slope(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx).filter(|s| s.is_finite())
}

/// Draws `DIR/<case>.png` for every case of `rows` and `DIR/index.md` (the figures and the
/// orders, as a Markdown table); returns the files written.
pub fn write_plots(dir: &Path, rows: &[Row]) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(dir).map_err(|e| werr(dir, e))?;
    style::register().map_err(|e| werr(dir, e))?;
    let mut cases: Vec<&str> = Vec::new();
    for r in rows {
        if !cases.contains(&r.case.as_str()) {
            cases.push(&r.case);
        }
    }
    let mut out = Vec::new();
    let mut index = String::from(
        "| case | metric | resolutions | error at the finest | tolerance | order in Δx | slope in wall time |\n|---|---|---|---|---|---|---|\n",
    );
    for case in cases {
        let cs = curves(case, rows);
        let path = dir.join(format!("{case}.png"));
        let tmp = dir.join(format!(".partial.{case}.png"));
        if let Err(e) = figure(&tmp, case, &cs) {
            let _ = std::fs::remove_file(&tmp);
            return Err(werr(&path, e));
        }
        std::fs::rename(&tmp, &path).map_err(|e| werr(&path, e))?;
        out.push(path);
        for c in &cs {
            let last = c.points.last().map_or(f64::NAN, |p| p.2);
            let fmt = |o: Option<f64>| o.map_or("–".to_string(), |o| format!("{o:.2}"));
            let tol = if c.is_error {
                format!("≤ {:.3e}", c.tolerance)
            } else if !c.tolerance.is_finite() {
                "none (reported)".to_string()
            } else {
                format!("{:.3e} (not an upper bound)", c.tolerance)
            };
            index += &format!(
                "| {case} | {} | {} | {last:.3e} | {tol} | {} | {} |\n",
                c.metric.replace('|', "\\|"),
                c.points.len(),
                fmt(c.order_dx),
                fmt(c.order_time)
            );
        }
    }
    let md = dir.join("index.md");
    crate::io::atomic::write_atomic(&md, index.as_bytes()).map_err(|e| werr(&md, e))?;
    out.push(md);
    Ok(out)
}

/// The panels' layout: columns × rows for `n` panels.
fn grid(n: usize) -> (usize, usize) {
    let cols = match n {
        0 | 1 => 1,
        2..=4 => 2,
        _ => 3,
    };
    (cols, n.max(1).div_ceil(cols))
}

/// A log axis range around the positive values `v`, padded by a fifth of a decade.
fn log_range(v: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = v
        .filter(|x| x.is_finite() && *x > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if !lo.is_finite() {
        return 0.1..10.0;
    }
    let pad = 10f64.powf(0.2);
    (lo / pad)..(hi * pad)
}

/// Tick values of a log axis over `r`: the powers of ten inside it with their 2× and 5×
/// (only the powers over more than three decades); a range narrower than that, which may hold
/// no power of ten at all (a reported length that moves by a few percent), gets five ticks
/// spaced evenly in log, each rounded to two significant digits.
fn log_ticks(r: &std::ops::Range<f64>) -> Vec<f64> {
    let (lo, hi) = (r.start, r.end);
    let decades = (hi / lo).log10();
    let mut ticks: Vec<f64> = Vec::new();
    let mut p = 10f64.powf(lo.log10().floor());
    while p <= hi {
        let mantissas: &[f64] = if decades > 3.0 {
            &[1.0]
        } else {
            &[1.0, 2.0, 5.0]
        };
        ticks.extend(
            mantissas
                .iter()
                .map(|m| m * p)
                .filter(|t| (lo..=hi).contains(t)),
        );
        p *= 10.0;
    }
    if ticks.len() >= 3 {
        return ticks;
    }
    (0..5)
        .map(|k| {
            let t = lo * (hi / lo).powf((k as f64 + 0.5) / 5.0);
            let scale = 10f64.powf(t.log10().floor() - 1.0);
            (t / scale).round() * scale
        })
        .collect()
}

fn figure(path: &Path, case: &str, cs: &[Curve]) -> Result<(), String> {
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let (cols, nrows) = grid(cs.len());
    // At least 780 px wide, so that a one-panel figure keeps its whole title.
    let size = ((520 * cols as u32).max(780), 60 + 380 * nrows as u32);
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let root = root
        .titled(
            &format!("{case}: value against wall time, one point per resolution"),
            (FAMILY, 24),
        )
        .map_err(|x| e(&x))?;
    let panels = root.split_evenly((nrows, cols));
    for (c, area) in cs.iter().zip(panels.iter()) {
        panel(area, c).map_err(|x| e(&x))?;
    }
    root.present().map_err(|x| e(&x))
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, plotters::coord::Shift>;

fn panel(area: &Area<'_>, c: &Curve) -> Result<(), String> {
    let e = |x: &dyn std::fmt::Display| x.to_string();
    let drawn: Vec<(f64, f64)> = c
        .points
        .iter()
        .filter(|p| p.1 > 0.0 && p.2 > 0.0)
        .map(|p| (p.1, p.2))
        .collect();
    let hidden = c.points.len() - drawn.len();
    let order = match (c.order_dx, c.order_time) {
        (Some(p), Some(q)) => format!("order p = {p:.2} in Δx, q = {q:.2} in time"),
        _ if !c.is_error => "not an error: no order".to_string(),
        _ if c.points.len() < 2 => "one point: no order".to_string(),
        _ if !c.points.iter().all(|p| is_resolution(&p.0)) => {
            "variants, not a refinement: no order".to_string()
        }
        _ => "no order".to_string(),
    };
    let hidden = if hidden > 0 {
        format!(", {hidden} value(s) ≤ 0 not drawn")
    } else {
        String::new()
    };
    let title = format!("{}: {order}{hidden}", c.metric);
    let xr = log_range(drawn.iter().map(|p| p.0));
    let yr = log_range(drawn.iter().map(|p| p.1).chain([c.tolerance]));
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FAMILY, 15))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(
            xr.clone().log_scale().with_key_points(log_ticks(&xr)),
            yr.clone().log_scale().with_key_points(log_ticks(&yr)),
        )
        .map_err(|x| e(&x))?;
    chart
        .configure_mesh()
        .x_desc("wall time (s)")
        .y_desc(if c.is_error { "error" } else { "value" })
        .label_style((FAMILY, 13))
        .axis_desc_style((FAMILY, 14))
        .y_label_formatter(&|v| format!("{v:.2e}"))
        .x_label_formatter(&|v| format!("{v:.3}"))
        .draw()
        .map_err(|x| e(&x))?;
    let blue = RGBColor(31, 119, 180);
    let red = RGBColor(214, 39, 40);
    if c.tolerance > 0.0 && c.tolerance.is_finite() {
        let (t, a, b) = (c.tolerance, xr.start, xr.end);
        let steps = 24;
        // Dashed: every other segment of the line across the panel.
        for k in (0..steps).step_by(2) {
            let x0 = a * (b / a).powf(k as f64 / steps as f64);
            let x1 = a * (b / a).powf((k + 1) as f64 / steps as f64);
            chart
                .draw_series(LineSeries::new([(x0, t), (x1, t)], red.stroke_width(2)))
                .map_err(|x| e(&x))?;
        }
    }
    chart
        .draw_series(LineSeries::new(drawn.iter().copied(), blue.stroke_width(2)))
        .map_err(|x| e(&x))?;
    chart
        .draw_series(drawn.iter().map(|&p| Circle::new(p, 5, blue.filled())))
        .map_err(|x| e(&x))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(metric: &str, res: &str, wall: f64, value: f64, tol: f64) -> Row {
        Row {
            case: "c".into(),
            resolution: res.into(),
            metric: metric.into(),
            value,
            tolerance: tol,
            pass: value <= tol,
            wall_s: wall,
            particles: 100,
            steps: 10,
        }
    }

    #[test]
    fn the_order_is_the_slope_over_halvings_of_the_spacing() {
        // e = Δx²: 16, 4, 1 at Δx = 4, 2, 1; wall time 1, 8, 64 (t ∝ Δx⁻³ in 3D).
        let rows = vec![
            row("err", "n=4", 1.0, 16e-3, 1.0),
            row("err", "n=2", 8.0, 4e-3, 1.0),
            row("err", "n=1", 64.0, 1e-3, 1.0),
            row("count", "n=4", 1.0, 5.0, 1.0),
        ];
        let cs = curves("c", &rows);
        assert_eq!(cs.len(), 2);
        let p = cs[0].order_dx.unwrap();
        let q = cs[0].order_time.unwrap();
        assert!((p - 2.0).abs() < 1e-12, "{p}");
        assert!((q - 2.0 / 3.0).abs() < 1e-12, "{q}");
        // A value above its tolerance that passes is bounded from below: no order.
        let mut lower = rows[3].clone();
        lower.pass = true;
        let cs = curves("c", &[lower.clone(), lower]);
        assert!(!cs[0].is_error && cs[0].order_dx.is_none());
        // Sub-cases are curves of their own; an unasserted (NaN) tolerance is not judged.
        let mut rows = vec![
            row("err", "a/n=1", 1.0, 4e-3, f64::NAN),
            row("err", "b/n=1", 1.0, 9e-3, f64::NAN),
            row("err", "a/n=2", 4.0, 1e-3, 1e-2),
            row("err", "b/n=2", 4.0, 3e-3, 1e-2),
        ];
        rows[0].pass = true;
        rows[1].pass = true;
        let cs = curves("c", &rows);
        assert_eq!(cs.len(), 2);
        assert_eq!(cs[0].metric, "a: err");
        assert!(cs[1].is_error && cs[1].tolerance == 1e-2);
        assert!((cs[0].order_dx.unwrap() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn figures_and_index_are_written() {
        let dir = std::env::temp_dir().join(format!("breakup_plot_{}", std::process::id()));
        let rows = vec![
            row("err", "n=4", 0.5, 2e-2, 3e-2),
            row("err", "n=2", 2.0, 1e-2, 3e-2),
            row("zero", "4", 0.5, 0.0, 1.0),
        ];
        let files = write_plots(&dir, &rows).unwrap();
        assert_eq!(files.len(), 2);
        let png = std::fs::read(&files[0]).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let md = std::fs::read_to_string(&files[1]).unwrap();
        assert!(
            md.contains("| c | err | 2 | 1.000e-2 | ≤ 3.000e-2 | 1.00 |"),
            "{md}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn log_ticks_label_every_range() {
        // Over decades: the powers of ten and their 2× and 5×, all inside the range.
        let t = log_ticks(&(3e-4..2e-2));
        assert_eq!(t, vec![5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2]);
        // A reported length between 20 and 22 mm holds no power of ten: five ticks inside.
        let t = log_ticks(&(20.0..22.0));
        assert_eq!(t.len(), 5);
        assert!(t.iter().all(|v| (20.0..=22.0).contains(v)), "{t:?}");
        assert!(t.windows(2).all(|w| w[0] <= w[1]), "{t:?}");
    }

    #[test]
    fn variants_are_not_resolutions() {
        // Two variants of a case (not a refinement) give no order, however their errors fall.
        let rows = vec![
            row("err", "one body", 1.0, 4e-3, 1e-2),
            row("err", "12 links", 4.0, 1e-3, 1e-2),
        ];
        let cs = curves("c", &rows);
        assert!(cs[0].is_error && cs[0].order_dx.is_none() && cs[0].order_time.is_none());
        assert!(is_resolution("al2024_1kmps/n=200") && !is_resolution("ramp 1N/step"));
    }
}
