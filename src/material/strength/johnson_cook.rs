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
fn default_taylor_quinney() -> f64 {
    0.9
}

/// Where the temperature of the thermal softening comes from (`temperature`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TemperatureSource {
    /// T = T_room + e/c_p: all the internal energy, the compression and viscous heat of a shock
    /// included (Johnson & Cook 1983's adiabatic assumption); default.
    #[default]
    InternalEnergy,
    /// T = T_room + β W_p/c_p: the fraction β (`taylor_quinney`) of the plastic work
    /// W_p = ∫ Y dε_p/ρ that becomes heat (Taylor & Quinney 1934, Proc. R. Soc. A 143, 307;
    /// β ≈ 0.9 for metals at large strain). Shock compression and artificial-viscosity heat
    /// do not soften the metal.
    PlasticWork,
}

/// By hand, so that a wrong value names the key (serde's unknown-variant message does not).
impl<'de> Deserialize<'de> for TemperatureSource {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        match s.as_str() {
            "internal_energy" => Ok(Self::InternalEnergy),
            "plastic_work" => Ok(Self::PlasticWork),
            _ => Err(serde::de::Error::custom(format!(
                "`strength.temperature` = \"{s}\": expected \"internal_energy\" or \"plastic_work\""
            ))),
        }
    }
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
    /// `internal_energy` (default) or `plastic_work`: the temperature of T* ([`TemperatureSource`]).
    #[serde(default)]
    pub temperature: TemperatureSource,
    /// β, the fraction of plastic work that becomes heat with `temperature = "plastic_work"`;
    /// default 0.9 (Taylor & Quinney 1934).
    #[serde(default = "default_taylor_quinney")]
    pub taylor_quinney: f64,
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
        let beta = self.taylor_quinney;
        check(
            (0.0..=1.0).contains(&beta),
            beta,
            &m.name,
            "taylor_quinney",
            "a fraction in [0, 1]",
        )?;
        let melt_temperature = self.melt_temperature.or(m.melt_temperature);
        if self.temperature == TemperatureSource::PlasticWork {
            // T = T_room + β W_p/c_p needs c_p, and T* needs T_melt: refused rather than a
            // metal that silently never softens.
            for (key, v) in [
                ("specific_heat", m.specific_heat),
                ("melt_temperature", melt_temperature),
            ] {
                if v.is_none() {
                    return Err(MaterialError::Inconsistent {
                        material: m.name.clone(),
                        message: format!(
                            "strength temperature = \"plastic_work\" needs `{key}` on the material"
                        ),
                    });
                }
            }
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
            melt_temperature,
            specific_heat: m.specific_heat,
            taylor_quinney: match self.temperature {
                TemperatureSource::InternalEnergy => None,
                TemperatureSource::PlasticWork => Some(beta),
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::Strength;
    use super::TemperatureSource;

    fn parse(extra: &str) -> Result<Strength, toml::de::Error> {
        toml::from_str(&format!(
            "model = \"johnson_cook\"\na = 90e6\nb = 292e6\nn = 0.31\nc = 0.025\nm = 1.09\n{extra}"
        ))
    }

    #[test]
    fn temperature_source_defaults_to_internal_energy_and_names_its_key() {
        let Ok(Strength::JohnsonCook(jc)) = parse("") else {
            panic!("parses");
        };
        assert_eq!(jc.temperature, TemperatureSource::InternalEnergy);
        assert_eq!(jc.taylor_quinney, 0.9);
        let Ok(Strength::JohnsonCook(jc)) = parse("temperature = \"plastic_work\"") else {
            panic!("parses");
        };
        assert_eq!(jc.temperature, TemperatureSource::PlasticWork);
        let err = parse("temperature = \"adiabatic\"")
            .unwrap_err()
            .to_string();
        assert!(err.contains("strength.temperature"), "{err}");
    }
}
