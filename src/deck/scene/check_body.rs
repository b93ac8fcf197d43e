//! Checks of one `[[bodies]]` entry against the deck's dimension.

use super::super::schema::Body;
use super::super::DeckError;
use super::err;
use crate::geometry;
use std::path::Path;

/// Checks spacing, shape, velocity, density and initial state of body `b`.
pub(super) fn check_body(file: &Path, b: usize, body: &Body, dim: usize) -> Result<(), DeckError> {
    let key = |k: &str| format!("bodies[{b}].{k}");
    if !(body.spacing > 0.0) {
        return Err(err(file, key("spacing"), "a positive length", body.spacing));
    }
    geometry::check(&body.shape, dim)
        .map_err(|(k, e, f)| err(file, key(&format!("shape.{k}")), &e, f))?;
    let (lo, hi) = geometry::bounds(&body.shape, dim);
    let cells: f64 = (0..dim)
        .map(|k| ((hi[k] - lo[k]) / body.spacing).ceil().max(1.0))
        .product();
    if cells > 2e8 {
        return Err(err(
            file,
            key("spacing"),
            "a spacing giving at most 2e8 lattice points in the shape's bounding box",
            format!("{} (≈{cells:.2e} points)", body.spacing),
        ));
    }
    if let Some(v) = &body.velocity {
        match (&v.vector, v.speed) {
            (Some(vec), None) => {
                if vec.len() != dim {
                    return Err(err(
                        file,
                        key("velocity.vector"),
                        &format!("{dim} components"),
                        vec.len(),
                    ));
                }
                if v.direction.is_some() || v.elevation.is_some() {
                    return Err(err(
                        file,
                        key("velocity"),
                        "either `vector` or `speed` with `direction`",
                        "both",
                    ));
                }
            }
            (None, Some(_)) => {
                if dim < 3 && v.elevation.is_some() {
                    return Err(err(
                        file,
                        key("velocity.elevation"),
                        "no elevation below 3D",
                        "an elevation",
                    ));
                }
            }
            (Some(_), Some(_)) => {
                return Err(err(
                    file,
                    key("velocity"),
                    "either `vector` or `speed`, not both",
                    "both",
                ))
            }
            (None, None) => {
                return Err(err(
                    file,
                    key("velocity"),
                    "`speed` (with `direction`) or `vector`",
                    "neither",
                ))
            }
        }
    }
    if let Some(rho) = body.density {
        if !(rho > 0.0) {
            return Err(err(file, key("density"), "a positive density", rho));
        }
    }
    if body.pressure.is_some() && body.internal_energy.is_some() {
        return Err(err(
            file,
            key("pressure"),
            "either `pressure` or `internal_energy`",
            "both",
        ));
    }
    Ok(())
}
