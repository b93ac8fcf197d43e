//! Strength models: the flow stress Y of a solid and its shear modulus G.
//!
//! The deck names a model per material (`strength = { model = "elastic_plastic" }`); missing
//! constants fall back to the material's `shear_modulus`, `yield_stress`, `melt_temperature` and
//! `specific_heat`. [`Strength::resolve`] turns the deck form into [`StrengthParams`], which the
//! solver uses: every number filled, checked once.
//!
//! The deviatoric stress is evolved by Hooke's law with the Jaumann rate and returned radially
//! to the von Mises surface √(3 J2) ≤ Y (Wilkins 1964; Libersky & Petschek 1991), in
//! [`crate::sph::stress`]. Strength vanishes above melt (homologous temperature T* ≥ 1, with
//! T = T_room + e / c_p) in every model that knows its melt temperature. Johnson–Cook may take
//! its temperature from the plastic work instead (T = T_room + β W_p / c_p, Taylor & Quinney
//! 1934; [`TemperatureSource`]), so that shock and viscous heat do not soften the metal.

mod elastic_plastic;
mod johnson_cook;

pub use elastic_plastic::ElasticPlastic;
pub use johnson_cook::{JohnsonCook, TemperatureSource};

use super::{Material, MaterialError};
use serde::{Deserialize, Serialize};

/// Room temperature T_room (K), the reference of the homologous temperature.
pub const ROOM_TEMPERATURE: f64 = 293.0;

/// A strength model as written in a deck or the library (tag `model`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum Strength {
    /// Elastic–perfectly-plastic, von Mises, with optional linear hardening (the paper's model).
    ElasticPlastic(ElasticPlastic),
    /// Johnson & Cook (1983) flow stress.
    JohnsonCook(JohnsonCook),
    /// Purely elastic (Hooke's law, no yield): the elastic benchmarks (plate, rings).
    Elastic(Elastic),
}

/// Hooke's law without yield.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Elastic {
    /// Shear modulus G (Pa); default the material's `shear_modulus`.
    #[serde(
        default,
        deserialize_with = "crate::units::de::opt_pressure",
        skip_serializing_if = "Option::is_none"
    )]
    pub shear_modulus: Option<f64>,
}

/// The yield law with every constant filled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum YieldLaw {
    /// No yield.
    Elastic,
    /// Y = Y0 + H ε_p.
    Plastic {
        /// Initial yield Y0 (Pa).
        y0: f64,
        /// Plastic hardening modulus H (Pa).
        hardening: f64,
    },
    /// Y = (A + B ε_p^n)(1 + C ln(ε̇/ε̇0))(1 − T*^m).
    JohnsonCook {
        /// A (Pa).
        a: f64,
        /// B (Pa).
        b: f64,
        /// n.
        n: f64,
        /// C.
        c: f64,
        /// m.
        m: f64,
        /// Reference strain rate ε̇0 [1/s].
        eps_dot0: f64,
    },
}

/// What the solver needs of a strength model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StrengthParams {
    /// Shear modulus G (Pa).
    pub shear_modulus: f64,
    /// The yield law.
    pub law: YieldLaw,
    /// Melt temperature (K) (strength vanishes above it), if known.
    pub melt_temperature: Option<f64>,
    /// Specific heat [J/(kg K)] for T = T_room + e/c_p, if known.
    pub specific_heat: Option<f64>,
    /// β of Taylor & Quinney (1934) when the temperature comes from the plastic work
    /// (T = T_room + β W_p/c_p, `temperature = "plastic_work"`); `None`: from all the internal
    /// energy (T = T_room + e/c_p).
    pub taylor_quinney: Option<f64>,
}

impl StrengthParams {
    /// The specific energy that is heat: β W_p with Taylor–Quinney heating, else e (J/kg).
    #[inline]
    pub fn thermal_energy(&self, e: f64, plastic_work: f64) -> f64 {
        match self.taylor_quinney {
            Some(beta) => beta * plastic_work,
            None => e,
        }
    }

    /// Temperature (K) T = T_room + (thermal energy)/c_p, when c_p is known.
    #[inline]
    pub fn temperature(&self, e: f64, plastic_work: f64) -> Option<f64> {
        self.specific_heat
            .map(|cp| ROOM_TEMPERATURE + self.thermal_energy(e, plastic_work).max(0.0) / cp)
    }

    /// Homologous temperature T* = (T − T_room)/(T_melt − T_room), when both constants are known.
    #[inline]
    pub fn homologous_temperature(&self, e: f64) -> Option<f64> {
        match (self.melt_temperature, self.specific_heat) {
            (Some(tm), Some(cp)) if tm > ROOM_TEMPERATURE => {
                Some((e.max(0.0) / cp) / (tm - ROOM_TEMPERATURE))
            }
            _ => None,
        }
    }

    /// Flow stress Y (Pa) at plastic strain `eps_p`, equivalent strain rate `eps_dot` [1/s] and
    /// specific internal energy `e` [J/kg]. `f64::INFINITY` for an elastic material.
    #[inline]
    pub fn yield_stress(&self, eps_p: f64, eps_dot: f64, e: f64) -> f64 {
        let t_star = self.homologous_temperature(e);
        if t_star.is_some_and(|t| t >= 1.0) {
            return 0.0;
        }
        match self.law {
            YieldLaw::Elastic => f64::INFINITY,
            YieldLaw::Plastic { y0, hardening } => y0 + hardening * eps_p.max(0.0),
            YieldLaw::JohnsonCook {
                a,
                b,
                n,
                c,
                m,
                eps_dot0,
            } => {
                let hard = a + b * eps_p.max(0.0).powf(n);
                let rate = 1.0 + c * (eps_dot / eps_dot0).max(1.0).ln();
                let therm = match t_star {
                    Some(t) if t > 0.0 => 1.0 - t.powf(m),
                    _ => 1.0,
                };
                (hard * rate * therm).max(0.0)
            }
        }
    }
}

fn required(
    value: Option<f64>,
    fallback: Option<f64>,
    material: &str,
    key: &str,
) -> Result<f64, MaterialError> {
    let v = value.or(fallback).ok_or_else(|| MaterialError::Inconsistent {
        material: material.to_string(),
        message: format!("the strength model needs `{key}` (set it in the strength table or on the material)"),
    })?;
    check(
        v > 0.0 && v.is_finite(),
        v,
        material,
        key,
        "positive and finite",
    )?;
    Ok(v)
}

/// `Ok` when `ok`, else an `InvalidParameter` error naming `strength.<key>` and `requirement`.
fn check(
    ok: bool,
    value: f64,
    material: &str,
    key: &str,
    requirement: &str,
) -> Result<(), MaterialError> {
    if ok {
        Ok(())
    } else {
        Err(MaterialError::InvalidParameter {
            material: material.to_string(),
            parameter: format!("strength.{key}"),
            value,
            requirement: requirement.into(),
        })
    }
}

impl Strength {
    /// Fills the constants from the material and checks them.
    pub fn resolve(&self, m: &Material) -> Result<StrengthParams, MaterialError> {
        let name = m.name.as_str();
        match self {
            Strength::Elastic(s) => Ok(StrengthParams {
                shear_modulus: required(s.shear_modulus, m.shear_modulus, name, "shear_modulus")?,
                law: YieldLaw::Elastic,
                melt_temperature: None,
                specific_heat: None,
                taylor_quinney: None,
            }),
            Strength::ElasticPlastic(s) => s.resolve(m),
            Strength::JohnsonCook(s) => s.resolve(m),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn johnson_cook_matches_its_formula_and_vanishes_at_melt() {
        let p = StrengthParams {
            shear_modulus: 47.7e9,
            law: YieldLaw::JohnsonCook {
                a: 90e6,
                b: 292e6,
                n: 0.31,
                c: 0.025,
                m: 1.09,
                eps_dot0: 1.0,
            },
            melt_temperature: Some(1356.0),
            specific_heat: Some(385.0),
            taylor_quinney: None,
        };
        let e = 385.0 * 200.0; // 200 K above room
        let t: f64 = 200.0 / (1356.0 - 293.0);
        let y = p.yield_stress(0.1, 1e3, e);
        let expect =
            (90e6 + 292e6 * 0.1f64.powf(0.31)) * (1.0 + 0.025 * 1e3f64.ln()) * (1.0 - t.powf(1.09));
        assert!((y - expect).abs() < 1e-6 * expect);
        assert_eq!(p.yield_stress(0.1, 1e3, 385.0 * 1100.0), 0.0);
        // Taylor–Quinney heating: the same 200 K from β W_p, whatever e (shock and viscous
        // heat) is.
        let tq = StrengthParams {
            taylor_quinney: Some(0.9),
            ..p
        };
        let heat = tq.thermal_energy(1e9, 385.0 * 200.0 / 0.9);
        assert!((tq.yield_stress(0.1, 1e3, heat) - expect).abs() < 1e-6 * expect);
        let t_k = tq.temperature(1e9, 385.0 * 200.0 / 0.9).unwrap();
        assert!((t_k - 493.0).abs() < 1e-9, "{t_k}");
        assert!((p.temperature(385.0 * 200.0, 0.0).unwrap() - 493.0).abs() < 1e-9);
    }

    #[test]
    fn hardening_is_linear() {
        let p = StrengthParams {
            shear_modulus: 1.0,
            law: YieldLaw::Plastic {
                y0: 2.0,
                hardening: 3.0,
            },
            melt_temperature: None,
            specific_heat: None,
            taylor_quinney: None,
        };
        assert_eq!(p.yield_stress(0.5, 0.0, 1e9), 3.5);
    }
}
