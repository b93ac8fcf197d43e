//! Johnson & Cook (1985) failure: D grows by Δε_p / ε_f with
//! ε_f = (D1 + D2 exp(D3 σ*)) (1 + D4 ln(ε̇/ε̇0)) (1 + D5 T*), σ* = σ_m / σ_eq = −p / √(3 J2),
//! T* the homologous temperature (Johnson & Cook 1985; constants for 4340 steel in Uintah
//! `JohnsonCookDamage4340Steel.xml`: D1 = 0.05, D2 = 3.44, D3 = −2.12, D4 = 0.002, D5 = 0.61).

use serde::{Deserialize, Serialize};

fn one() -> f64 {
    1.0
}

/// `damage = { model = "johnson_cook", d1 = …, d2 = …, d3 = …, d4 = …, d5 = … }`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JohnsonCookDamage {
    /// D1.
    pub d1: f64,
    /// D2.
    pub d2: f64,
    /// D3.
    pub d3: f64,
    /// D4.
    #[serde(default)]
    pub d4: f64,
    /// D5.
    #[serde(default)]
    pub d5: f64,
    /// Reference strain rate ε̇0 [1/s]; default 1.
    #[serde(default = "one")]
    pub eps_dot0: f64,
}

impl JohnsonCookDamage {
    /// Failure strain ε_f at triaxiality `sigma_star`, strain rate `eps_dot` and homologous
    /// temperature `t_star` (0 when unknown); floored at 1e-6 so that D stays finite.
    #[inline]
    pub fn failure_strain(&self, sigma_star: f64, eps_dot: f64, t_star: f64) -> f64 {
        let a = self.d1 + self.d2 * (self.d3 * sigma_star).exp();
        let b = 1.0 + self.d4 * (eps_dot / self.eps_dot0).max(1.0).ln();
        let c = 1.0 + self.d5 * t_star.clamp(0.0, 1.0);
        (a * b * c).max(1e-6)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failure_strain_follows_the_johnson_cook_formula() {
        // 4340 steel (Uintah JohnsonCookDamage4340Steel.xml).
        let d = JohnsonCookDamage {
            d1: 0.05,
            d2: 3.44,
            d3: -2.12,
            d4: 0.002,
            d5: 0.61,
            eps_dot0: 1.0,
        };
        let ef = d.failure_strain(1.0 / 3.0, 1e3, 0.2);
        let expect = (0.05 + 3.44 * (-2.12f64 / 3.0).exp())
            * (1.0 + 0.002 * 1e3f64.ln())
            * (1.0 + 0.61 * 0.2);
        assert!((ef - expect).abs() < 1e-12 * expect);
        // Tension (σ* > 0) fails sooner than compression.
        assert!(d.failure_strain(1.0, 1.0, 0.0) < d.failure_strain(-1.0, 1.0, 0.0));
    }
}
