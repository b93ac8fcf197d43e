//! Shapes and axes of bodies (deck `[[bodies]]` `shape`, satellite lattices): their checks
//! against the dimension and their bounding boxes. A shape is parsed from a deck with units
//! ([`crate::units::de`]) but knows nothing of decks: the key a check names is the shape's own.

use crate::units::de;
use serde::Deserialize;

/// Axis of a cylinder or tube.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// Along x.
    X,
    /// Along y.
    Y,
    /// Along z.
    Z,
}

impl Axis {
    /// Index of the axis.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
}

fn default_axis() -> Axis {
    Axis::Z
}

/// Shapes, tagged by `type`. Coordinates are lists of D lengths.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Shape {
    /// Axis-aligned box (a segment in 1D, a rectangle in 2D); with `wall`, a hollow box.
    #[serde(alias = "rectangle", alias = "segment")]
    Box {
        /// Lower corner.
        #[serde(deserialize_with = "de::length_vec")]
        min: Vec<f64>,
        /// Upper corner.
        #[serde(deserialize_with = "de::length_vec")]
        max: Vec<f64>,
        /// Wall thickness of a hollow box (its interior takes the body's `fill`).
        #[serde(default, deserialize_with = "de::opt_length")]
        wall: Option<f64>,
    },
    /// Disk (2D) or sphere (3D); with `wall`, a ring or spherical shell.
    #[serde(alias = "disk", alias = "sphere")]
    Circle {
        /// Centre.
        #[serde(deserialize_with = "de::length_vec")]
        center: Vec<f64>,
        /// Radius.
        #[serde(deserialize_with = "de::length")]
        radius: f64,
        /// Wall thickness of a shell (its interior takes the body's `fill`).
        #[serde(default, deserialize_with = "de::opt_length")]
        wall: Option<f64>,
    },
    /// Annulus (2D) or, in 3D, a tube along `axis` of length `length`.
    #[serde(alias = "tube")]
    Ring {
        /// Centre.
        #[serde(deserialize_with = "de::length_vec")]
        center: Vec<f64>,
        /// Inner radius.
        #[serde(deserialize_with = "de::length")]
        inner_radius: f64,
        /// Outer radius.
        #[serde(deserialize_with = "de::length")]
        outer_radius: f64,
        /// 3D: axis of the tube (default z).
        #[serde(default = "default_axis")]
        axis: Axis,
        /// 3D: length of the tube.
        #[serde(default, deserialize_with = "de::opt_length")]
        length: Option<f64>,
    },
    /// Solid cylinder, 3D, along `axis`; with `wall`, a closed can.
    Cylinder {
        /// Centre.
        #[serde(deserialize_with = "de::length_vec")]
        center: Vec<f64>,
        /// Radius.
        #[serde(deserialize_with = "de::length")]
        radius: f64,
        /// Length along the axis.
        #[serde(deserialize_with = "de::length")]
        length: f64,
        /// Axis (default z).
        #[serde(default = "default_axis")]
        axis: Axis,
        /// Wall thickness of a can.
        #[serde(default, deserialize_with = "de::opt_length")]
        wall: Option<f64>,
    },
    /// Polygon (2D), vertices in order; with `wall`, a hollow polygon: the points within `wall`
    /// of its boundary are the body's material and the deeper ones its `fill`, on one lattice
    /// (a filled casing of any outline, such as the paper's liquid-filled pellet of Figure 5).
    Polygon {
        /// Vertices.
        #[serde(deserialize_with = "de::point_list")]
        points: Vec<Vec<f64>>,
        /// Wall thickness of a hollow polygon (its interior takes the body's `fill`).
        #[serde(default, deserialize_with = "de::opt_length")]
        wall: Option<f64>,
    },
    /// Thick polyline (2D): plates of `thickness` centred on each segment, joined at the
    /// vertices — a frame like the paper's.
    Polyline {
        /// Vertices.
        #[serde(deserialize_with = "de::point_list")]
        points: Vec<Vec<f64>>,
        /// Plate thickness.
        #[serde(deserialize_with = "de::length")]
        thickness: f64,
    },
}

/// Checks vector lengths and positivity against the dimension; returns (key, expected, found).
pub fn check(shape: &Shape, dim: usize) -> Result<(), (String, String, String)> {
    let vec_len = |key: &str, v: &[f64]| {
        if v.len() == dim {
            Ok(())
        } else {
            Err((
                key.to_string(),
                format!("{dim} coordinates (the simulation's dimension)"),
                format!("{}", v.len()),
            ))
        }
    };
    let positive = |key: &str, v: f64| {
        if v > 0.0 {
            Ok(())
        } else {
            Err((key.to_string(), "a positive length".into(), format!("{v}")))
        }
    };
    let only = |dims: &[usize], what: &str| {
        if dims.contains(&dim) {
            Ok(())
        } else {
            Err((
                "type".to_string(),
                format!("a shape available in {dim}D ({what} is for {dims:?}D)"),
                what.to_string(),
            ))
        }
    };
    match shape {
        Shape::Box { min, max, wall } => {
            vec_len("min", min)?;
            vec_len("max", max)?;
            for k in 0..dim {
                if max[k] <= min[k] {
                    return Err((
                        format!("max[{k}]"),
                        format!("greater than min[{k}] = {}", min[k]),
                        format!("{}", max[k]),
                    ));
                }
            }
            if let Some(w) = wall {
                positive("wall", *w)?;
            }
        }
        Shape::Circle {
            center,
            radius,
            wall,
        } => {
            vec_len("center", center)?;
            positive("radius", *radius)?;
            if let Some(w) = wall {
                positive("wall", *w)?;
            }
        }
        Shape::Ring {
            center,
            inner_radius,
            outer_radius,
            length,
            ..
        } => {
            only(&[2, 3], "ring")?;
            vec_len("center", center)?;
            positive("outer_radius", *outer_radius)?;
            if !(*inner_radius >= 0.0 && inner_radius < outer_radius) {
                return Err((
                    "inner_radius".into(),
                    "a length in [0, outer_radius)".into(),
                    format!("{inner_radius}"),
                ));
            }
            if dim == 3 {
                match length {
                    Some(l) => positive("length", *l)?,
                    None => {
                        return Err((
                            "length".into(),
                            "the tube's length (required in 3D)".into(),
                            "nothing".into(),
                        ))
                    }
                }
            }
        }
        Shape::Cylinder {
            center,
            radius,
            length,
            wall,
            ..
        } => {
            only(&[3], "cylinder")?;
            vec_len("center", center)?;
            positive("radius", *radius)?;
            positive("length", *length)?;
            if let Some(w) = wall {
                positive("wall", *w)?;
            }
        }
        Shape::Polygon { points, wall } => {
            only(&[2], "polygon")?;
            if let Some(w) = wall {
                positive("wall", *w)?;
            }
            if points.len() < 3 {
                return Err((
                    "points".into(),
                    "at least 3 vertices".into(),
                    format!("{}", points.len()),
                ));
            }
            for (i, p) in points.iter().enumerate() {
                vec_len(&format!("points[{i}]"), p)?;
            }
        }
        Shape::Polyline { points, thickness } => {
            only(&[2], "polyline")?;
            positive("thickness", *thickness)?;
            if points.len() < 2 {
                return Err((
                    "points".into(),
                    "at least 2 vertices".into(),
                    format!("{}", points.len()),
                ));
            }
            for (i, p) in points.iter().enumerate() {
                vec_len(&format!("points[{i}]"), p)?;
            }
        }
    }
    Ok(())
}

/// Axis-aligned bounding box (min, max) of a checked shape in `dim` dimensions.
pub fn bounds(shape: &Shape, dim: usize) -> (Vec<f64>, Vec<f64>) {
    match shape {
        Shape::Box { min, max, .. } => (min.clone(), max.clone()),
        Shape::Circle { center, radius, .. } => (
            center.iter().map(|c| c - radius).collect(),
            center.iter().map(|c| c + radius).collect(),
        ),
        Shape::Ring {
            center,
            outer_radius,
            axis,
            length,
            ..
        } => cylinder_bounds(center, *outer_radius, length.unwrap_or(0.0), *axis, dim),
        Shape::Cylinder {
            center,
            radius,
            length,
            axis,
            ..
        } => cylinder_bounds(center, *radius, *length, *axis, dim),
        Shape::Polygon { points, .. } => points_bounds(points, 0.0),
        Shape::Polyline { points, thickness } => points_bounds(points, 0.5 * thickness),
    }
}

fn cylinder_bounds(c: &[f64], r: f64, len: f64, axis: Axis, dim: usize) -> (Vec<f64>, Vec<f64>) {
    let mut lo: Vec<f64> = c.iter().map(|x| x - r).collect();
    let mut hi: Vec<f64> = c.iter().map(|x| x + r).collect();
    if dim == 3 {
        let a = axis.index();
        lo[a] = c[a] - 0.5 * len;
        hi[a] = c[a] + 0.5 * len;
    }
    (lo, hi)
}

fn points_bounds(points: &[Vec<f64>], grow: f64) -> (Vec<f64>, Vec<f64>) {
    let mut lo = vec![f64::INFINITY; 2];
    let mut hi = vec![f64::NEG_INFINITY; 2];
    for p in points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k] - grow);
            hi[k] = hi[k].max(p[k] + grow);
        }
    }
    (lo, hi)
}
