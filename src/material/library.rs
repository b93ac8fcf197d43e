//! The built-in material library, `data/materials.toml`, embedded in the binary.
//!
//! The file is an array of `[[material]]` tables, each a [`Material`] in plain SI numbers with
//! a `source` citing the publication or repository each number was read from
//! (Steinberg 1996 UCRL-MA-106439 via Uintah; Spheral; miluphcuda/Benz & Asphaug 1999;
//! Meyers 1994; pyBLOSSUM), and a `status` where a number is unverified, a gap or a proxy.

use super::{eos::fmt_num, Material, MaterialError};
use serde::Deserialize;

/// The embedded library text.
const BUILTIN: &str = include_str!("../../data/materials.toml");

/// Layout of a library file: `[[material]]` entries, nothing else.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LibraryFile {
    material: Vec<Material>,
}

/// An ordered, validated list of materials with unique names.
#[derive(Clone, Debug, PartialEq)]
pub struct MaterialLibrary {
    materials: Vec<Material>,
}

impl MaterialLibrary {
    /// The built-in library (`data/materials.toml`), parsed and validated.
    pub fn builtin() -> Result<Self, MaterialError> {
        Self::from_toml_str(BUILTIN, "built-in material library (data/materials.toml)")
    }

    /// Parses a library file's text; `origin` names it in error messages.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, MaterialError> {
        let file: LibraryFile = toml::from_str(text).map_err(|e| MaterialError::Parse {
            origin: origin.to_string(),
            message: e.to_string(),
        })?;
        Self::from_materials(file.material)
    }

    /// A library of `materials`, each validated, names unique, order kept.
    pub fn from_materials(materials: Vec<Material>) -> Result<Self, MaterialError> {
        for (i, m) in materials.iter().enumerate() {
            m.validate()?;
            if materials[..i].iter().any(|o| o.name == m.name) {
                return Err(MaterialError::Duplicate {
                    name: m.name.clone(),
                });
            }
        }
        Ok(MaterialLibrary { materials })
    }

    /// The material called `name`, if any.
    pub fn get(&self, name: &str) -> Option<&Material> {
        self.materials.iter().find(|m| m.name == name)
    }

    /// The material called `name`, or an error listing the known names (for deck errors).
    pub fn require(&self, name: &str) -> Result<&Material, MaterialError> {
        self.get(name).ok_or_else(|| MaterialError::Unknown {
            name: name.to_string(),
            known: self.names().collect::<Vec<_>>().join(", "),
        })
    }

    /// The names, in file order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.materials.iter().map(|m| m.name.as_str())
    }

    /// The materials, in file order.
    pub fn iter(&self) -> impl Iterator<Item = &Material> {
        self.materials.iter()
    }

    /// Number of materials.
    pub fn len(&self) -> usize {
        self.materials.len()
    }

    /// Whether the library is empty.
    pub fn is_empty(&self) -> bool {
        self.materials.is_empty()
    }
}

/// Plain-text table for `breakup materials`: per material its name and ρ0, the EOS with every
/// parameter in readable units (GPa, km/s, g/cm³), G, Y, T_melt and c_p where present, the
/// source and the status.
pub fn format_library(lib: &MaterialLibrary) -> String {
    let mut out = format!(
        "{} materials (SI inside; shown in g/cm^3, km/s, GPa, MJ/kg)\n",
        lib.len()
    );
    for m in lib.iter() {
        out += &format!("\n{}  rho0 {} g/cm^3\n", m.name, fmt_num(m.rho0 * 1e-3));
        out += &format!("  eos       {}\n", m.eos.describe());
        let mut strength = Vec::new();
        if let Some(g) = m.shear_modulus {
            strength.push(format!("G {} GPa", fmt_num(g * 1e-9)));
        }
        if let Some(y) = m.yield_stress {
            strength.push(format!("Y {} GPa", fmt_num(y * 1e-9)));
        }
        if !strength.is_empty() {
            out += &format!("  strength  {}\n", strength.join(", "));
        }
        let mut thermal = Vec::new();
        if let Some(t) = m.melt_temperature {
            thermal.push(format!("T_melt {} K", fmt_num(t)));
        }
        if let Some(cp) = m.specific_heat {
            thermal.push(format!("c_p {} J/kg/K", fmt_num(cp)));
        }
        if !thermal.is_empty() {
            out += &format!("  thermal   {}\n", thermal.join(", "));
        }
        out += &format!("  source    {}\n", m.source);
        if let Some(status) = &m.status {
            out += &format!("  status    {status}\n");
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::Eos;

    #[test]
    fn builtin_parses_and_every_entry_validates_and_cites() {
        let lib = MaterialLibrary::builtin().expect("built-in library parses");
        let want = [
            "tantalum",
            "al2024",
            "al6061_t6",
            "steel_4340",
            "copper_ofhc",
            "water",
            "ccl4",
            "ideal_gas",
            "aluminium_tillotson",
            "basalt_tillotson",
            "water_tillotson",
        ];
        for name in want {
            assert!(lib.get(name).is_some(), "{name} missing");
        }
        for m in lib.iter() {
            m.validate().expect("validates");
            assert!(!m.source.trim().is_empty(), "{} has no source", m.name);
            // A source names a publication or repository, not a path outside this repository.
            assert!(
                !m.source.contains("../"),
                "{} cites a path: {}",
                m.name,
                m.source
            );
            let (p, c) = m.pressure_and_sound_speed(m.rho0, 0.0);
            assert!(
                p.abs() < 1e-6 * m.rho0 * c * c + 1e-9,
                "{}: p(rho0, 0) = {p}",
                m.name
            );
        }
        for metal in [
            "tantalum",
            "al2024",
            "al6061_t6",
            "steel_4340",
            "copper_ofhc",
        ] {
            let m = lib.get(metal).expect("metal");
            assert!(
                m.shear_modulus.is_some() && m.yield_stress.is_some(),
                "{metal}"
            );
            assert!(matches!(m.eos, Eos::MieGruneisen(_)));
        }
        assert!(lib.require("unobtainium").is_err());
    }

    #[test]
    fn steinberg_aluminium_matches_the_flyer_plate_reference() {
        // Symmetric flyer plate at 1 km/s, Rankine–Hugoniot with Steinberg's 2024 Hugoniot
        // (c0 = 5328 m/s, s = 1.338, ρ0 = 2785): at up = 500 m/s, Us = 5997 m/s, P = 8.351 GPa.
        let lib = MaterialLibrary::builtin().expect("parses");
        let Some(Eos::MieGruneisen(mg)) = lib.get("al2024").map(|m| &m.eos) else {
            panic!("al2024 is Mie-Gruneisen");
        };
        let (rho_h, p_h, e_h) = mg.hugoniot_state(500.0);
        assert!((p_h - 8.351e9).abs() < 1e-3 * 8.351e9);
        assert!((mg.pressure(rho_h, e_h) - p_h).abs() < 1e-9 * p_h);
    }

    #[test]
    fn a_typo_in_an_eos_table_is_rejected() {
        let text = "[[material]]\nname = \"x\"\nrho0 = 1000\nsource = \"test\"\n\
                    [material.eos]\nmodel = \"mie_gruneisen\"\nrho0 = 1000\nc0 = 1650\n\
                    s = 1.92\ngamma0 = 0.1\ngama0 = 0.1\n";
        let err = MaterialLibrary::from_toml_str(text, "test").expect_err("typo");
        assert!(err.to_string().contains("gama0"), "{err}");
        let dup = "[[material]]\nname = \"g\"\nrho0 = 1\nsource = \"t\"\n\
                   eos = { model = \"ideal_gas\", gamma = 1.4 }\n";
        let err = MaterialLibrary::from_toml_str(&format!("{dup}{dup}"), "test").expect_err("dup");
        assert!(matches!(err, MaterialError::Duplicate { .. }));
    }

    #[test]
    fn format_shows_readable_units_and_sources() {
        let lib = MaterialLibrary::builtin().expect("parses");
        let text = format_library(&lib);
        assert!(text.contains("al2024  rho0 2.785 g/cm^3"), "{text}");
        assert!(text.contains("c0 5.328 km/s"), "{text}");
        assert!(text.contains("G 28.6 GPa"), "{text}");
        assert!(text.contains("A 75.2 GPa"), "{text}");
        assert_eq!(text.matches("  source    ").count(), lib.len());
    }
}
