//! `[[walls]]`: rigid planar walls of a deck, checked and resolved into the solver's
//! [`Walls`] (mirror ghost particles, `sph::walls`).

use super::DeckError;
use crate::sph::particles::Particles;
use crate::sph::walls::{Wall, WallCondition, Walls, MAX_WALLS};
use crate::units::de;
use serde::Deserialize;
use std::path::Path;

/// `[[walls]]`: a plane through `point` whose `normal` points into the matter.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// A point of the plane: D lengths.
    #[serde(deserialize_with = "de::length_vec")]
    pub point: Vec<f64>,
    /// The normal into the matter: D numbers, any non-zero length.
    pub normal: Vec<f64>,
    /// `free_slip` (default) or `no_slip`.
    #[serde(default)]
    pub condition: WallCondition,
}

/// Checks every wall of a deck (count, dimensions, normals, the solver options it needs) and
/// resolves them.
pub fn check(
    file: &Path,
    walls: &[WallSpec],
    dim: usize,
    sph: &super::schema::SphSection,
) -> Result<Walls, DeckError> {
    let bad = |key: String, expected: &str, found: String| {
        Err(DeckError::invalid(file, key, expected, &found))
    };
    if walls.len() > MAX_WALLS {
        return bad(
            "walls".into(),
            &format!("at most {MAX_WALLS} walls"),
            format!("{}", walls.len()),
        );
    }
    if !walls.is_empty() && sph.corrected_gradient {
        return bad(
            "sph.corrected_gradient".into(),
            "false with [[walls]] (the wall ghosts have no gradient-correction terms)",
            "true".into(),
        );
    }
    if !walls.is_empty() && sph.artificial_stress.is_some() {
        return bad(
            "sph.artificial_stress".into(),
            "absent with [[walls]] (the wall ghosts have no artificial-stress terms)",
            "a table".into(),
        );
    }
    let mut list = Vec::with_capacity(walls.len());
    for (k, w) in walls.iter().enumerate() {
        if w.point.len() != dim || !w.point.iter().all(|c| c.is_finite()) {
            return bad(
                format!("walls[{k}].point"),
                &format!("{dim} finite lengths"),
                format!("{:?}", w.point),
            );
        }
        let norm = w.normal.iter().map(|c| c * c).sum::<f64>().sqrt();
        if w.normal.len() != dim || !(norm > 0.0 && norm.is_finite()) {
            return bad(
                format!("walls[{k}].normal"),
                &format!("{dim} finite numbers, not all zero"),
                format!("{:?}", w.normal),
            );
        }
        let mut wall = Wall {
            condition: w.condition,
            ..Wall::default()
        };
        wall.point[..dim].copy_from_slice(&w.point);
        wall.normal[..dim].copy_from_slice(&w.normal);
        list.push(wall);
    }
    // Both checks above are the conditions of `Walls::new`.
    Walls::new(&list).ok_or_else(|| DeckError::invalid(file, "walls", "valid walls", "others"))
}

/// Refuses a scene with a particle on or behind a wall: the ghosts mirror the matter on the
/// side the normal points to.
pub fn check_particles<const D: usize>(
    file: &Path,
    walls: &Walls,
    p: &Particles<D>,
) -> Result<(), DeckError> {
    for (k, w) in walls.as_slice().iter().enumerate() {
        let behind = (0..p.len()).find(|&i| {
            let d: f64 = (0..D).map(|c| (p.x[i][c] - w.point[c]) * w.normal[c]).sum();
            !(d > 0.0)
        });
        if let Some(i) = behind {
            return Err(DeckError::invalid(
                file,
                format!("walls[{k}]"),
                "every particle strictly on the side its normal points to",
                &format!(
                    "a particle of body {} at {:?}, on or behind the wall",
                    p.body[i],
                    p.x[i].as_slice()
                ),
            ));
        }
    }
    Ok(())
}
