//! Where a point lies relative to a shape ([`Region`], [`classify`]): a lattice point is in the
//! shape's wall or solid, in a container's interior (its fill), or outside.

use super::shape::{Axis, Shape};

/// Where a point lies relative to a shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Region {
    /// Not in the shape.
    Outside,
    /// In the shape's material (or its wall, for containers).
    Solid,
    /// In a container's interior.
    Fill,
}

/// Classifies point `x` (length `dim`) against a checked shape.
pub fn classify(shape: &Shape, x: &[f64]) -> Region {
    let dim = x.len();
    let solid_or_fill = |inside_outer: bool, inside_inner: bool| match (inside_outer, inside_inner)
    {
        (false, _) => Region::Outside,
        (true, true) => Region::Fill,
        (true, false) => Region::Solid,
    };
    match shape {
        Shape::Box { min, max, wall } => {
            let inside = (0..dim).all(|k| x[k] >= min[k] && x[k] <= max[k]);
            let inner =
                wall.is_some_and(|w| (0..dim).all(|k| x[k] > min[k] + w && x[k] < max[k] - w));
            solid_or_fill(inside, inner)
        }
        Shape::Circle {
            center,
            radius,
            wall,
        } => {
            let r = dist(x, center);
            solid_or_fill(r <= *radius, wall.is_some_and(|w| r < radius - w))
        }
        Shape::Ring {
            center,
            inner_radius,
            outer_radius,
            axis,
            length,
        } => {
            let (r, along) = radial(x, center, *axis);
            let in_len = dim < 3 || along.abs() <= 0.5 * length.unwrap_or(0.0);
            solid_or_fill(r <= *outer_radius && in_len, r < *inner_radius)
        }
        Shape::Cylinder {
            center,
            radius,
            length,
            axis,
            wall,
        } => {
            let (r, along) = radial(x, center, *axis);
            let inside = r <= *radius && along.abs() <= 0.5 * length;
            let inner = wall.is_some_and(|w| r < radius - w && along.abs() < 0.5 * length - w);
            solid_or_fill(inside, inner)
        }
        Shape::Polygon { points, wall } => {
            let inside = point_in_polygon(x, points);
            let inner = inside && wall.is_some_and(|w| distance_to_outline(x, points) > w);
            solid_or_fill(inside, inner)
        }
        Shape::Polyline { points, thickness } => {
            if in_polyline(x, points, *thickness) {
                Region::Solid
            } else {
                Region::Outside
            }
        }
    }
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(p, q)| (p - q) * (p - q))
        .sum::<f64>()
        .sqrt()
}

/// Distance from the axis through `c` and the coordinate along it (2D: distance from `c`).
fn radial(x: &[f64], c: &[f64], axis: Axis) -> (f64, f64) {
    if x.len() < 3 {
        return (dist(x, c), 0.0);
    }
    let a = axis.index();
    let r2: f64 = (0..3)
        .filter(|&k| k != a)
        .map(|k| (x[k] - c[k]).powi(2))
        .sum();
    (r2.sqrt(), x[a] - c[a])
}

/// Even–odd rule.
fn point_in_polygon(x: &[f64], pts: &[Vec<f64>]) -> bool {
    let mut inside = false;
    let n = pts.len();
    let mut j = n - 1;
    for i in 0..n {
        let (xi, yi, xj, yj) = (pts[i][0], pts[i][1], pts[j][0], pts[j][1]);
        if (yi > x[1]) != (yj > x[1]) && x[0] < (xj - xi) * (x[1] - yi) / (yj - yi) + xi {
            inside = !inside;
        }
        j = i;
    }
    inside
}

/// Distance from `x` to the closed outline through `pts` (the nearest point of any edge).
fn distance_to_outline(x: &[f64], pts: &[Vec<f64>]) -> f64 {
    let n = pts.len();
    (0..n)
        .map(|i| {
            let (a, b) = (&pts[i], &pts[(i + 1) % n]);
            let (ex, ey) = (b[0] - a[0], b[1] - a[1]);
            let (px, py) = (x[0] - a[0], x[1] - a[1]);
            let len2 = ex * ex + ey * ey;
            let t = if len2 > 0.0 {
                ((px * ex + py * ey) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            (px - t * ex).hypot(py - t * ey)
        })
        .fold(f64::INFINITY, f64::min)
}

/// Union of plates of `t` centred on each segment (square ends) and discs of diameter `t` at the
/// interior vertices (so that joints have no notch).
fn in_polyline(x: &[f64], pts: &[Vec<f64>], t: f64) -> bool {
    let half = 0.5 * t;
    for w in pts.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len = (dx * dx + dy * dy).sqrt();
        if len == 0.0 {
            continue;
        }
        let (ux, uy) = (dx / len, dy / len);
        let (px, py) = (x[0] - a[0], x[1] - a[1]);
        let along = px * ux + py * uy;
        let across = -px * uy + py * ux;
        if (0.0..=len).contains(&along) && across.abs() <= half {
            return true;
        }
    }
    pts[1..pts.len() - 1].iter().any(|v| dist(x, v) <= half)
}

#[cfg(test)]
mod tests {
    use super::super::check;
    use super::*;

    fn square(wall: Option<f64>) -> Shape {
        let points = vec![
            vec![0.0, 0.0],
            vec![2.0, 0.0],
            vec![2.0, 2.0],
            vec![0.0, 2.0],
        ];
        Shape::Polygon { points, wall }
    }

    #[test]
    fn a_hollow_polygon_is_wall_within_its_thickness_of_the_outline_and_fill_deeper() {
        let s = square(Some(0.25));
        assert_eq!(classify(&s, &[1.0, 1.0]), Region::Fill);
        assert_eq!(classify(&s, &[1.0, 0.2]), Region::Solid);
        assert_eq!(classify(&s, &[0.1, 1.9]), Region::Solid);
        assert_eq!(classify(&s, &[1.0, 0.3]), Region::Fill);
        assert_eq!(classify(&s, &[2.1, 1.0]), Region::Outside);
        assert_eq!(classify(&square(None), &[1.0, 1.0]), Region::Solid);
        assert!(check(&square(Some(0.0)), 2).is_err_and(|(key, ..)| key == "wall"));
    }
}
