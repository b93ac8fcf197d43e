//! Elastic–perfectly-plastic strength with the von Mises criterion (the MAGI paper's model;
//! Wilkins 1964), optionally with linear isotropic hardening Y = Y0 + H ε_p (the bilinear
//! Taylor-bar copper of the Ansys Taylor-bar benchmark, `tecmetalbarprobdesc.html`, with the
//! material of Xiangyu-Hu/SPHinXsys `taylor_bar.h`: Y0 = 0.4 GPa, E_t = 0.1 GPa;
//! H = E E_t / (E − E_t)).

use super::{check, required, StrengthParams, YieldLaw};
use crate::material::{Material, MaterialError};
use serde::{Deserialize, Serialize};

/// `strength = { model = "elastic_plastic", … }`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElasticPlastic {
    /// Shear modulus G (Pa); default the material's `shear_modulus`.
    #[serde(
        default,
        deserialize_with = "crate::units::de::opt_pressure",
        skip_serializing_if = "Option::is_none"
    )]
    pub shear_modulus: Option<f64>,
    /// Yield stress Y0 (Pa); default the material's `yield_stress`.
    #[serde(
        default,
        deserialize_with = "crate::units::de::opt_pressure",
        skip_serializing_if = "Option::is_none"
    )]
    pub yield_stress: Option<f64>,
    /// Plastic hardening modulus H (Pa); default 0 (perfectly plastic).
    #[serde(
        default,
        deserialize_with = "crate::units::de::opt_pressure",
        skip_serializing_if = "Option::is_none"
    )]
    pub hardening_modulus: Option<f64>,
}

impl ElasticPlastic {
    /// Fills the constants from the material.
    pub fn resolve(&self, m: &Material) -> Result<StrengthParams, MaterialError> {
        let hardening = self.hardening_modulus.unwrap_or(0.0);
        check(
            hardening >= 0.0,
            hardening,
            &m.name,
            "hardening_modulus",
            "non-negative",
        )?;
        Ok(StrengthParams {
            shear_modulus: required(
                self.shear_modulus,
                m.shear_modulus,
                &m.name,
                "shear_modulus",
            )?,
            law: YieldLaw::Plastic {
                y0: required(self.yield_stress, m.yield_stress, &m.name, "yield_stress")?,
                hardening,
            },
            melt_temperature: m.melt_temperature,
            specific_heat: m.specific_heat,
            taylor_quinney: None,
        })
    }
}
