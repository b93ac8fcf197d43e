//! One case of a matrix: the base deck with the case's keys set (and its obliquity turned),
//! checked as an ordinary deck; errors name the matrix file, the case and the key.

use super::matrix::{Assignment, Case, Param, BASE_KEY, OBLIQUITY_KEY};
use super::SweepError;
use crate::deck;
use crate::io::checkpoint::deck_hash;
use crate::units::{parse_quantity, Dim};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use toml::Value;

/// Where a case comes from: the matrix file, its folder, the case's index and name, and the
/// projectile body that `obliquity` turns.
pub(super) struct CaseCtx<'a> {
    pub file: &'a Path,
    pub dir: &'a Path,
    pub index: usize,
    pub name: &'a str,
    pub projectile: usize,
}

impl CaseCtx<'_> {
    pub(super) fn err(&self, key: impl Into<String>, message: impl Into<String>) -> SweepError {
        SweepError::Case {
            file: self.file.to_path_buf(),
            case: self.index,
            name: self.name.to_string(),
            key: key.into(),
            message: message.into(),
        }
    }

    /// `default_base`: the block's or the matrix's base deck and the key that gives it.
    pub(super) fn build(
        &self,
        default_base: (Option<&String>, &str),
        target: Option<&String>,
        assign: &[Assignment],
        params: Vec<Param>,
        bases: &mut BTreeMap<PathBuf, Value>,
    ) -> Result<Case, SweepError> {
        let mut keys: Vec<&str> = Vec::new();
        for (k, _, _) in assign {
            if keys.contains(&k.as_str()) {
                return Err(self.err(k.clone(), "is set twice (by a listed case and an axis)"));
            }
            keys.push(k);
        }
        let base_rel = match assign.iter().find(|a| a.0 == BASE_KEY) {
            Some((_, Value::String(s), _)) => s.clone(),
            Some((_, v, _)) => {
                return Err(self.err(BASE_KEY, format!("expected a deck file name, found {v}")))
            }
            None => default_base.0.cloned().ok_or_else(|| {
                self.err(
                    default_base.1,
                    "a base deck: `[matrix] base` (or the study's `base`), or a `base` axis or \
                     case setting",
                )
            })?,
        };
        let base = self.dir.join(&base_rel);
        if !bases.contains_key(&base) {
            let text = std::fs::read_to_string(&base).map_err(|e| {
                self.err(
                    BASE_KEY,
                    format!("cannot read deck {}: {e}", base.display()),
                )
            })?;
            let v =
                deck::parse_value(&base, &text).map_err(|e| self.err(BASE_KEY, e.to_string()))?;
            bases.insert(base.clone(), v);
        }
        let mut value = bases.get(&base).cloned().unwrap_or(Value::Boolean(false));
        if let Some((_, theta, _)) = assign.iter().find(|a| a.0 == OBLIQUITY_KEY) {
            self.turn(&mut value, theta)?;
        }
        for (key, v, _) in assign {
            if key == BASE_KEY || key == OBLIQUITY_KEY {
                continue;
            }
            for k in deck::expand_wildcard(&value, key).map_err(|m| self.err(key.clone(), m))? {
                deck::set_key(&mut value, &k, v.clone()).map_err(|m| self.err(k.clone(), m))?;
            }
        }
        let deck_text = toml::to_string(&value)
            .map_err(|e| self.err("(deck)", format!("cannot write it as TOML: {e}")))?;
        let check = |e: deck::DeckError| match &e {
            deck::DeckError::Invalid { key, .. } => self.err(key.clone(), e.to_string()),
            _ => self.err("(deck)", e.to_string()),
        };
        let parsed = deck::from_value(&base, value).map_err(check)?;
        let scene = deck::build_scene(&base, parsed).map_err(check)?;
        if let Some(t) = target {
            if !(0..scene.body_count()).any(|b| scene.body_name(b) == Some(t.as_str())) {
                return Err(self.err(
                    "metrics.target",
                    format!("the deck {} has no body named {t:?}", base.display()),
                ));
            }
        }
        if self.projectile >= scene.body_count() {
            return Err(self.err(
                "matrix.projectile",
                format!(
                    "a body index below {}, found {}",
                    scene.body_count(),
                    self.projectile
                ),
            ));
        }
        Ok(Case {
            index: self.index,
            name: self.name.to_string(),
            params,
            base,
            hash: format!("{:016x}", deck_hash(&deck_text)),
            deck_text,
            dimension: scene.dimension(),
        })
    }

    /// Adds the obliquity `theta` to the projectile's velocity direction.
    fn turn(&self, value: &mut Value, theta: &Value) -> Result<(), SweepError> {
        let angle = |v: &Value, what: &str| -> Result<f64, SweepError> {
            match v {
                Value::String(s) => parse_quantity(s, Dim::ANGLE)
                    .map_err(|e| self.err(what.to_string(), e.to_string())),
                Value::Integer(i) => Ok(*i as f64),
                Value::Float(x) if x.is_finite() => Ok(*x),
                other => Err(self.err(
                    what.to_string(),
                    format!("expected an angle, found {other}"),
                )),
            }
        };
        let theta = angle(theta, OBLIQUITY_KEY)?;
        let key = format!("bodies[{}].velocity", self.projectile);
        let vel = deck::get_key(value, &key)
            .and_then(Value::as_table)
            .ok_or_else(|| {
                self.err(
                    OBLIQUITY_KEY,
                    format!("needs `{key}` in the base deck, with speed and direction"),
                )
            })?;
        if vel.contains_key("vector") {
            return Err(self.err(
                OBLIQUITY_KEY,
                format!("needs `{key}` as speed and direction, not as a vector"),
            ));
        }
        let dir0 = match vel.get("direction") {
            None => 0.0,
            Some(v) => angle(v, &format!("{key}.direction"))?,
        };
        deck::set_key(
            value,
            &format!("{key}.direction"),
            Value::Float(dir0 + theta),
        )
        .map_err(|m| self.err(OBLIQUITY_KEY, m))
    }
}
