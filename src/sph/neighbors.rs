//! Neighbour search: a cell list with particles sorted by cell (rebuilt when the Verlet list of
//! [`super::verlet`] no longer holds).
//!
//! Cells are cubes of side `2 h_max` (the kernel support of the widest pair, since the pair
//! smoothing length is h_ij = (h_i + h_j)/2 ≤ h_max), so every neighbour of a particle lies in its
//! own cell or one of the 3^D − 1 adjacent ones. The grid is sparse: only occupied cells are
//! stored, by their linear index over the bounding box, so a few particles flung a metre away
//! (MAGI Figure 5 spreads over 1.8 m × 0.4 m with 2.5 mm cells) cost nothing and never coarsen the
//! cells of the rest. Particles are reordered by (cell index, old slot), i.e. a stable sort on
//! the cell, so a cell is a contiguous slot range and the pair loops walk memory in order. The
//! neighbour list is stored compressed (CSR): `offsets[i]..offsets[i+1]` indexes `neighbors`, in
//! cell order then slot order, which makes every gather loop deterministic and independent of
//! the number of threads.
//!
//! A pair (i, j ≠ i) are neighbours when r_ij < h_i + h_j = 2 h_ij (strictly: W vanishes at 2h):
//! [`within`], the one test the search, the exact filter and the loops that filter Verlet
//! candidates themselves all use, so that they keep the same pairs to the bit.

use super::particles::{Particles, Vector};
use rayon::prelude::*;

/// Upper bound on the linear cell index: the grid's cells along all axes multiply to at most
/// this (a scene spread over more gets larger cells; 2^62 cells is 10⁶ km across at 1 mm in 2D).
const MAX_CELLS: f64 = (1u64 << 62) as f64;

/// A uniform grid of cells over the particles' bounding box, of which only the occupied cells
/// are stored.
#[derive(Clone, Debug)]
pub struct CellGrid<const D: usize> {
    /// Lower corner of the grid, m.
    pub origin: Vector<D>,
    /// Cell side, m (≥ 2 h_max).
    pub cell_size: f64,
    /// The space axis of each grid axis, grid axis 0 fastest in the linear index: the longest
    /// axis of the box is the slowest, so that the slabs of cells along it (the strips of
    /// [`NeighborList::strips`]) are as many as possible.
    pub axes: [usize; D],
    /// Number of cells along each grid axis.
    pub dims: [usize; D],
    /// Linear index of each occupied cell, increasing.
    pub keys: Vec<u64>,
    /// `cell_start[k]..cell_start[k+1]` are the slots of occupied cell `keys[k]` after sorting.
    pub cell_start: Vec<u32>,
}

/// Neighbour lists in compressed sparse row form (self excluded), each list in increasing slot
/// order (the search visits the stencil's slot ranges in order; [`super::pairs`] relies on it).
#[derive(Clone, Debug, Default)]
pub struct NeighborList {
    /// `offsets[i]..offsets[i+1]` is the range of particle `i`'s neighbours in `neighbors`.
    pub offsets: Vec<u32>,
    /// Neighbour slots.
    pub neighbors: Vec<u32>,
    /// Slot boundaries `0 = s_0 < s_1 < … = n` of strips such that every pair joins particles
    /// of one strip or of two consecutive strips: slabs of whole cell layers along the grid's
    /// slowest axis, about n/[`MAX_STRIPS`] particles each. Used by [`super::pairs`] to give
    /// each thread its own slots; empty when unknown (one strip).
    pub strips: Vec<u32>,
    /// `upper[i]..offsets[i+1]` are particle `i`'s neighbours j > i (found once per build, for
    /// the pair-once loops of [`super::pairs`]); empty when unknown.
    pub upper: Vec<u32>,
}

/// True when `xi` and `xj` are closer than `reach` (h_i + h_j, plus the skin in a Verlet
/// search): |x_i − x_j|² < reach², the neighbour test of the module doc.
#[inline(always)]
pub fn within<const D: usize>(xi: &Vector<D>, xj: &Vector<D>, reach: f64) -> bool {
    (xi - xj).norm_squared() < reach * reach
}

/// Largest number of strips: enough to balance a few dozen threads over two passes.
pub const MAX_STRIPS: usize = 32;

/// Smallest strip worth a task, in particles.
const MIN_STRIP: usize = 64;

impl NeighborList {
    /// The neighbours of slot `i`.
    #[inline(always)]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.neighbors[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }
    /// The neighbours j > i of slot `i` (the tail of its list, which is in slot order).
    #[inline(always)]
    pub fn upper_of(&self, i: usize) -> &[u32] {
        let end = self.offsets[i + 1] as usize;
        match self.upper.get(i) {
            Some(&u) => &self.neighbors[u as usize..end],
            None => {
                let list = self.of(i);
                &list[list.partition_point(|&j| j as usize <= i)..]
            }
        }
    }
    /// Total number of (directed) pairs.
    pub fn pairs(&self) -> usize {
        self.neighbors.len()
    }

    /// The pairs of this list with r_ij < h_i + h_j at positions `x` and smoothing lengths `h`
    /// (same slots), in the same order and with the same strips: from a Verlet list
    /// ([`find_neighbors_with_skin`]) still valid for `x` and `h`, exactly the list
    /// [`find_neighbors`] would give on the grid it was built on.
    pub fn exact<const D: usize>(&self, x: &[Vector<D>], h: &[f64]) -> NeighborList {
        let n = self.offsets.len().saturating_sub(1);
        const CHUNK: usize = 1024;
        let chunks: Vec<(Vec<u32>, Vec<u32>)> = (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .map(|c| {
                let (a, b) = (c * CHUNK, ((c + 1) * CHUNK).min(n));
                let mut counts = Vec::with_capacity(b - a);
                let mut list =
                    Vec::with_capacity(self.offsets[b] as usize - self.offsets[a] as usize);
                for i in a..b {
                    let (xi, hi) = (x[i], h[i]);
                    let cand = self.of(i);
                    let before = list.len();
                    list.resize(before + cand.len(), 0);
                    // Branch-free compaction, as in the search.
                    let mut k = before;
                    for &j in cand {
                        let ju = j as usize;
                        list[k] = j;
                        k += usize::from(within(&xi, &x[ju], hi + h[ju]));
                    }
                    list.truncate(k);
                    counts.push((k - before) as u32);
                }
                (counts, list)
            })
            .collect();
        let mut out = stitch(n, chunks);
        out.strips.clone_from(&self.strips);
        out
    }
}

impl<const D: usize> CellGrid<D> {
    fn cell_coords(&self, x: &Vector<D>) -> [usize; D] {
        std::array::from_fn(|k| {
            let a = self.axes[k];
            let f = ((x[a] - self.origin[a]) / self.cell_size).floor();
            (f.max(0.0) as usize).min(self.dims[k] - 1)
        })
    }

    fn linear(&self, c: &[usize; D]) -> u64 {
        let mut idx = 0u64;
        for k in (0..D).rev() {
            idx = idx * self.dims[k] as u64 + c[k] as u64;
        }
        idx
    }

    /// Number of occupied cells.
    pub fn cells(&self) -> usize {
        self.keys.len()
    }

    /// The slots of the occupied cells with linear index in `first..=last`.
    #[inline]
    fn slots(&self, first: u64, last: u64) -> (u32, u32) {
        let a = self.keys.partition_point(|&k| k < first);
        let b = a + self.keys[a..].partition_point(|&k| k <= last);
        (self.cell_start[a], self.cell_start[b])
    }
}

/// Builds the grid for the current positions, sorts the particles by cell (stable), and returns
/// the grid and the permutation applied (new slot k holds old slot `perm[k]`), if any, so that the
/// caller can reorder its own per-particle arrays alike. Non-finite positions are placed in the
/// first cell; the caller checks for them.
pub fn sort_by_cell<const D: usize>(p: &mut Particles<D>) -> (CellGrid<D>, Option<Vec<u32>>) {
    sort_by_cell_with_skin(p, 0.0)
}

/// [`sort_by_cell`] for a search out to h_i + h_j + `skin` ([`find_neighbors_with_skin`]):
/// cells of side 2 h_max + skin.
pub fn sort_by_cell_with_skin<const D: usize>(
    p: &mut Particles<D>,
    skin: f64,
) -> (CellGrid<D>, Option<Vec<u32>>) {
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
    let mut cell_size = (2.0 * h_max + skin.max(0.0))
        .max(extent.max() * 1e-9)
        .max(f64::MIN_POSITIVE);
    // Grid axes by increasing extent (ties in space order): the longest is the slowest.
    let mut axes: [usize; D] = std::array::from_fn(|k| k);
    axes.sort_by(|&a, &b| extent[a].total_cmp(&extent[b]));
    let dims = loop {
        let mut dims = [1usize; D];
        let mut total: f64 = 1.0;
        for k in 0..D {
            let d = (extent[axes[k]] / cell_size).floor() + 1.0;
            total *= d;
            dims[k] = d.min(MAX_CELLS) as usize;
        }
        if total <= MAX_CELLS {
            break dims;
        }
        cell_size *= (total / MAX_CELLS).powf(1.0 / D as f64).max(1.01);
    };
    let mut grid = CellGrid {
        origin: lo,
        cell_size,
        axes,
        dims,
        keys: Vec::new(),
        cell_start: Vec::new(),
    };
    // Sort by (cell, old slot): unique keys, so the order is the stable one on any thread count.
    let mut order: Vec<(u64, u32)> =
        p.x.par_iter()
            .with_min_len(super::PAR_MIN_LEN)
            .enumerate()
            .map(|(i, x)| (grid.linear(&grid.cell_coords(x)), i as u32))
            .collect();
    if order.len() < 16 * super::PAR_MIN_LEN {
        order.sort_unstable();
    } else {
        order.par_sort_unstable();
    }
    let mut start = Vec::new();
    for (k, &(c, _)) in order.iter().enumerate() {
        if grid.keys.last() != Some(&c) {
            grid.keys.push(c);
            start.push(k as u32);
        }
    }
    start.push(n as u32);
    grid.cell_start = start;
    let perm: Vec<u32> = order.into_iter().map(|(_, i)| i).collect();
    if perm.iter().enumerate().any(|(k, &i)| k as u32 != i) {
        p.permute(&perm);
        (grid, Some(perm))
    } else {
        (grid, None)
    }
}

/// The slot ranges of the 3^D cells around (and including) the cell at `c`, in the order the
/// neighbour lists use: cells by linear index (the last axis slowest), slots in order. The three
/// cells of a row along the first axis are adjacent in the linear order, so each row is one
/// contiguous slot range: 3^(D−1) ranges, fewer at the edges of the grid.
fn stencil_ranges<const D: usize>(grid: &CellGrid<D>, c: &[usize; D], out: &mut Vec<(u32, u32)>) {
    out.clear();
    let lo0 = c[0].saturating_sub(1);
    let hi0 = (c[0] + 1).min(grid.dims[0] - 1);
    // Odometer over the offsets −1, 0, 1 of axes 1 … D−1, axis 1 fastest, so that rows come in
    // increasing linear order.
    let mut off = [-1i64; D];
    loop {
        let mut row = *c;
        let mut inside = true;
        for k in 1..D {
            let v = c[k] as i64 + off[k];
            if v < 0 || v >= grid.dims[k] as i64 {
                inside = false;
                break;
            }
            row[k] = v as usize;
        }
        if inside {
            row[0] = lo0;
            let first = grid.linear(&row);
            let last = first + (hi0 - lo0) as u64;
            let (s, e) = grid.slots(first, last);
            if s < e {
                out.push((s, e));
            }
        }
        let mut k = 1;
        while k < D {
            if off[k] < 1 {
                off[k] += 1;
                break;
            }
            off[k] = -1;
            k += 1;
        }
        if k >= D {
            break;
        }
    }
}

/// Finds every pair with r_ij < h_i + h_j, using a grid built by [`sort_by_cell`] for the
/// particles' current order (so that the particles of a cell are its slot range). Deterministic:
/// the same input gives the same lists on any number of threads.
///
/// The work goes cell by cell: the slot ranges of a cell's stencil are found once for all its
/// particles, and each particle then scans those few contiguous ranges.
pub fn find_neighbors<const D: usize>(p: &Particles<D>, grid: &CellGrid<D>) -> NeighborList {
    find_neighbors_with_skin(p, grid, 0.0)
}

/// [`find_neighbors`] out to r_ij < h_i + h_j + `skin`, on a grid from
/// [`sort_by_cell_with_skin`] with the same skin: a Verlet list that holds every pair of the
/// exact list while no particle has moved (or grown its h) by more than a quarter skin
/// ([`NeighborList::exact`] takes the exact pairs out of it).
pub fn find_neighbors_with_skin<const D: usize>(
    p: &Particles<D>,
    grid: &CellGrid<D>,
    skin: f64,
) -> NeighborList {
    let n = p.len();
    let skin = skin.max(0.0);
    let ncells = grid.cells();
    // Chunks of whole cells holding about CHUNK particles each, in cell (= slot) order: small
    // enough that a scene of a few thousand particles still splits evenly over the threads.
    const CHUNK: usize = 1024;
    let mut bounds = vec![0usize];
    for k in 1..n.div_ceil(CHUNK) {
        let c = grid.cell_start[..ncells].partition_point(|&s| (s as usize) < k * CHUNK);
        if c > *bounds.last().unwrap_or(&0) && c < ncells {
            bounds.push(c);
        }
    }
    bounds.push(ncells);
    let (x, h) = (&p.x, &p.h);
    let chunks: Vec<(Vec<u32>, Vec<u32>)> = bounds
        .par_windows(2)
        .map(|w| {
            let (c0, c1) = (w[0], w[1]);
            let (a, b) = (grid.cell_start[c0] as usize, grid.cell_start[c1] as usize);
            let mut counts = Vec::with_capacity(b - a);
            let mut list = Vec::with_capacity((b - a) * 32);
            let mut ranges = Vec::with_capacity(3usize.pow(D as u32 - 1));
            let mut scratch: Vec<u32> = Vec::new();
            for cell in c0..c1 {
                let (s, e) = (grid.cell_start[cell], grid.cell_start[cell + 1]);
                let mut cc = [0usize; D];
                let mut r = grid.keys[cell];
                for (k, ck) in cc.iter_mut().enumerate() {
                    *ck = (r % grid.dims[k] as u64) as usize;
                    r /= grid.dims[k] as u64;
                }
                stencil_ranges(grid, &cc, &mut ranges);
                let candidates: usize = ranges.iter().map(|&(rs, re)| (re - rs) as usize).sum();
                scratch.resize(candidates, 0);
                for i in s as usize..e as usize {
                    let (xi, hi) = (x[i], h[i]);
                    // Branch-free compaction: about two candidates in three are rejected, in
                    // no predictable pattern, so each is written and kept by advancing `k`.
                    let mut k = 0;
                    for &(rs, re) in &ranges {
                        let (r0, r1) = (rs as usize, re as usize);
                        for ((j, xj), &hj) in (rs..re).zip(&x[r0..r1]).zip(&h[r0..r1]) {
                            let keep = within(&xi, xj, hi + hj + skin);
                            scratch[k] = j;
                            k += usize::from(keep & (j as usize != i));
                        }
                    }
                    list.extend_from_slice(&scratch[..k]);
                    counts.push(k as u32);
                }
            }
            (counts, list)
        })
        .collect();
    let mut list = stitch(n, chunks);
    list.strips = strips(grid, n);
    list
}

/// Joins per-chunk (counts, neighbours) of consecutive particles into one CSR list.
fn stitch(n: usize, chunks: Vec<(Vec<u32>, Vec<u32>)>) -> NeighborList {
    let total: usize = chunks.iter().map(|c| c.1.len()).sum();
    let mut offsets = Vec::with_capacity(n + 1);
    let mut neighbors = Vec::with_capacity(total);
    let mut upper = Vec::with_capacity(n);
    offsets.push(0u32);
    for (counts, list) in chunks {
        let mut at = 0usize;
        for c in counts {
            let last = *offsets.last().unwrap_or(&0);
            // Each list is in slot order: its neighbours j > i are its tail.
            let i = offsets.len() - 1;
            let own = &list[at..at + c as usize];
            upper.push(last + own.partition_point(|&j| j as usize <= i) as u32);
            at += c as usize;
            offsets.push(last + c);
        }
        neighbors.extend_from_slice(&list);
    }
    NeighborList {
        offsets,
        neighbors,
        strips: Vec::new(),
        upper,
    }
}

/// The strips of [`NeighborList::strips`] for a grid: a boundary where a new layer of cells
/// along the slowest grid axis begins and the slots have passed the next of n/[`MAX_STRIPS`]
/// targets. Neighbours are at most one layer apart, so pairs join one strip or two consecutive.
fn strips<const D: usize>(grid: &CellGrid<D>, n: usize) -> Vec<u32> {
    let per_layer: u64 = grid.dims[..D - 1].iter().map(|&d| d as u64).product();
    let target = (n / MIN_STRIP).clamp(1, MAX_STRIPS);
    let mut out = vec![0u32];
    let mut last_layer = None;
    for (k, &key) in grid.keys.iter().enumerate() {
        let layer = key / per_layer;
        let s = grid.cell_start[k] as usize;
        if last_layer.is_some_and(|l| l != layer) && s * target >= out.len() * n {
            out.push(s as u32);
        }
        last_layer = Some(layer);
    }
    out.push(n as u32);
    out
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::particles::NewParticle;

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

    /// The former search, particle by particle over the 3^D stencil cells: the reference the
    /// cell-by-cell search must reproduce exactly, order included.
    fn find_neighbors_per_particle<const D: usize>(
        p: &Particles<D>,
        grid: &CellGrid<D>,
    ) -> NeighborList {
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
                        let (s, e) = grid.slots(cell, cell);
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
        super::stitch(n, chunks)
    }

    /// A cloud of `n` particles in the unit box with h in [0.03, 0.03 (1 + spread)], and a
    /// far-away cluster so the grid has many empty cells.
    fn cloud<const D: usize>(n: usize, seed: u64, spread: f64) -> Particles<D> {
        let mut s = seed;
        let mut next = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut p = Particles::<D>::default();
        for k in 0..n {
            let mut x = Vector::<D>::zeros();
            for c in x.iter_mut() {
                *c = next() + if k % 10 == 0 { 3.0 } else { 0.0 };
            }
            p.push(NewParticle {
                material: 0,
                body: 0,
                fixed: false,
                x,
                v: Vector::<D>::zeros(),
                m: 1.0,
                rho: 1.0,
                e: 0.0,
                h: 0.03 * (1.0 + spread * next()),
            });
        }
        p
    }

    fn same<const D: usize>(mut p: Particles<D>) {
        let (grid, _) = sort_by_cell(&mut p);
        let a = find_neighbors(&p, &grid);
        let b = find_neighbors_per_particle(&p, &grid);
        assert_eq!(a.offsets, b.offsets, "{D}D offsets");
        assert_eq!(a.neighbors, b.neighbors, "{D}D lists");
        assert_eq!(a.pairs() > 0, p.len() > 1);
        // Strips: increasing from 0 to n, and every pair within one strip or two consecutive.
        let st = &a.strips;
        assert_eq!((st[0], *st.last().unwrap()), (0, p.len() as u32));
        assert!(st.windows(2).all(|w| w[0] < w[1]) || p.is_empty());
        let strip = |k: usize| st.partition_point(|&b| b as usize <= k) - 1;
        for i in 0..p.len() {
            for &j in a.of(i) {
                assert!(
                    strip(i).abs_diff(strip(j as usize)) <= 1,
                    "{D}D pair {i} {j}"
                );
            }
        }
        if p.len() >= 4000 {
            assert!(st.len() > 8, "{D}D: {} strips", st.len() - 1);
        }
    }

    #[test]
    fn cell_by_cell_search_gives_the_per_particle_lists_exactly() {
        for seed in 1..4 {
            same(cloud::<1>(3000, seed, 1.0));
            same(cloud::<2>(6000, seed, 1.0));
            same(cloud::<3>(6000, seed, 0.5));
            same(cloud::<2>(5000, seed, 0.0));
        }
        same(cloud::<2>(1, 1, 0.0));
    }

    #[test]
    fn a_verlet_list_filtered_after_small_moves_is_the_exact_list() {
        for seed in 1..3 {
            let mut p = cloud::<2>(4000, seed, 0.5);
            let skin = 0.4 * 0.03 * 1.5;
            let (grid, _) = sort_by_cell_with_skin(&mut p, skin);
            let verlet = find_neighbors_with_skin(&p, &grid, skin);
            // Every particle moves by just under a quarter skin, h grows a little.
            for (k, x) in p.x.iter_mut().enumerate() {
                let a = k as f64 * 0.7;
                *x += Vector::<2>::new(a.cos(), a.sin()) * (0.2 * skin);
            }
            for h in p.h.iter_mut() {
                *h += 0.04 * skin;
            }
            let exact = verlet.exact(&p.x, &p.h);
            let oracle = find_neighbors_naive(&p);
            for (i, o) in oracle.iter().enumerate() {
                assert_eq!(exact.of(i), &o[..], "seed {seed} slot {i}");
            }
            assert_eq!(exact.strips, verlet.strips);
        }
    }

    #[test]
    fn a_particle_flung_far_away_does_not_coarsen_the_cells() {
        let mut p = cloud::<3>(2000, 7, 0.0);
        p.x[5] = Vector::<3>::new(4.0e3, -2.0e3, 1.0e3);
        let (grid, _) = sort_by_cell(&mut p);
        assert_eq!(grid.cell_size, 2.0 * 0.03);
        assert!(grid.cells() <= p.len());
        same(p);
    }
}
