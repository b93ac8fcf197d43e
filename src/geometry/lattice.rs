//! The particle lattice of a shape: spacing Δx, `n_k = max(1, round((hi_k − lo_k)/Δx))` points
//! along each axis of its bounding box, centred in it (`centre − ½(n−1)Δx + kΔx`), so that a
//! body of volume V holds about V/Δx^D particles and a container's wall and fill share one
//! lattice. A deck body ([`crate::deck::scene`]) and a satellite component woken into SPH
//! ([`crate::coupling::wake`]) lay the same points.

use super::shape::{bounds, Shape};

/// The lattice of a shape's bounding box in `dim` (≤ 3) dimensions.
#[derive(Clone, Debug, PartialEq)]
pub struct Lattice {
    /// First point along each axis, m (unused axes 0).
    pub start: [f64; 3],
    /// Points along each axis (unused axes 1).
    pub count: [usize; 3],
    /// Spacing Δx, m.
    pub dx: f64,
    /// Dimension.
    pub dim: usize,
}

impl Lattice {
    /// The lattice of `shape` (checked) at spacing `dx` in `dim` dimensions.
    pub fn of(shape: &Shape, dim: usize, dx: f64) -> Self {
        let (lo, hi) = bounds(shape, dim);
        let mut start = [0.0; 3];
        let mut count = [1; 3];
        for k in 0..dim {
            count[k] = (((hi[k] - lo[k]) / dx).round() as usize).max(1);
            start[k] = 0.5 * (lo[k] + hi[k]) - 0.5 * (count[k] as f64 - 1.0) * dx;
        }
        Lattice {
            start,
            count,
            dx,
            dim,
        }
    }

    /// Points in all.
    pub fn len(&self) -> usize {
        self.count[..self.dim].iter().product()
    }

    /// True when the lattice has no point (never for a checked shape).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Coordinate of index `n` along `axis`, m.
    pub fn coordinate(&self, axis: usize, n: usize) -> f64 {
        self.start[axis] + n as f64 * self.dx
    }

    /// Writes the position of point `n` (x fastest, then y, then z) into `x[..dim]`.
    pub fn point(&self, n: usize, x: &mut [f64]) {
        let mut r = n;
        for (k, xk) in x.iter_mut().enumerate().take(self.dim) {
            *xk = self.coordinate(k, r % self.count[k]);
            r /= self.count[k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_box_lattice_is_centred_with_rounded_counts() {
        let s = Shape::Box {
            min: vec![0.0, 0.0],
            max: vec![1.0, 0.25],
            wall: None,
        };
        let l = Lattice::of(&s, 2, 0.1);
        assert_eq!(l.count[..2], [10, 3]);
        assert_eq!(l.len(), 30);
        let mut x = [0.0; 2];
        l.point(0, &mut x);
        assert!((x[0] - 0.05).abs() < 1e-15 && (x[1] - 0.025).abs() < 1e-15);
        l.point(29, &mut x);
        assert!((x[0] - 0.95).abs() < 1e-15 && (x[1] - 0.225).abs() < 1e-15);
    }
}
