//! Johnson & Cook (1983) flow stress:
//! Y = (A + B ε_p^n) (1 + C ln(ε̇/ε̇0)) (1 − T*^m), T* = (T − T_room)/(T_melt − T_room),
//! with T = T_room + e/c_p from the specific internal energy (Johnson & Cook 1983). Constants
//! per material come from the deck or the library entry, e.g. OFHC copper A = 90 MPa, B = 292 MPa,
//! n = 0.31, C = 0.025, m = 1.09 (Uintah `JohnsonCookPlasticOFHCCopper.xml`; Johnson & Cook
//! 1983) and 4340 steel A = 792 MPa, B = 510 MPa, n = 0.26, C = 0.014, m = 1.03
//! (ijd2104/ShearBands `get_parameters.m`).

use super::{check, required, StrengthParams, YieldLaw};
use crate::material::{Material, MaterialError};
use serde::{Deserialize, Serialize};

fn one() -> f64 {
    1.0
}

/// `strength = { model = "johnson_cook", a = …, b = …, n = …, c = …, m = … }`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JohnsonCook {
    /// Shear modulus G (Pa); default the material's `shear_modulus`.
    #[serde(
        default,
        deserialize_with = "crate::units::de::opt_pressure",
        skip_serializing_if = "Option::is_none"
    )]
    pub shear_modulus: Option<f64>,
    /// A, initial yield (Pa).
    #[serde(deserialize_with = "crate::units::de::pressure")]
    pub a: f64,
    /// B, hardening modulus (Pa).
    #[serde(deserialize_with = "crate::units::de::pressure")]
    pub b: f64,
    /// n, hardening exponent.
    pub n: f64,
    /// C, strain-rate coefficient.
    pub c: f64,
    /// m, thermal-softening exponent.
    pub m: f64,
    /// Reference strain rate ε̇0 [1/s]; default 1.
    #[serde(default = "one")]
    pub eps_dot0: f64,
    /// Melt temperature (K); default the material's `melt_temperature`.
    #[serde(
        default,
        deserialize_with = "crate::units::de::opt_temperature",
        skip_serializing_if = "Option::is_none"
    )]
    pub melt_temperature: Option<f64>,
}

impl JohnsonCook {
    /// Fills the constants from the material.
    pub fn resolve(&self, m: &Material) -> Result<StrengthParams, MaterialError> {
        for (key, v) in [
            ("a", self.a),
            ("n", self.n),
            ("m", self.m),
            ("eps_dot0", self.eps_dot0),
        ] {
            check(v > 0.0, v, &m.name, key, "positive")?;
        }
        for (key, v) in [("b", self.b), ("c", self.c)] {
            check(v >= 0.0, v, &m.name, key, "non-negative")?;
        }
        Ok(StrengthParams {
            shear_modulus: required(
                self.shear_modulus,
                m.shear_modulus,
                &m.name,
                "shear_modulus",
            )?,
            law: YieldLaw::JohnsonCook {
                a: self.a,
                b: self.b,
                n: self.n,
                c: self.c,
                m: self.m,
                eps_dot0: self.eps_dot0,
            },
            melt_temperature: self.melt_temperature.or(m.melt_temperature),
            specific_heat: m.specific_heat,
        })
    }
}
