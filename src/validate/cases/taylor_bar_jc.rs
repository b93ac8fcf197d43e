//! `taylor_bar_jc` (3D) and `taylor_bar_jc_2d` (plane strain): the copper rod of the bilinear
//! benchmark (L0 = 32.4 mm, R0 = 3.2 mm at 227 m/s onto a rigid free-slip wall) with
//! Johnson–Cook strength and thermal softening (`validation/taylor_bar/copper_jc.toml`,
//! `copper_jc_2d.toml`), run twice per resolution: the temperature of T* from all the internal
//! energy (`temperature = "internal_energy"`), and from the Taylor–Quinney fraction β = 0.9 of
//! the plastic work (`"plastic_work"`, Taylor & Quinney 1934).
//!
//! Reported per run: the final length and foot radius (half-width in 2D) as lattice extents
//! ([`super::taylor_bar`]), a foot measure less tied to Δx ([`foot_mass_radius`]: the radius of
//! the uniform disc, or the half-width of the uniform strip in 2D, with the bottom layer's mass
//! second moment), the 3D length beside the benchmark's 21.4 mm (a bilinear copper, so
//! a comparison, not a check), and the peak temperature of the rod both ways:
//! T_e = T_room + e/c_p and T_W = T_room + β W_p/c_p (W_p is accumulated in either mode), and
//! the plastic work Σ m W_p as a fraction of the initial kinetic energy. Each row checks that the
//! rod shortened and spread, that the plastic work lies in (0, 1) of the kinetic energy, and that
//! the temperatures lie between room temperature and melt; at
//! the full level one row per mode checks that the length converges monotonically (successive
//! changes of one sign, shrinking).

use super::taylor_bar::{rod_shape, FINAL_LENGTH};
use super::RowBuilder;
use crate::material::strength::ROOM_TEMPERATURE;
use crate::sim::Simulation;
use crate::validate::{advance, scene_with, simulation, Level, Row, ValidateError};

const DECK_3D: &str = include_str!("../../../validation/taylor_bar/copper_jc.toml");
const FILE_3D: &str = "validation/taylor_bar/copper_jc.toml";
const DECK_2D: &str = include_str!("../../../validation/taylor_bar/copper_jc_2d.toml");
const FILE_2D: &str = "validation/taylor_bar/copper_jc_2d.toml";
/// Initial length and radius of the rod, m.
const L0: f64 = 0.0324;
const R0: f64 = 0.0032;
/// OFHC copper's melting temperature (library entry), K.
const T_MELT: f64 = 1356.0;
/// The two temperature sources, labelled as in the resolution column.
const MODES: [(&str, &str); 2] = [("e", "internal_energy"), ("tq", "plastic_work")];

/// The foot from the mass of the bottom layer (the particles of body 0 within Δx of its lowest
/// one): √(2 Σ m r²/Σ m) in 3D (a uniform disc of radius R has ⟨r²⟩ = R²/2) and √(3 Σ m x²/Σ m)
/// in 2D (a uniform strip of half-width a has ⟨x²⟩ = a²/3), r and x from the rod's axis.
fn foot_mass_radius<const D: usize>(sim: &Simulation<D>, dx: f64) -> f64 {
    let p = &sim.particles;
    let axis = D - 1;
    let rod: Vec<usize> = (0..p.len()).filter(|&i| p.body[i] == 0).collect();
    let bottom = rod
        .iter()
        .map(|&i| p.x[i][axis])
        .fold(f64::INFINITY, f64::min);
    let (m, m_r2) =
        rod.iter()
            .filter(|&&i| p.x[i][axis] - bottom < dx)
            .fold((0.0, 0.0), |(m, mr2), &i| {
                let r2: f64 = (0..axis).map(|k| p.x[i][k].powi(2)).sum();
                (m + p.m[i], mr2 + p.m[i] * r2)
            });
    let shape = if D == 3 { 2.0 } else { 3.0 };
    (shape * m_r2 / m.max(f64::MIN_POSITIVE)).sqrt()
}

/// Peak temperatures of body 0 (K): from all the internal energy and from β W_p, with β of the
/// deck's `taylor_quinney` (0.9).
fn peak_temperatures<const D: usize>(sim: &Simulation<D>, beta: f64) -> (f64, f64) {
    let p = &sim.particles;
    let table = sim.strength_table();
    let Some(st) = p.stress.as_ref() else {
        return (f64::NAN, f64::NAN);
    };
    let mut peak = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for i in (0..p.len()).filter(|&i| p.body[i] == 0) {
        let Some(cp) = table
            .get(p.material[i] as usize)
            .and_then(|s| s.as_ref())
            .and_then(|s| s.specific_heat)
        else {
            continue;
        };
        let wp = st.plastic_work.get(i).copied().unwrap_or(0.0);
        peak.0 = peak.0.max(ROOM_TEMPERATURE + p.e[i].max(0.0) / cp);
        peak.1 = peak.1.max(ROOM_TEMPERATURE + beta * wp.max(0.0) / cp);
    }
    peak
}

/// Σ ½ m v² (J, or J/m in 2D).
fn kinetic_energy<const D: usize>(sim: &Simulation<D>) -> f64 {
    let p = &sim.particles;
    (0..p.len())
        .map(|i| 0.5 * p.m[i] * p.v[i].iter().map(|v| v * v).sum::<f64>())
        .sum()
}

/// Σ m W_p of body 0 (J, or J/m in 2D).
fn plastic_work<const D: usize>(sim: &Simulation<D>) -> f64 {
    let p = &sim.particles;
    p.stress.as_ref().map_or(0.0, |st| {
        (0..p.len())
            .filter(|&i| p.body[i] == 0)
            .map(|i| p.m[i] * st.plastic_work.get(i).copied().unwrap_or(0.0))
            .sum()
    })
}

/// Whether `xs` (coarse to fine) changes with one sign and by less each time.
fn converges_monotonically(xs: &[f64]) -> bool {
    let d: Vec<f64> = xs.windows(2).map(|w| w[1] - w[0]).collect();
    d.windows(2)
        .all(|w| w[0] * w[1] > 0.0 && w[1].abs() < w[0].abs())
}

/// One resolution of one mode: (length, foot, rows).
fn run_one<const D: usize>(
    case: &'static str,
    (file, deck): (&str, &str),
    factor: f64,
    (label, source): (&str, &str),
) -> Result<(f64, Vec<Row>), ValidateError> {
    let edit = (
        "materials.copper.strength.temperature",
        toml::Value::String(source.into()),
    );
    let scene = scene_with(file, deck, factor, &[edit])?;
    let dx = scene.body_spacing(0);
    let mut sim = simulation::<D>(&scene)?;
    let ke0 = kinetic_energy(&sim);
    let wall = advance(&mut sim, scene.end_time())?;
    let (length, foot) = rod_shape(&sim, dx);
    let foot_m = foot_mass_radius(&sim, dx);
    let (t_e, t_w) = peak_temperatures(&sim, 0.9);
    let rb = RowBuilder {
        case,
        resolution: format!("{label}/R0/dx={:.0}", R0 / dx),
        sim: &sim,
        wall_s: wall,
    };
    let inf = f64::INFINITY;
    let mut rows = vec![
        rb.row("final_length_mm", length * 1e3, inf, length < L0),
        rb.row("foot_radius_mm", foot * 1e3, inf, foot > R0),
        rb.row(
            "foot_radius_mass_weighted_mm",
            foot_m * 1e3,
            inf,
            foot_m > R0,
        ),
    ];
    if D == 3 {
        let err = (length - FINAL_LENGTH) / FINAL_LENGTH;
        rows.push(rb.row("length_vs_bilinear_ref", err, inf, true));
    }
    // The plastic work can only come out of the impact's kinetic energy.
    let wp = plastic_work(&sim) / ke0;
    rows.push(rb.row("plastic_work_over_ke0", wp, 1.0, wp > 0.0 && wp < 1.0));
    for (metric, t) in [("peak_T_from_e_K", t_e), ("peak_T_from_Wp_K", t_w)] {
        let hot = t > ROOM_TEMPERATURE && t < T_MELT;
        rows.push(rb.row(metric, t, T_MELT, hot));
    }
    Ok((length, rows))
}

/// Runs both modes at the spacing factors `full` (coarse to fine), or only at `quick`.
fn run_case<const D: usize>(
    case: &'static str,
    deck: (&str, &str),
    (full, quick): (&[f64], f64),
    level: Level,
) -> Result<Vec<Row>, ValidateError> {
    let factors = match level {
        Level::Full => full,
        Level::Quick => std::slice::from_ref(&quick),
    };
    let mut rows = Vec::new();
    for mode in MODES {
        let mut lengths = Vec::new();
        for &f in factors {
            let (length, r) = run_one::<D>(case, deck, f, mode)?;
            lengths.push(length);
            rows.extend(r);
        }
        if level == Level::Full {
            let last = rows.last().cloned().expect("a run gives rows");
            let ok = converges_monotonically(&lengths);
            rows.push(Row {
                metric: "length_converges_monotonically".into(),
                value: if ok { 1.0 } else { 0.0 },
                tolerance: 1.0,
                pass: ok,
                ..last
            });
        }
    }
    Ok(rows)
}

/// 3D at R0/Δx = 3, 4, 6 (spacing factors of the deck's 0.8 mm); the quick level at 2.
pub fn run_3d(level: Level) -> Result<Vec<Row>, ValidateError> {
    let full = [4.0 / 3.0, 1.0, 2.0 / 3.0];
    run_case::<3>("taylor_bar_jc", (FILE_3D, DECK_3D), (&full, 2.0), level)
}

/// 2D plane strain at R0/Δx = 4, 8, 16 (spacing factors of the deck's 0.2 mm); the quick
/// level at 4.
pub fn run_2d(level: Level) -> Result<Vec<Row>, ValidateError> {
    let full = [4.0, 2.0, 1.0];
    run_case::<2>("taylor_bar_jc_2d", (FILE_2D, DECK_2D), (&full, 4.0), level)
}

#[cfg(test)]
mod tests {
    use super::converges_monotonically;

    #[test]
    fn monotone_convergence_needs_one_sign_and_shrinking_steps() {
        assert!(converges_monotonically(&[23.0, 22.0, 21.7]));
        assert!(!converges_monotonically(&[21.78, 22.13, 21.78]));
        assert!(!converges_monotonically(&[23.0, 22.5, 21.9]));
    }
}
