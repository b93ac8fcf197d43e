//! Debris distributions of a catalogue, each beside the NASA Standard Breakup Model's curve for
//! the same event ([`super::sbm`]; Johnson et al. 2001, Adv. Space Res. 28(9)).
//!
//! - cumulative N(>Lc) and N(>m) (log–log); the SBM's N(>m) maps Lc to mass through
//!   m = Ac(Lc) / (A/m)_median(Lc);
//! - histograms of |Δv| (linear bins) and of log10 |Δv| (Δv in the target's initial
//!   centre-of-mass frame); the SBM curve is the expected count per bin of the same fragments
//!   when each fragment's log10 Δv follows N(0.9 χ + 2.9, 0.4) with its own χ = log10(A/m);
//! - histogram of log10(A/m); the SBM curve is the expected count per bin of fragments of the
//!   same Lc values under the SBM A/m density;
//! - the azimuthal distribution of ejecta mass (every fragment but the heaviest, the target's
//!   remnant, including unresolved matter); the SBM curve is isotropic ejection, the same
//!   mass in every bin.
//!
//! The size, speed and A/m distributions count the resolved fragments only (see
//! [`super::catalogue::DEFAULT_MIN_PARTICLES`]).

use super::catalogue::FragmentRecord;
use super::sbm::{self, Collision, EventKind, ParentKind};
use serde::Serialize;

/// Number of histogram bins of the speed and A/m histograms.
const BINS: usize = 16;
/// Angular bin width of the ejecta-mass distribution, degrees.
const ANGLE_BIN_DEG: f64 = 15.0;

/// A cumulative distribution and the SBM's, as (x, N(>x)) points.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Cumulative {
    /// The fragments' (x, N(>x)), x descending (a step curve).
    pub data: Vec<[f64; 2]>,
    /// The SBM's (x, N(>x)) on a logarithmic grid over the data's range.
    pub sbm: Vec<[f64; 2]>,
}

/// A histogram and the SBM's expected values per bin.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Histogram {
    /// What x is, with its unit.
    pub x: String,
    /// Bin edges (`counts.len() + 1` values).
    pub edges: Vec<f64>,
    /// The fragments' counts (or masses, kg) per bin.
    pub counts: Vec<f64>,
    /// The SBM's expected counts (or masses) per bin.
    pub sbm: Vec<f64>,
}

/// Every distribution of a report.
#[derive(Clone, Debug, Default, Serialize)]
pub struct Distributions {
    /// N(>Lc), Lc in m.
    pub n_gt_lc: Cumulative,
    /// N(>m), m in kg.
    pub n_gt_mass: Cumulative,
    /// Fragments per |Δv| bin, m/s.
    pub dv: Histogram,
    /// Fragments per log10(|Δv| / (m/s)) bin.
    pub log_dv: Histogram,
    /// Fragments per log10(A/m / (m²/kg)) bin.
    pub log_am: Histogram,
    /// Ejecta mass (kg) per azimuth bin (degrees from +x).
    pub ejecta_mass_by_azimuth: Histogram,
}

/// ∫ f over [a, b] by Simpson's rule on 32 intervals.
fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let n = 32;
    let h = (b - a) / n as f64;
    let mut s = f(a) + f(b);
    for k in 1..n {
        s += f(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// `n` equal bins over [lo, hi] (widened when empty or degenerate).
fn edges(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let (lo, hi) = if lo.is_finite() && hi.is_finite() && hi > lo {
        (lo, hi)
    } else {
        let c = if lo.is_finite() { lo } else { 0.0 };
        (c - 0.5, c + 0.5)
    };
    (0..=n)
        .map(|k| lo + (hi - lo) * k as f64 / n as f64)
        .collect()
}

/// Counts of `values` per bin of `edges` (weights `w`; values outside are clamped into the end
/// bins).
fn histogram(values: &[f64], w: &[f64], edges: &[f64]) -> Vec<f64> {
    let n = edges.len() - 1;
    let (lo, hi) = (edges[0], edges[n]);
    let mut out = vec![0.0; n];
    for (&v, &wi) in values.iter().zip(w) {
        if v.is_finite() {
            let k = (((v - lo) / (hi - lo)) * n as f64)
                .floor()
                .clamp(0.0, n as f64 - 1.0);
            out[k as usize] += wi;
        }
    }
    out
}

/// The step curve (x, N(>x)) of `values`, x descending.
fn cumulative(values: &[f64]) -> Vec<[f64; 2]> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(|a, b| b.total_cmp(a));
    v.iter()
        .enumerate()
        .map(|(k, &x)| [x, (k + 1) as f64])
        .collect()
}

/// `n` points spaced logarithmically over [lo, hi].
fn log_grid(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    let (a, b) = (lo.log10(), hi.log10());
    (0..n)
        .map(|k| 10f64.powf(a + (b - a) * k as f64 / (n - 1) as f64))
        .collect()
}

/// Range of finite positive values, widened by half a decade each way.
fn positive_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    (lo.is_finite()).then(|| (lo / 10f64.sqrt(), hi * 10f64.sqrt()))
}

/// The distributions of `fragments` (all of them, by id; heaviest first) for the collision `c`
/// with a parent of kind `parent`.
pub fn distributions(
    fragments: &[FragmentRecord],
    c: &Collision,
    parent: ParentKind,
) -> Distributions {
    let resolved: Vec<&FragmentRecord> = fragments.iter().filter(|f| !f.below_resolution).collect();
    let lc: Vec<f64> = resolved.iter().map(|f| f.lc_m).collect();
    let mass: Vec<f64> = resolved.iter().map(|f| f.mass_kg).collect();
    let chi: Vec<f64> = resolved
        .iter()
        .map(|f| f.area_to_mass_m2_per_kg.log10())
        .collect();
    let ones = vec![1.0; resolved.len()];
    let mut d = Distributions::default();

    if let Some((lo, hi)) = positive_range(lc.iter().copied()) {
        let grid = log_grid(lo, hi, 40);
        d.n_gt_lc = Cumulative {
            data: cumulative(&lc),
            sbm: grid.iter().map(|&l| [l, c.n_greater(l)]).collect(),
        };
        let sbm_mass = grid
            .iter()
            .map(|&l| [sbm::area(l) / sbm::am_median(parent, l), c.n_greater(l)])
            .collect();
        d.n_gt_mass = Cumulative {
            data: cumulative(&mass),
            sbm: sbm_mass,
        };
    }

    // Expected count of these fragments with log10 Δv in [a, b].
    let dv_expected = |a: f64, b: f64| -> f64 {
        chi.iter()
            .filter(|x| x.is_finite())
            .map(|&x| integrate(|l| sbm::dv_pdf(EventKind::Collision, x, l), a, b))
            .sum()
    };
    let dv: Vec<f64> = resolved.iter().map(|f| f.dv_m_s).collect();
    let dv_max = dv
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let lin = edges(0.0, dv_max * 1.05, BINS);
    d.dv = Histogram {
        x: "|Δv|, m/s".into(),
        counts: histogram(&dv, &ones, &lin),
        sbm: lin
            .windows(2)
            .map(|w| dv_expected(w[0].max(1e-3).log10(), w[1].max(1e-3).log10()))
            .collect(),
        edges: lin,
    };
    let log_dv: Vec<f64> = dv.iter().map(|v| v.log10()).collect();
    let (lo, hi) = finite_range(&log_dv);
    let logs = edges(lo.floor().min(1.0), hi.ceil().max(4.0), BINS);
    d.log_dv = Histogram {
        x: "log10(|Δv| / (m/s))".into(),
        counts: histogram(&log_dv, &ones, &logs),
        sbm: logs.windows(2).map(|w| dv_expected(w[0], w[1])).collect(),
        edges: logs,
    };

    let (lo, hi) = finite_range(&chi);
    let am_edges = edges(lo.floor().min(-2.5), hi.ceil().max(0.5), BINS);
    d.log_am = Histogram {
        x: "log10(A/m / (m²/kg))".into(),
        counts: histogram(&chi, &ones, &am_edges),
        sbm: am_edges
            .windows(2)
            .map(|w| {
                lc.iter()
                    .map(|&l| integrate(|x| sbm::am_pdf(parent, l, x), w[0], w[1]))
                    .sum()
            })
            .collect(),
        edges: am_edges,
    };

    let ejecta: Vec<&FragmentRecord> = fragments.iter().skip(1).collect();
    let az: Vec<f64> = ejecta.iter().map(|f| f.azimuth_deg).collect();
    let w: Vec<f64> = ejecta.iter().map(|f| f.mass_kg).collect();
    let nb = (360.0 / ANGLE_BIN_DEG) as usize;
    let angle_edges = edges(-180.0, 180.0, nb);
    let total: f64 = w.iter().sum();
    d.ejecta_mass_by_azimuth = Histogram {
        x: "azimuth of Δv, degrees from +x".into(),
        counts: histogram(&az, &w, &angle_edges),
        sbm: vec![total / nb as f64; nb],
        edges: angle_edges,
    };
    d
}

/// Smallest and largest finite values (NaN when there are none).
fn finite_range(v: &[f64]) -> (f64, f64) {
    let (lo, hi) = v
        .iter()
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if lo.is_finite() {
        (lo, hi)
    } else {
        (f64::NAN, f64::NAN)
    }
}
