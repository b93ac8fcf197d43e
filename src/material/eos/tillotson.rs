//! Tillotson EOS (Tillotson 1962, General Atomic GA-3216; Melosh 1989, *Impact Cratering*,
//! App. II; Benz & Asphaug 1999, Icarus 142, 5), as implemented in LLNL Spheral
//! (`TillotsonEquationOfState`) and miluphcuda.
//!
//! With η = ρ/ρ0, μ = η − 1, ω0 = 1 + e/(E0η²) and x = 1/η − 1:
//!
//! - compressed or cold (ρ ≥ ρ0, or e ≤ Eiv): p_c = (a + b/ω0)ρe + Aμ + Bμ²
//! - expanded hot (ρ < ρ0 and e ≥ Ecv): p_e = aρe + [bρe/ω0 + Aμ e^(−βx)] e^(−αx²)
//! - partial vaporisation (ρ < ρ0, Eiv < e < Ecv): p = [(e − Eiv)p_e + (Ecv − e)p_c]/(Ecv − Eiv)
//!
//! The sound speed of the pure branches is the exact c² = ∂p/∂ρ + (p/ρ²)∂p/∂e from analytic
//! derivatives; in the partial-vaporisation branch c² is interpolated like p, with the same
//! weights, as miluphcuda does (the derivative of the weights is ignored, as in Spheral).
//! Negative e, which only numerical error produces, is read as e = 0 (as Spheral does): the
//! model is undefined where ω0 ≤ 0.

use super::{floored_sound_speed, fmt_num, require, RHO_MIN, SOUND_SPEED_FLOOR_FRACTION};
use crate::material::MaterialError;
use serde::{Deserialize, Serialize};

/// Tillotson parameters, keys as in the literature (`A`, `B`, `E0`, `Eiv`, `Ecv`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tillotson {
    /// Reference density ρ0 [kg/m³].
    #[serde(deserialize_with = "crate::units::de::density")]
    pub rho0: f64,
    /// Tillotson a (high-energy limit of the Grüneisen term).
    #[serde(deserialize_with = "crate::units::de::dimensionless")]
    pub a: f64,
    /// Tillotson b.
    #[serde(deserialize_with = "crate::units::de::dimensionless")]
    pub b: f64,
    /// Tillotson A (Pa) (the bulk modulus at ρ0).
    #[serde(rename = "A", deserialize_with = "crate::units::de::pressure")]
    pub big_a: f64,
    /// Tillotson B (Pa).
    #[serde(rename = "B", deserialize_with = "crate::units::de::pressure")]
    pub big_b: f64,
    /// Tillotson α (decay of the thermal term in expansion).
    #[serde(deserialize_with = "crate::units::de::dimensionless")]
    pub alpha: f64,
    /// Tillotson β (decay of the cold term in expansion).
    #[serde(deserialize_with = "crate::units::de::dimensionless")]
    pub beta: f64,
    /// E0 [J/kg].
    #[serde(rename = "E0", deserialize_with = "crate::units::de::specific_energy")]
    pub e0: f64,
    /// Energy of incipient vaporisation Eiv [J/kg].
    #[serde(rename = "Eiv", deserialize_with = "crate::units::de::specific_energy")]
    pub eiv: f64,
    /// Energy of complete vaporisation Ecv [J/kg] (> Eiv).
    #[serde(rename = "Ecv", deserialize_with = "crate::units::de::specific_energy")]
    pub ecv: f64,
}

/// (p, c²) of one branch.
type Branch = (f64, f64);

impl Tillotson {
    /// φ = b/ω0 and its partials (∂φ/∂ρ, ∂φ/∂e), written with r = e/(E0η² + e) ∈ [0, 1] so
    /// that no ∞/∞ appears for η → 0.
    #[inline]
    fn phi(&self, rho: f64, eta: f64, e: f64) -> (f64, f64, f64) {
        let e0_eta2 = self.e0 * eta * eta;
        let denom = e0_eta2 + e;
        let r = e / denom;
        let phi = self.b * (1.0 - r);
        (phi, 2.0 * r * phi / rho, -phi / denom)
    }

    /// Compressed / cold branch p_c and its c².
    #[inline]
    fn compressed(&self, rho: f64, eta: f64, e: f64) -> Branch {
        let mu = eta - 1.0;
        let (phi, dphi_drho, dphi_de) = self.phi(rho, eta, e);
        let p = (self.a + phi) * rho * e + self.big_a * mu + self.big_b * mu * mu;
        let dp_drho = (self.a + phi) * e
            + rho * e * dphi_drho
            + (self.big_a + 2.0 * self.big_b * mu) / self.rho0;
        let dp_de = (self.a + phi) * rho + rho * e * dphi_de;
        (p, dp_drho + p / (rho * rho) * dp_de)
    }

    /// Expanded hot branch p_e and its c².
    #[inline]
    fn expanded(&self, rho: f64, eta: f64, e: f64) -> Branch {
        let mu = eta - 1.0;
        let x = 1.0 / eta - 1.0;
        let dx_drho = -1.0 / (rho * eta);
        let (phi, dphi_drho, dphi_de) = self.phi(rho, eta, e);
        let ea = (-self.alpha * x * x).exp();
        let eb = (-self.beta * x).exp();
        let cold = self.big_a * mu * eb;
        let inner = phi * rho * e + cold;
        let p = self.a * rho * e + inner * ea;
        let d_inner = phi * e
            + rho * e * dphi_drho
            + self.big_a * eb / self.rho0
            + cold * (-self.beta * dx_drho);
        let dp_drho = self.a * e + ea * d_inner + inner * ea * (-2.0 * self.alpha * x * dx_drho);
        let dp_de = self.a * rho + ea * (phi * rho + rho * e * dphi_de);
        (p, dp_drho + p / (rho * rho) * dp_de)
    }

    /// (p, c²) before the floor.
    #[inline]
    fn state(&self, rho: f64, e: f64) -> Branch {
        let rho = rho.max(RHO_MIN);
        let e = e.max(0.0);
        let eta = rho / self.rho0;
        if eta >= 1.0 || e <= self.eiv {
            self.compressed(rho, eta, e)
        } else if e >= self.ecv {
            self.expanded(rho, eta, e)
        } else {
            let w = (e - self.eiv) / (self.ecv - self.eiv);
            let (pc, c2c) = self.compressed(rho, eta, e);
            let (pe, c2e) = self.expanded(rho, eta, e);
            ((1.0 - w) * pc + w * pe, (1.0 - w) * c2c + w * c2e)
        }
    }

    /// Pressure (Pa).
    #[inline]
    pub fn pressure(&self, rho: f64, e: f64) -> f64 {
        self.state(rho, e).0
    }

    /// Pressure (Pa) and sound speed [m/s], floored at [`SOUND_SPEED_FLOOR_FRACTION`]·√(A/ρ0).
    #[inline]
    pub fn pressure_and_sound_speed(&self, rho: f64, e: f64) -> (f64, f64) {
        let (p, c2) = self.state(rho, e);
        let c_floor = SOUND_SPEED_FLOOR_FRACTION * (self.big_a / self.rho0).sqrt();
        (p, floored_sound_speed(c2, c_floor))
    }

    /// Checks ρ0, A, E0 > 0; a, b, B, α, β ≥ 0; 0 ≤ Eiv < Ecv.
    pub fn validate(&self) -> Result<(), MaterialError> {
        let pos = "finite and > 0";
        let nonneg = "finite and >= 0";
        let ok_pos = |v: f64| v.is_finite() && v > 0.0;
        let ok_nonneg = |v: f64| v.is_finite() && v >= 0.0;
        require(ok_pos(self.rho0), "rho0", self.rho0, pos)?;
        require(ok_pos(self.big_a), "A", self.big_a, pos)?;
        require(ok_pos(self.e0), "E0", self.e0, pos)?;
        require(ok_nonneg(self.big_b), "B", self.big_b, nonneg)?;
        require(ok_nonneg(self.a), "a", self.a, nonneg)?;
        require(ok_nonneg(self.b), "b", self.b, nonneg)?;
        require(ok_nonneg(self.alpha), "alpha", self.alpha, nonneg)?;
        require(ok_nonneg(self.beta), "beta", self.beta, nonneg)?;
        require(ok_nonneg(self.eiv), "Eiv", self.eiv, nonneg)?;
        require(
            self.ecv.is_finite() && self.ecv > self.eiv,
            "Ecv",
            self.ecv,
            "finite and > Eiv",
        )
    }

    /// Parameters in readable units.
    pub fn describe(&self) -> String {
        format!(
            "rho0 {} g/cm^3, a {}, b {}, A {} GPa, B {} GPa, alpha {}, beta {}, \
             E0 {} MJ/kg, Eiv {} MJ/kg, Ecv {} MJ/kg",
            fmt_num(self.rho0 * 1e-3),
            fmt_num(self.a),
            fmt_num(self.b),
            fmt_num(self.big_a * 1e-9),
            fmt_num(self.big_b * 1e-9),
            fmt_num(self.alpha),
            fmt_num(self.beta),
            fmt_num(self.e0 * 1e-6),
            fmt_num(self.eiv * 1e-6),
            fmt_num(self.ecv * 1e-6)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{assert_no_nan, assert_sound_speed_matches_fd};
    use super::super::Eos;
    use super::*;

    /// Spheral's aluminium (LLNL/spheral `src/SolidMaterial/MaterialPropertiesLib.py`, SI).
    fn aluminium() -> Tillotson {
        Tillotson {
            rho0: 2700.0,
            a: 0.5,
            b: 1.63,
            big_a: 75.2e9,
            big_b: 65.0e9,
            alpha: 5.0,
            beta: 5.0,
            e0: 5.0e6,
            eiv: 2.7e6,
            ecv: 14.1e6,
        }
    }

    /// Benz & Asphaug (1999) basalt, as in christophmschaefer/miluphcuda
    /// `examples/impact/material.cfg`.
    fn basalt() -> Tillotson {
        Tillotson {
            rho0: 2700.0,
            a: 0.5,
            b: 1.5,
            big_a: 26.7e9,
            big_b: 26.7e9,
            alpha: 5.0,
            beta: 5.0,
            e0: 487.0e6,
            eiv: 4.72e6,
            ecv: 18.2e6,
        }
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0)
    }

    #[test]
    fn zero_pressure_at_the_reference_state() {
        for t in [aluminium(), basalt()] {
            assert_eq!(t.pressure(t.rho0, 0.0), 0.0);
            let (_, c) = t.pressure_and_sound_speed(t.rho0, 0.0);
            assert!(close(c, (t.big_a / t.rho0).sqrt(), 1e-12));
        }
    }

    #[test]
    fn pressure_is_continuous_across_every_branch_boundary() {
        let d = 1e-10;
        for t in [aluminium(), basalt()] {
            // Across ρ = ρ0 in each energy band.
            for e in [0.5 * t.eiv, 0.5 * (t.eiv + t.ecv), 2.0 * t.ecv] {
                let (lo, hi) = (t.pressure(t.rho0 * (1.0 - d), e), t.pressure(t.rho0, e));
                assert!(close(lo, hi, 1e-6), "rho0, e {e}: {lo} vs {hi}");
            }
            // Across Eiv and Ecv in expansion.
            for eta in [0.3, 0.8, 0.99] {
                let rho = eta * t.rho0;
                for e_b in [t.eiv, t.ecv] {
                    let lo = t.pressure(rho, e_b * (1.0 - d));
                    let hi = t.pressure(rho, e_b * (1.0 + d));
                    assert!(close(lo, hi, 1e-6), "eta {eta}, e {e_b}: {lo} vs {hi}");
                }
            }
        }
    }

    #[test]
    fn sound_speed_matches_finite_differences_in_the_pure_branches() {
        for t in [aluminium(), basalt()] {
            let (rho0, eiv, ecv) = (t.rho0, t.eiv, t.ecv);
            let eos = Eos::Tillotson(t);
            let states = [
                (1.0, 1e5),
                (1.2, 1e6),
                (2.0, 5e7),
                (0.9, 0.5 * eiv),
                (0.7, 1.5 * ecv),
                (0.95, 3.0 * ecv),
                (0.3, 10.0 * ecv),
            ];
            for (eta, e) in states {
                assert_sound_speed_matches_fd(&eos, eta * rho0, e, 1e-5);
            }
        }
    }

    #[test]
    fn partial_vaporisation_interpolates_c2_between_the_branches() {
        let t = aluminium();
        let rho = 0.8 * t.rho0;
        let e = 0.5 * (t.eiv + t.ecv);
        let eta = rho / t.rho0;
        let (_, c2c) = t.compressed(rho, eta, e);
        let (_, c2e) = t.expanded(rho, eta, e);
        let (_, c) = t.pressure_and_sound_speed(rho, e);
        assert!(close(c * c, 0.5 * (c2c + c2e), 1e-12));
    }

    #[test]
    fn no_nan_anywhere() {
        for t in [aluminium(), basalt()] {
            let rho0 = t.rho0;
            assert_no_nan(&Eos::Tillotson(t), rho0);
        }
    }

    #[test]
    fn validation_orders_the_vaporisation_energies() {
        assert!(aluminium().validate().is_ok());
        let mut t = aluminium();
        t.ecv = t.eiv;
        let msg = t.validate().expect_err("Ecv = Eiv").to_string();
        assert!(msg.contains("eos.Ecv"), "{msg}");
    }
}
