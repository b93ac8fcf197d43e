//! Materials: an equation of state plus the elastic, strength and thermal constants of a solid
//! or liquid, and the built-in library of them (`data/materials.toml`).
//!
//! Equations of state are in [`eos`]: Mie–Grüneisen (Steinberg 1996, UCRL-MA-106439),
//! ideal and stiffened gas, Tait, and Tillotson (Tillotson 1962; Melosh 1989; Benz & Asphaug
//! 1999). Library numbers (`data/materials.toml`) each cite the publication or repository they
//! were read from, and say, in `status`, where a value is unverified, a gap or a proxy.
//!
//! Decks take a library entry and override single parameters with
//! [`Material::with_overrides`], e.g. `[materials.al] base = "al2024", yield_stress = "300 MPa"`.

pub mod damage;
pub mod eos;
mod library;
pub mod strength;

pub use eos::Eos;
pub use library::{format_library, MaterialLibrary};

use serde::{Deserialize, Serialize};

/// Why a material or the library is not usable. Messages name the material and the parameter.
#[derive(Debug, thiserror::Error)]
pub enum MaterialError {
    /// A parameter is out of its physical range.
    #[error("material {material:?}: `{parameter}` = {value} is invalid: it must be {requirement}")]
    InvalidParameter {
        /// The material's name (empty while only the EOS has been checked).
        material: String,
        /// The key, e.g. `eos.c0` or `shear_modulus`.
        parameter: String,
        /// The value found (SI).
        value: f64,
        /// What it must be.
        requirement: String,
    },
    /// A material is inconsistent in a way that is not one parameter's range.
    #[error("material {material:?}: {message}")]
    Inconsistent {
        /// The material's name.
        material: String,
        /// What is wrong and how to fix it.
        message: String,
    },
    /// A TOML text or an override table could not be read as materials.
    #[error("{origin}: {message}")]
    Parse {
        /// What was being read.
        origin: String,
        /// The deserializer's message (names the unknown or malformed key).
        message: String,
    },
    /// Two library entries have the same name.
    #[error("material library: {name:?} is defined twice")]
    Duplicate {
        /// The repeated name.
        name: String,
    },
    /// A name that the library does not have.
    #[error("unknown material {name:?}; known materials: {known}")]
    Unknown {
        /// The name asked for.
        name: String,
        /// The library's names, comma-separated.
        known: String,
    },
}

impl MaterialError {
    /// Fills in the material's name of an error raised by the EOS alone.
    fn for_material(self, name: &str) -> Self {
        match self {
            MaterialError::InvalidParameter {
                material,
                parameter,
                value,
                requirement,
            } if material.is_empty() => MaterialError::InvalidParameter {
                material: name.to_string(),
                parameter,
                value,
                requirement,
            },
            other => other,
        }
    }
}

/// One material: reference density, EOS, and the constants the strength, damage and thermal
/// models need. SI inside; deck values may carry units (`"2.785 g/cm^3"`, `"28.6 GPa"`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Library key, e.g. `"al2024"`.
    pub name: String,
    /// Reference (initial) density ρ0 [kg/m³]; must equal the EOS's own ρ0 where it has one.
    #[serde(deserialize_with = "crate::units::de::density")]
    pub rho0: f64,
    /// Equation of state.
    pub eos: Eos,
    /// Shear modulus G (Pa) for the strength model.
    #[serde(
        default,
        deserialize_with = "crate::units::de::opt_pressure",
        skip_serializing_if = "Option::is_none"
    )]
    pub shear_modulus: Option<f64>,
    /// Yield stress Y (Pa) (von Mises) for the strength model.
    #[serde(
        default,
        deserialize_with = "crate::units::de::opt_pressure",
        skip_serializing_if = "Option::is_none"
    )]
    pub yield_stress: Option<f64>,
    /// Melting temperature (K).
    #[serde(
        default,
        deserialize_with = "crate::units::de::opt_temperature",
        skip_serializing_if = "Option::is_none"
    )]
    pub melt_temperature: Option<f64>,
    /// Specific heat [J/(kg K)].
    #[serde(
        default,
        deserialize_with = "crate::units::de::opt_specific_heat",
        skip_serializing_if = "Option::is_none"
    )]
    pub specific_heat: Option<f64>,
    /// Strength model (`strength = { model = "elastic_plastic" }`); none for a fluid, so a scene
    /// without solids runs no strength code.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub strength: Option<strength::Strength>,
    /// Damage model (`damage = { model = "johnson_cook", … }`); none by default.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damage: Option<damage::Damage>,
    /// Where every number came from.
    pub source: String,
    /// Caveats: unverified, gap, proxy (absent when every number is verified).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub status: Option<String>,
}

impl Material {
    /// Pressure (Pa) and sound speed [m/s] from the EOS (see [`Eos::pressure_and_sound_speed`]).
    #[inline]
    pub fn pressure_and_sound_speed(&self, rho: f64, e: f64) -> (f64, f64) {
        self.eos.pressure_and_sound_speed(rho, e)
    }

    /// Checks the EOS, ρ0 > 0 and equal to the EOS's ρ0 (else the body would start under
    /// pressure), the optional constants > 0, and a non-empty name and source.
    pub fn validate(&self) -> Result<(), MaterialError> {
        let name = &self.name;
        let inconsistent = |message: String| MaterialError::Inconsistent {
            material: name.clone(),
            message,
        };
        if name.trim().is_empty() {
            return Err(inconsistent("the name is empty".into()));
        }
        if self.source.trim().is_empty() {
            return Err(inconsistent(
                "`source` is empty: say where the numbers come from".into(),
            ));
        }
        let positive = |parameter: &str, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(MaterialError::InvalidParameter {
                    material: name.clone(),
                    parameter: parameter.to_string(),
                    value,
                    requirement: "finite and > 0".into(),
                })
            }
        };
        positive("rho0", self.rho0)?;
        let optional = [
            ("shear_modulus", self.shear_modulus),
            ("yield_stress", self.yield_stress),
            ("melt_temperature", self.melt_temperature),
            ("specific_heat", self.specific_heat),
        ];
        for (parameter, value) in optional {
            if let Some(v) = value {
                positive(parameter, v)?;
            }
        }
        self.eos.validate().map_err(|e| e.for_material(name))?;
        if let Some(eos_rho0) = self.eos.reference_density() {
            if (eos_rho0 - self.rho0).abs() > 1e-9 * self.rho0 {
                return Err(inconsistent(format!(
                    "rho0 = {} kg/m^3 but eos.rho0 = {eos_rho0} kg/m^3; a body at rho0 would start \
                     out under pressure: set both to the same value",
                    self.rho0
                )));
            }
        }
        Ok(())
    }

    /// This material with `overrides` merged over it, validated.
    ///
    /// The material is serialized to a TOML table, `overrides` is deep-merged over it (tables
    /// merge key by key, anything else replaces), and the result is deserialized back, so
    /// values may carry units and unknown keys are rejected by `deny_unknown_fields`. A
    /// top-level `base` key (the deck's name of the library entry) is skipped. An `eos` table
    /// whose `model` differs from the material's replaces the EOS whole instead of merging.
    pub fn with_overrides(&self, overrides: &toml::Table) -> Result<Material, MaterialError> {
        let origin = format!("overrides of material {:?}", self.name);
        let parse_error = |message: String| MaterialError::Parse {
            origin: origin.clone(),
            message,
        };
        let mut table = toml::Table::try_from(self).map_err(|e| parse_error(e.to_string()))?;
        for (key, value) in overrides {
            if key == "base" {
                continue;
            }
            match (table.get_mut(key), value) {
                (Some(toml::Value::Table(old)), toml::Value::Table(new)) => {
                    let model_changes = key == "eos"
                        && new
                            .get("model")
                            .is_some_and(|m| old.get("model") != Some(m));
                    if model_changes {
                        *old = new.clone();
                    } else {
                        merge(old, new);
                    }
                }
                _ => {
                    table.insert(key.clone(), value.clone());
                }
            }
        }
        let material: Material = table.try_into().map_err(|e| parse_error(e.to_string()))?;
        material.validate()?;
        Ok(material)
    }
}

/// Deep merge of `new` over `old`: tables merge key by key, anything else replaces.
fn merge(old: &mut toml::Table, new: &toml::Table) {
    for (key, value) in new {
        match (old.get_mut(key), value) {
            (Some(toml::Value::Table(o)), toml::Value::Table(n)) => merge(o, n),
            _ => {
                old.insert(key.clone(), value.clone());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn al2024() -> Material {
        MaterialLibrary::builtin()
            .expect("library parses")
            .get("al2024")
            .expect("al2024 is in the library")
            .clone()
    }

    fn table(text: &str) -> toml::Table {
        toml::from_str(text).expect("test table parses")
    }

    #[test]
    fn overrides_change_one_parameter() {
        let base = al2024();
        let m = base
            .with_overrides(&table("base = \"al2024\"\nyield_stress = \"300 MPa\""))
            .expect("override applies");
        assert_eq!(m.yield_stress, Some(300e6));
        assert_eq!(m.shear_modulus, base.shear_modulus);
        assert_eq!(m.eos, base.eos);

        let m = base
            .with_overrides(&table("[eos]\nc0 = \"5.4 km/s\""))
            .expect("eos override applies");
        match (&m.eos, &base.eos) {
            (Eos::MieGruneisen(new), Eos::MieGruneisen(old)) => {
                assert!((new.c0 - 5400.0).abs() < 1e-9);
                assert_eq!(new.s, old.s);
                assert_eq!(new.b, old.b);
            }
            other => panic!("model changed: {other:?}"),
        }
    }

    #[test]
    fn overrides_reject_unknown_keys_and_bad_values() {
        let base = al2024();
        let err = base
            .with_overrides(&table("yeild_stress = 3e8"))
            .expect_err("typo");
        assert!(err.to_string().contains("yeild_stress"), "{err}");
        let err = base
            .with_overrides(&table("[eos]\nc00 = 5400"))
            .expect_err("typo in eos");
        assert!(err.to_string().contains("c00"), "{err}");
        let err = base
            .with_overrides(&table("shear_modulus = \"28 km/s\""))
            .expect_err("wrong dimension");
        assert!(err.to_string().contains("pressure"), "{err}");
        let err = base
            .with_overrides(&table("rho0 = 2770"))
            .expect_err("rho0 must follow eos.rho0");
        assert!(err.to_string().contains("eos.rho0"), "{err}");
        let ok = base
            .with_overrides(&table("rho0 = 2770\n[eos]\nrho0 = 2770"))
            .expect("both densities set");
        assert_eq!(ok.rho0, 2770.0);
    }

    #[test]
    fn overriding_the_model_replaces_the_eos() {
        let m = al2024()
            .with_overrides(&table(
                "[eos]\nmodel = \"tait\"\nrho0 = 2785\nc0 = 5328\ngamma = 4",
            ))
            .expect("new model");
        assert_eq!(m.eos.name(), "tait");
    }

    #[test]
    fn validation_names_material_and_parameter() {
        let mut m = al2024();
        if let Eos::MieGruneisen(mg) = &mut m.eos {
            mg.s = -1.0;
        }
        let msg = m.validate().expect_err("negative s").to_string();
        assert!(msg.contains("al2024") && msg.contains("eos.s"), "{msg}");
        let mut m = al2024();
        m.yield_stress = Some(-1.0);
        let msg = m.validate().expect_err("negative Y").to_string();
        assert!(msg.contains("yield_stress"), "{msg}");
    }
}
