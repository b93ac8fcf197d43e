//! Neighbour search: a cell list rebuilt every step, with particles sorted by cell.
//!
//! Cells are cubes of side at least `2 h_max` (the kernel support of the widest pair, since the
//! pair smoothing length is h_ij = (h_i + h_j)/2 ≤ h_max), so every neighbour of a particle lies in
//! its own cell or one of the 3^D − 1 adjacent ones. Particles are reordered by a stable counting
//! sort on their cell index, so a cell is a contiguous slot range and the pair loops walk memory
//! in order. The neighbour list is stored compressed (CSR): `offsets[i]..offsets[i+1]` indexes
//! `neighbors`, in cell order then slot order, which makes every gather loop deterministic and
//! independent of the number of threads.
//!
//! A pair (i, j ≠ i) are neighbours when r_ij < h_i + h_j = 2 h_ij (strictly: W vanishes at 2h).

use super::particles::{Particles, Vector};
use rayon::prelude::*;

/// Upper bound on the number of cells, as a multiple of the particle count: a scene whose
/// particles spread far apart gets larger cells rather than a huge empty grid.
const MAX_CELLS_PER_PARTICLE: usize = 8;

/// A uniform grid of cells over the particles' bounding box.
#[derive(Clone, Debug)]
pub struct CellGrid<const D: usize> {
    /// Lower corner of the grid, m.
    pub origin: Vector<D>,
    /// Cell side, m (≥ 2 h_max).
    pub cell_size: f64,
    /// Number of cells along each axis.
    pub dims: [usize; D],
    /// `cell_start[c]..cell_start[c+1]` are the slots of cell `c` after sorting.
    pub cell_start: Vec<u32>,
}

/// Neighbour lists in compressed sparse row form (self excluded).
#[derive(Clone, Debug, Default)]
pub struct NeighborList {
    /// `offsets[i]..offsets[i+1]` is the range of particle `i`'s neighbours in `neighbors`.
    pub offsets: Vec<u32>,
    /// Neighbour slots.
    pub neighbors: Vec<u32>,
}

impl NeighborList {
    /// The neighbours of slot `i`.
    #[inline(always)]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.neighbors[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }
    /// Total number of (directed) pairs.
    pub fn pairs(&self) -> usize {
        self.neighbors.len()
    }
}

impl<const D: usize> CellGrid<D> {
    fn cell_coords(&self, x: &Vector<D>) -> [usize; D] {
        let mut c = [0usize; D];
        for k in 0..D {
            let f = ((x[k] - self.origin[k]) / self.cell_size).floor();
            c[k] = (f.max(0.0) as usize).min(self.dims[k] - 1);
        }
        c
    }

    fn linear(&self, c: &[usize; D]) -> usize {
        let mut idx = 0;
        for k in (0..D).rev() {
            idx = idx * self.dims[k] + c[k];
        }
        idx
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.dims.iter().product()
    }
}

/// Builds the grid for the current positions, sorts the particles by cell (stable), and returns
/// the grid and the permutation applied (new slot k holds old slot `perm[k]`), if any, so that the
/// caller can reorder its own per-particle arrays alike. Non-finite positions are placed in the
/// first cell; the caller checks for them.
pub fn sort_by_cell<const D: usize>(p: &mut Particles<D>) -> (CellGrid<D>, Option<Vec<u32>>) {
    let n = p.len();
    let mut lo = Vector::<D>::repeat(f64::INFINITY);
    let mut hi = Vector::<D>::repeat(f64::NEG_INFINITY);
    for x in p.x.iter().filter(|x| x.iter().all(|c| c.is_finite())) {
        lo = lo.inf(x);
        hi = hi.sup(x);
    }
    if n == 0 || !lo[0].is_finite() {
        lo = Vector::<D>::zeros();
        hi = Vector::<D>::zeros();
    }
    let h_max =
        p.h.iter()
            .copied()
            .filter(|h| h.is_finite())
            .fold(0.0, f64::max);
    let extent = hi - lo;
    let mut cell_size = (2.0 * h_max)
        .max(extent.max() * 1e-9)
        .max(f64::MIN_POSITIVE);
    let limit = (MAX_CELLS_PER_PARTICLE * n).max(64);
    let dims = loop {
        let mut dims = [1usize; D];
        let mut total: f64 = 1.0;
        for k in 0..D {
            let d = (extent[k] / cell_size).floor() + 1.0;
            total *= d;
            dims[k] = d.min(usize::MAX as f64 / 4.0) as usize;
        }
        if total <= limit as f64 {
            break dims;
        }
        cell_size *= (total / limit as f64).powf(1.0 / D as f64).max(1.01);
    };
    let mut grid = CellGrid {
        origin: lo,
        cell_size,
        dims,
        cell_start: Vec::new(),
    };
    let ncells = grid.cells();
    let cell_of: Vec<u32> =
        p.x.par_iter()
            .map(|x| grid.linear(&grid.cell_coords(x)) as u32)
            .collect();
    // Stable counting sort by cell.
    let mut start = vec![0u32; ncells + 1];
    for &c in &cell_of {
        start[c as usize + 1] += 1;
    }
    for c in 0..ncells {
        start[c + 1] += start[c];
    }
    let mut next = start.clone();
    let mut perm = vec![0u32; n];
    for (i, &c) in cell_of.iter().enumerate() {
        perm[next[c as usize] as usize] = i as u32;
        next[c as usize] += 1;
    }
    grid.cell_start = start;
    if perm.iter().enumerate().any(|(k, &i)| k as u32 != i) {
        p.permute(&perm);
        (grid, Some(perm))
    } else {
        (grid, None)
    }
}

/// Offsets of the 3^D cells around (and including) a cell.
fn stencil<const D: usize>() -> Vec<[i64; D]> {
    let mut out = Vec::with_capacity(3usize.pow(D as u32));
    for k in 0..3usize.pow(D as u32) {
        let mut o = [0i64; D];
        let mut r = k;
        for c in o.iter_mut() {
            *c = (r % 3) as i64 - 1;
            r /= 3;
        }
        out.push(o);
    }
    // Order by linear offset so that cells are visited in memory order.
    out.sort_by_key(|o| o.iter().rev().fold(0i64, |acc, &c| acc * 4 + c));
    out
}

/// Finds every pair with r_ij < h_i + h_j, using a grid built by [`sort_by_cell`] for the
/// particles' current order. Deterministic: the same input gives the same lists on any number of
/// threads.
pub fn find_neighbors<const D: usize>(p: &Particles<D>, grid: &CellGrid<D>) -> NeighborList {
    let n = p.len();
    let st = stencil::<D>();
    const CHUNK: usize = 2048;
    let chunks: Vec<(Vec<u32>, Vec<u32>)> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|chunk| {
            let a = chunk * CHUNK;
            let b = (a + CHUNK).min(n);
            let mut counts = Vec::with_capacity(b - a);
            let mut list = Vec::with_capacity((b - a) * 32);
            for i in a..b {
                let before = list.len();
                let xi = p.x[i];
                let hi = p.h[i];
                let ci = grid.cell_coords(&xi);
                for o in &st {
                    let mut cj = [0usize; D];
                    let mut inside = true;
                    for k in 0..D {
                        let c = ci[k] as i64 + o[k];
                        if c < 0 || c >= grid.dims[k] as i64 {
                            inside = false;
                            break;
                        }
                        cj[k] = c as usize;
                    }
                    if !inside {
                        continue;
                    }
                    let cell = grid.linear(&cj);
                    let (s, e) = (grid.cell_start[cell], grid.cell_start[cell + 1]);
                    for j in s..e {
                        let ju = j as usize;
                        if ju == i {
                            continue;
                        }
                        let d = xi - p.x[ju];
                        let reach = hi + p.h[ju];
                        if d.norm_squared() < reach * reach {
                            list.push(j);
                        }
                    }
                }
                counts.push((list.len() - before) as u32);
            }
            (counts, list)
        })
        .collect();
    let total: usize = chunks.iter().map(|c| c.1.len()).sum();
    let mut offsets = Vec::with_capacity(n + 1);
    let mut neighbors = Vec::with_capacity(total);
    offsets.push(0u32);
    for (counts, list) in chunks {
        for c in counts {
            let last = *offsets.last().unwrap_or(&0);
            offsets.push(last + c);
        }
        neighbors.extend_from_slice(&list);
    }
    NeighborList { offsets, neighbors }
}

/// O(N²) oracle: every pair with r_ij < h_i + h_j, for tests.
pub fn find_neighbors_naive<const D: usize>(p: &Particles<D>) -> Vec<Vec<u32>> {
    (0..p.len())
        .map(|i| {
            (0..p.len())
                .filter(|&j| {
                    let d = p.x[i] - p.x[j];
                    let reach = p.h[i] + p.h[j];
                    j != i && d.norm_squared() < reach * reach
                })
                .map(|j| j as u32)
                .collect()
        })
        .collect()
}
