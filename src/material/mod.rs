//! TEMPORARY stand-in, replaced by the material module under development.
use serde::{Deserialize, Serialize};
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case")]
pub enum Eos {
    IdealGas {
        gamma: f64,
    },
    MieGruneisen {
        rho0: f64,
        c0: f64,
        s: f64,
        gamma0: f64,
    },
}
impl Eos {
    #[inline]
    pub fn pressure_and_sound_speed(&self, rho: f64, e: f64) -> (f64, f64) {
        match *self {
            Eos::IdealGas { gamma } => {
                let p = (gamma - 1.0) * rho * e;
                (p, (gamma * p.max(0.0) / rho).sqrt())
            }
            Eos::MieGruneisen {
                rho0,
                c0,
                s,
                gamma0,
            } => {
                let mu = rho / rho0 - 1.0;
                let p = if mu > 0.0 {
                    rho0 * c0 * c0 * mu * (1.0 + (1.0 - gamma0 / 2.0) * mu)
                        / (1.0 - (s - 1.0) * mu).powi(2)
                        + gamma0 * rho0 * e
                } else {
                    rho0 * c0 * c0 * mu + gamma0 * rho0 * e
                };
                (p, c0 * (rho / rho0).max(0.5).sqrt())
            }
        }
    }
}
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Material {
    pub name: String,
    pub rho0: f64,
    pub eos: Eos,
    pub source: String,
}
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct MaterialError(pub String);
pub struct MaterialLibrary(Vec<Material>);
impl MaterialLibrary {
    pub fn builtin() -> Result<Self, MaterialError> {
        Ok(MaterialLibrary(vec![
            Material {
                name: "ideal_gas".into(),
                rho0: 1.0,
                eos: Eos::IdealGas { gamma: 1.4 },
                source: "".into(),
            },
            Material {
                name: "al2024".into(),
                rho0: 2785.0,
                eos: Eos::MieGruneisen {
                    rho0: 2785.0,
                    c0: 5328.0,
                    s: 1.338,
                    gamma0: 2.0,
                },
                source: "".into(),
            },
            Material {
                name: "tantalum".into(),
                rho0: 16690.0,
                eos: Eos::MieGruneisen {
                    rho0: 16690.0,
                    c0: 3410.0,
                    s: 1.2,
                    gamma0: 1.67,
                },
                source: "".into(),
            },
        ]))
    }
    pub fn get(&self, name: &str) -> Option<&Material> {
        self.0.iter().find(|m| m.name == name)
    }
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.0.iter().map(|m| m.name.as_str())
    }
}
impl Material {
    pub fn with_overrides(&self, o: &toml::Table) -> Result<Material, MaterialError> {
        let mut v = toml::Value::try_from(self).map_err(|e| MaterialError(e.to_string()))?;
        if let (Some(t), Some(eo)) = (v.as_table_mut(), o.get("eos").and_then(|e| e.as_table())) {
            if let Some(et) = t.get_mut("eos").and_then(|e| e.as_table_mut()) {
                for (k, x) in eo {
                    et.insert(k.clone(), x.clone());
                }
            }
        }
        if let Some(t) = v.as_table_mut() {
            for (k, x) in o {
                if k != "eos" {
                    t.insert(k.clone(), x.clone());
                }
            }
        }
        v.try_into()
            .map_err(|e: toml::de::Error| MaterialError(e.to_string()))
    }
}
pub fn format_library(l: &MaterialLibrary) -> String {
    l.names().collect::<Vec<_>>().join("\n")
}
