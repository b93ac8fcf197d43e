//! The NASA JSC Whipple-shield ballistic-limit equation: the critical projectile diameter d_c
//! that just perforates (or detaches spall from) the rear wall of a two-wall shield, as a
//! function of impact speed and obliquity (Christiansen et al., *Handbook for designing MMOD
//! protection*, NASA/TM-2009-214785, §4.2.2).
//!
//! In the equation's units (cm, g/cm³, km/s, ksi), with t_b, ρ_b the bumper's thickness and
//! density, t_w and σ (yield stress) the rear wall's, S the standoff, ρ_p the projectile's
//! density, V the speed, θ the obliquity and V_n = V cos θ:
//! - ballistic regime, V_n ≤ 3 km/s:
//!   d_c = [(t_w (σ/40)^½ + t_b) / (0.6 (cos θ)^{5/3} ρ_p^½ V^{2/3})]^{18/19};
//! - hypervelocity (fragmentation and vaporisation), V_n ≥ 7 km/s:
//!   d_c = 3.918 t_w^{2/3} ρ_p^{−1/3} ρ_b^{−1/9} (V cos θ)^{−2/3} S^{1/3} (σ/70)^{1/3};
//! - shatter regime, 3 < V_n < 7 km/s: linear in V_n between the two at 3 and 7 km/s,
//!   d_c = [(t_w (σ/40)^½ + t_b)/(1.248 ρ_p^½ cos θ)]^{18/19} (1.75 − V_n/4) +
//!   1.071 t_w^{2/3} ρ_p^{−1/3} ρ_b^{−1/9} S^{1/3} (σ/70)^{1/3} (V_n/4 − 0.75),
//!   with 1.248 = 0.6 · 3^{2/3} and 1.071 = 3.918 · 7^{−2/3}.
//!
//! Obliquities above 65° are taken as 65° (the handbook's bound on the fitted range). Inputs
//! and output here are SI; the conversion to the fit's units is done inside.

use super::AnalysisError;

/// Largest obliquity the equation is used at, rad (65°); larger angles are clamped to it.
pub const MAX_OBLIQUITY: f64 = 65.0 * std::f64::consts::PI / 180.0;

/// One ksi (1000 lbf/in²) in Pa.
const KSI: f64 = 6.894_757_293e6;

/// A Whipple shield: a bumper, a standoff and a rear wall (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WhippleShield {
    /// Bumper thickness t_b, m.
    pub bumper_thickness: f64,
    /// Bumper density ρ_b, kg/m³.
    pub bumper_density: f64,
    /// Rear-wall thickness t_w, m.
    pub wall_thickness: f64,
    /// Rear-wall yield stress σ, Pa.
    pub wall_yield: f64,
    /// Standoff S between bumper and rear wall, m.
    pub standoff: f64,
}

/// Critical projectile diameter d_c (m) for the rear wall of `shield`, for a projectile of
/// density `projectile_density` (kg/m³) at `speed` (m/s) and obliquity `obliquity` (rad from
/// the shield normal).
pub fn critical_diameter(
    shield: &WhippleShield,
    projectile_density: f64,
    speed: f64,
    obliquity: f64,
) -> Result<f64, AnalysisError> {
    let positive = [
        ("bumper_thickness (m)", shield.bumper_thickness),
        ("bumper_density (kg/m^3)", shield.bumper_density),
        ("wall_thickness (m)", shield.wall_thickness),
        ("wall_yield (Pa)", shield.wall_yield),
        ("standoff (m)", shield.standoff),
        ("projectile_density (kg/m^3)", projectile_density),
        ("speed (m/s)", speed),
    ];
    for (what, x) in positive {
        if !(x > 0.0 && x.is_finite()) {
            return Err(AnalysisError::Input {
                what: format!("Whipple ballistic limit: {what}"),
                expected: "a positive finite number".into(),
                found: x,
            });
        }
    }
    if !(0.0..=std::f64::consts::FRAC_PI_2).contains(&obliquity) || obliquity.is_nan() {
        return Err(AnalysisError::Input {
            what: "Whipple ballistic limit: obliquity (rad)".into(),
            expected: "an angle in [0, pi/2)".into(),
            found: obliquity,
        });
    }
    let c = obliquity.min(MAX_OBLIQUITY).cos();
    // The fit's units: cm, g/cm³, km/s, ksi.
    let tb = shield.bumper_thickness * 100.0;
    let tw = shield.wall_thickness * 100.0;
    let s = shield.standoff * 100.0;
    let rho_b = shield.bumper_density * 1e-3;
    let rho_p = projectile_density * 1e-3;
    let sigma = shield.wall_yield / KSI;
    let v = speed * 1e-3;
    let vn = v * c;
    let wall = tw * (sigma / 40.0).sqrt() + tb;
    let hyper_factor = tw.powf(2.0 / 3.0)
        * rho_p.powf(-1.0 / 3.0)
        * rho_b.powf(-1.0 / 9.0)
        * s.cbrt()
        * (sigma / 70.0).cbrt();
    let dc_cm = if vn <= 3.0 {
        (wall / (0.6 * c.powf(5.0 / 3.0) * rho_p.sqrt() * v.powf(2.0 / 3.0))).powf(18.0 / 19.0)
    } else if vn >= 7.0 {
        3.918 * hyper_factor * vn.powf(-2.0 / 3.0)
    } else {
        (wall / (1.248 * rho_p.sqrt() * c)).powf(18.0 / 19.0) * (1.75 - vn / 4.0)
            + 1.071 * hyper_factor * (vn / 4.0 - 0.75)
    };
    Ok(dc_cm * 1e-2)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The classic shield of the handbook's examples: 1.27 mm Al 6061-T6 bumper, 10.16 cm
    /// standoff, 3.175 mm Al 2024-T3 rear wall (σ = 70 ksi), aluminium projectile.
    fn classic() -> WhippleShield {
        WhippleShield {
            bumper_thickness: 1.27e-3,
            bumper_density: 2713.0,
            wall_thickness: 3.175e-3,
            wall_yield: 70.0 * KSI,
            standoff: 0.1016,
        }
    }

    #[test]
    fn the_worked_values_of_the_jsc_equation_are_reproduced() {
        // d_c (cm) of the classic shield at normal incidence, ρ_p = 2.796 g/cm³, evaluated
        // from the equations of NASA/TM-2009-214785 §4.2.2 to four decimals.
        let expected = [
            (2.0, 0.3633),
            (3.0, 0.2813),
            (5.0, 0.4836),
            (7.0, 0.6857),
            (10.0, 0.5406),
        ];
        for (v, dc) in expected {
            let got = critical_diameter(&classic(), 2796.0, v * 1e3, 0.0).unwrap() * 100.0;
            println!("V {v} km/s: d_c {got:.4} cm (worked {dc} cm)");
            assert!(
                (got - dc).abs() < 6e-5,
                "V {v} km/s: {got} cm, worked {dc} cm"
            );
        }
    }

    #[test]
    fn the_regimes_join_and_obliquity_is_capped() {
        let s = classic();
        let d = |v: f64, th: f64| critical_diameter(&s, 2796.0, v, th).unwrap();
        // The handbook's constants are rounded (1.248 for 0.6 · 3^(2/3) = 1.24805, 1.071 for
        // 3.918 · 7^(−2/3) = 1.07077): the regimes join to a few 1e-4.
        for vn in [3000.0, 7000.0] {
            let (below, above) = (d(vn - 1e-6, 0.0), d(vn + 1e-6, 0.0));
            let jump = (below - above).abs() / below;
            println!("relative jump at {vn} m/s: {jump:.1e}");
            assert!(jump < 3e-4, "jump {jump:.1e} at {vn} m/s");
        }
        let cap = d(10e3, MAX_OBLIQUITY);
        assert_eq!(d(10e3, 80f64.to_radians()), cap);
        assert!(d(10e3, 45f64.to_radians()) != cap);
    }

    #[test]
    fn bad_inputs_name_the_quantity() {
        let mut s = classic();
        s.standoff = -0.1;
        let e = critical_diameter(&s, 2796.0, 7e3, 0.0).unwrap_err();
        assert!(e.to_string().contains("standoff"), "{e}");
        let e = critical_diameter(&classic(), 2796.0, 7e3, 2.0).unwrap_err();
        assert!(e.to_string().contains("obliquity"), "{e}");
    }
}
