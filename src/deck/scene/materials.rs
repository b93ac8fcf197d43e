//! The scene's material table: the deck's `[materials]` entries first (in key order, each a
//! library material with overrides), then the library materials that bodies, fills or
//! satellite links name directly, each added once, on first use.

use super::err;
use crate::deck::DeckError;
use crate::material::{Material, MaterialLibrary};
use std::path::Path;

/// Materials in index order and their deck names, with the library that fills them.
pub(super) struct MaterialTable<'f> {
    file: &'f Path,
    library: MaterialLibrary,
    pub materials: Vec<Material>,
    pub names: Vec<String>,
}

impl<'f> MaterialTable<'f> {
    /// The deck's `[materials]` resolved against the built-in library.
    pub fn new(
        file: &'f Path,
        deck_materials: &std::collections::BTreeMap<String, toml::Table>,
    ) -> Result<Self, DeckError> {
        let library = MaterialLibrary::builtin().map_err(|e| DeckError::Invalid {
            file: file.to_path_buf(),
            key: "materials".into(),
            message: format!("the built-in material library is broken: {e}"),
        })?;
        let mut table = Self {
            file,
            library,
            materials: Vec::new(),
            names: Vec::new(),
        };
        for (name, entry) in deck_materials {
            let m = table.deck_entry(name, entry)?;
            table.materials.push(m);
            table.names.push(name.clone());
        }
        Ok(table)
    }

    /// The library's names, for the messages.
    fn known(&self) -> String {
        self.library.names().collect::<Vec<_>>().join(", ")
    }

    /// One `[materials.<name>]` entry: `base` (a library name) with the other keys as
    /// overrides.
    fn deck_entry(&self, name: &str, entry: &toml::Table) -> Result<Material, DeckError> {
        let file = self.file;
        let key = format!("materials.{name}");
        let base = match entry.get("base") {
            Some(toml::Value::String(b)) => b.clone(),
            Some(other) => {
                return Err(err(
                    file,
                    format!("{key}.base"),
                    "a library material name",
                    other,
                ))
            }
            None => {
                return Err(err(
                    file,
                    format!("{key}.base"),
                    &format!(
                        "the library material to start from (one of: {})",
                        self.known()
                    ),
                    "nothing",
                ))
            }
        };
        let lib = self.library.get(&base).ok_or_else(|| {
            err(
                file,
                format!("{key}.base"),
                &format!("one of: {}", self.known()),
                format!("{base:?}"),
            )
        })?;
        let mut overrides = entry.clone();
        overrides.remove("base");
        let mut m = lib
            .with_overrides(&overrides)
            .map_err(|e| DeckError::Invalid {
                file: file.to_path_buf(),
                key: key.clone(),
                message: e.to_string(),
            })?;
        m.name = name.to_string();
        Ok(m)
    }

    /// The index of material `name` (a deck key, else a library material, added on first
    /// use); `key` names the deck key that asked, for the error.
    pub fn index_of(&mut self, name: &str, key: String) -> Result<u32, DeckError> {
        if let Some(k) = self.names.iter().position(|n| n == name) {
            return Ok(k as u32);
        }
        match self.library.get(name) {
            Some(m) => {
                self.materials.push(m.clone());
                self.names.push(name.to_string());
                Ok((self.materials.len() - 1) as u32)
            }
            None => Err(err(
                self.file,
                key,
                &format!(
                    "a [materials] key or a library material (one of: {})",
                    self.known()
                ),
                format!("{name:?}"),
            )),
        }
    }

    /// Every material's strength and damage models resolved against the material (their
    /// parameters checked), the error naming `materials.<name>.strength` or `.damage`.
    pub fn resolve_models(&self) -> Result<(), DeckError> {
        for (m, name) in self.materials.iter().zip(&self.names) {
            if let Some(st) = &m.strength {
                st.resolve(m).map_err(|e| DeckError::Invalid {
                    file: self.file.to_path_buf(),
                    key: format!("materials.{name}.strength"),
                    message: e.to_string(),
                })?;
            }
            if let Some(d) = &m.damage {
                d.resolve(m).map_err(|e| DeckError::Invalid {
                    file: self.file.to_path_buf(),
                    key: format!("materials.{name}.damage"),
                    message: e.to_string(),
                })?;
            }
        }
        Ok(())
    }
}
