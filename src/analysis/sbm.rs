//! The NASA Standard Breakup Model (SBM): Johnson, Krisko, Liou & Anz-Meador 2001, "NASA's new
//! breakup model of EVOLVE 4.0", Adv. Space Res. 28(9), 1377–1384, as implemented in
//! esa/NASA-breakup-model-cpp (`Explosion.cpp`, `Collision.cpp`, `Breakup.cpp`,
//! `UtilityAreaMassRatio.h`; also SDiserens/Debris-Models `NASAStdBrkUpMdl.cpp`). Every formula
//! below is tested against numbers computed from those formulas (catastrophic collision of
//! 1000 kg, explosion with S = 1) and against DebriSat (NASA NTRS 20190033496: 56 kg target,
//! about 85,000 fragments ≥ 2 mm predicted by the SBM).
//!
//! Conventions: Lc (characteristic length) in m, masses in kg, speeds in m/s, λ = log10(Lc/m),
//! χ = log10(A/m / (m²/kg)).
//!
//! - Fragment count, collisions: N(>Lc) = 0.1 M^0.75 Lc^−1.71, with M = m_t + m_p when the
//!   energy-to-mass ratio EMR = ½ m_p v² / m_t ≥ 40 J/g (catastrophic), otherwise
//!   M = m_p(kg) · v[km/s]² (Krisko 2011; Horstman 2020).
//! - Fragment count, explosions: N(>Lc) = 6 S Lc^−1.6 (S a type-dependent scale, 1 for a
//!   rocket body).
//! - Area: Ac = 0.540424 Lc² for Lc < 1.67 mm, else Ac = 0.556945 Lc^2.0047077.
//! - A/m: for Lc < 8 cm a normal distribution of χ (small-fragment form); for Lc > 11 cm a
//!   bimodal normal mixture α N(μ1, σ1) + (1 − α) N(μ2, σ2) (spacecraft or rocket-body
//!   parameters); in between the two densities are blended linearly in Lc (the "bridge").
//! - Δv: log10(Δv / (m/s)) ~ N(0.9 χ + 2.9, 0.4) for collisions, N(0.2 χ + 1.85, 0.4) for
//!   explosions.
//!
//! The esa code writes the rocket-body σ2 middle branch as −0.28 − 0.1636(λ + 1) (noted in the
//! references as a bug); this module uses the paper's +0.28.

use serde::Serialize;

/// Energy-to-mass ratio above which a collision is catastrophic, J/g (Johnson et al. 2001).
pub const CATASTROPHIC_EMR_J_PER_G: f64 = 40.0;
/// Below this Lc the area uses the small-fragment fit, m.
const AREA_BREAK_M: f64 = 0.00167;
/// The A/m bridge between the small-fragment and large-object forms, m.
const BRIDGE: (f64, f64) = (0.08, 0.11);
/// σ of every Δv distribution, decades.
const DV_SIGMA: f64 = 0.4;

/// Which breakup.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// A collision (target and projectile).
    Collision,
    /// An explosion.
    Explosion,
}

/// Which parameter set the large-fragment A/m distribution takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ParentKind {
    /// A spacecraft (payload): the default for satellites.
    Spacecraft,
    /// A rocket body.
    RocketBody,
}

/// The SBM's reading of a collision: EMR, the catastrophic flag and the mass M of N(>Lc).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Collision {
    /// Target mass, kg.
    pub target_mass_kg: f64,
    /// Projectile mass, kg.
    pub projectile_mass_kg: f64,
    /// Impact speed, m/s.
    pub speed_m_s: f64,
    /// EMR = ½ m_p v² / m_t, J/g.
    pub energy_to_mass_j_per_g: f64,
    /// EMR ≥ 40 J/g.
    pub catastrophic: bool,
    /// M of N(>Lc) = 0.1 M^0.75 Lc^−1.71, kg.
    pub mass_m_kg: f64,
}

impl Collision {
    /// The SBM's collision parameters (Johnson et al. 2001 §2.2).
    pub fn new(target_mass_kg: f64, projectile_mass_kg: f64, speed_m_s: f64) -> Self {
        let emr = 0.5 * projectile_mass_kg * speed_m_s * speed_m_s / target_mass_kg / 1000.0;
        let catastrophic = emr >= CATASTROPHIC_EMR_J_PER_G;
        let mass_m_kg = if catastrophic {
            target_mass_kg + projectile_mass_kg
        } else {
            projectile_mass_kg * (speed_m_s / 1000.0).powi(2)
        };
        Collision {
            target_mass_kg,
            projectile_mass_kg,
            speed_m_s,
            energy_to_mass_j_per_g: emr,
            catastrophic,
            mass_m_kg,
        }
    }

    /// N(>Lc) of this collision.
    pub fn n_greater(&self, lc: f64) -> f64 {
        n_collision(self.mass_m_kg, lc)
    }
}

/// Collision fragment count N(>Lc) = 0.1 M^0.75 Lc^−1.71 (M in kg, Lc in m).
pub fn n_collision(mass_m_kg: f64, lc: f64) -> f64 {
    0.1 * mass_m_kg.powf(0.75) * lc.powf(-1.71)
}

/// Explosion fragment count N(>Lc) = 6 S Lc^−1.6 (Lc in m).
pub fn n_explosion(s: f64, lc: f64) -> f64 {
    6.0 * s * lc.powf(-1.6)
}

/// Average cross-section Ac(Lc), m² (Johnson et al. 2001 eq. 8).
pub fn area(lc: f64) -> f64 {
    if lc < AREA_BREAK_M {
        0.540424 * lc * lc
    } else {
        0.556945 * lc.powf(2.0047077)
    }
}

/// A piecewise-linear function of λ: `a` below `lo`, `c` above `hi`, `mid(λ)` in between.
fn piece(lam: f64, lo: f64, hi: f64, a: f64, mid: impl Fn(f64) -> f64, c: f64) -> f64 {
    if lam <= lo {
        a
    } else if lam >= hi {
        c
    } else {
        mid(lam)
    }
}

/// Normal density of `x` with mean `mu` and standard deviation `sigma`.
pub fn normal_pdf(x: f64, mu: f64, sigma: f64) -> f64 {
    let z = (x - mu) / sigma;
    (-0.5 * z * z).exp() / (sigma * (2.0 * std::f64::consts::PI).sqrt())
}

/// The small-fragment (Lc < 8 cm) A/m distribution's (μ, σ) of χ at λ = log10 Lc.
pub fn am_small(lam: f64) -> (f64, f64) {
    let mu = piece(lam, -1.75, -1.25, -0.3, |l| -0.3 - 1.4 * (l + 1.75), -1.0);
    let sigma = if lam <= -3.5 {
        0.2
    } else {
        0.2 + 0.1333 * (lam + 3.5)
    };
    (mu, sigma)
}

/// The large-object (Lc > 11 cm) bimodal A/m distribution's (α, μ1, σ1, μ2, σ2) at λ.
// 0.318 is the SBM's slope, not 1/π.
#[allow(clippy::approx_constant)]
pub fn am_large(parent: ParentKind, lam: f64) -> (f64, f64, f64, f64, f64) {
    match parent {
        ParentKind::RocketBody => (
            piece(lam, -1.4, 0.0, 1.0, |l| 1.0 - 0.3571 * (l + 1.4), 0.5),
            piece(lam, -0.5, 0.0, -0.45, |l| -0.45 - 0.9 * (l + 0.5), -0.9),
            0.55,
            -0.9,
            piece(lam, -1.0, 0.1, 0.28, |l| 0.28 - 0.1636 * (l + 1.0), 0.1),
        ),
        ParentKind::Spacecraft => (
            piece(lam, -1.95, 0.55, 0.0, |l| 0.3 + 0.4 * (l + 1.2), 1.0),
            piece(lam, -1.1, 0.0, -0.6, |l| -0.6 - 0.318 * (l + 1.1), -0.95),
            piece(lam, -1.3, -0.3, 0.1, |l| 0.1 + 0.2 * (l + 1.3), 0.3),
            piece(lam, -0.7, -0.1, -1.2, |l| -1.2 - 1.333 * (l + 0.7), -2.0),
            piece(lam, -0.5, -0.3, 0.5, |l| 0.5 - (l + 0.5), 0.3),
        ),
    }
}

/// Probability density of χ = log10(A/m) for a fragment of size `lc` (per decade of A/m).
pub fn am_pdf(parent: ParentKind, lc: f64, chi: f64) -> f64 {
    let lam = lc.log10();
    let small = || {
        let (mu, sigma) = am_small(lam);
        normal_pdf(chi, mu, sigma)
    };
    let large = || {
        let (a, mu1, s1, mu2, s2) = am_large(parent, lam);
        a * normal_pdf(chi, mu1, s1) + (1.0 - a) * normal_pdf(chi, mu2, s2)
    };
    if lc <= BRIDGE.0 {
        small()
    } else if lc >= BRIDGE.1 {
        large()
    } else {
        let w = (lc - BRIDGE.0) / (BRIDGE.1 - BRIDGE.0);
        small() + w * (large() - small())
    }
}

/// The median A/m of a fragment of size `lc`, m²/kg: 10^μ of the small form, or 10^(α μ1 +
/// (1 − α) μ2) of the large form (blended across the bridge). Used to map Lc to mass.
pub fn am_median(parent: ParentKind, lc: f64) -> f64 {
    let lam = lc.log10();
    let small = am_small(lam).0;
    let (a, mu1, _, mu2, _) = am_large(parent, lam);
    let large = a * mu1 + (1.0 - a) * mu2;
    let mu = if lc <= BRIDGE.0 {
        small
    } else if lc >= BRIDGE.1 {
        large
    } else {
        small + (lc - BRIDGE.0) / (BRIDGE.1 - BRIDGE.0) * (large - small)
    };
    10f64.powf(mu)
}

/// Mean of log10(Δv / (m/s)) given χ = log10(A/m).
pub fn dv_log10_mean(kind: EventKind, chi: f64) -> f64 {
    match kind {
        EventKind::Collision => 0.9 * chi + 2.9,
        EventKind::Explosion => 0.2 * chi + 1.85,
    }
}

/// Probability density of log10(Δv / (m/s)) for a fragment of A/m ratio 10^χ (per decade).
pub fn dv_pdf(kind: EventKind, chi: f64, log10_dv: f64) -> f64 {
    normal_pdf(log10_dv, dv_log10_mean(kind, chi), DV_SIGMA)
}

/// The summary `breakup sbm --json` prints.
#[derive(Clone, Debug, Serialize)]
pub struct SbmSummary {
    /// The collision's parameters.
    #[serde(flatten)]
    pub collision: Collision,
    /// N(>1 mm).
    pub n_gt_1mm: f64,
    /// N(>1 cm).
    pub n_gt_1cm: f64,
    /// N(>10 cm).
    pub n_gt_10cm: f64,
    /// Median Δv, m/s, of a 1 cm fragment with the median A/m of a spacecraft fragment.
    pub dv_median_1cm_m_s: f64,
}

impl SbmSummary {
    /// Counts at 1 mm, 1 cm and 10 cm for a collision.
    pub fn new(c: Collision) -> Self {
        let chi = am_median(ParentKind::Spacecraft, 0.01).log10();
        SbmSummary {
            collision: c,
            n_gt_1mm: c.n_greater(0.001),
            n_gt_1cm: c.n_greater(0.01),
            n_gt_10cm: c.n_greater(0.1),
            dv_median_1cm_m_s: 10f64.powf(dv_log10_mean(EventKind::Collision, chi)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn piecewise_forms_are_continuous() {
        for parent in [ParentKind::Spacecraft, ParentKind::RocketBody] {
            for k in 0..400 {
                let lam = -4.0 + k as f64 * 0.01;
                let (a, b) = (am_large(parent, lam), am_large(parent, lam + 1e-9));
                assert!(
                    (a.0 - b.0).abs() < 1e-3 && (a.4 - b.4).abs() < 1e-3,
                    "{lam}"
                );
                assert!((am_small(lam).0 - am_small(lam + 1e-9).0).abs() < 1e-3);
            }
        }
    }
}
