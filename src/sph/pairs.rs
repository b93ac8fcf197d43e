//! One evaluation per pair: a deterministic, thread-count-independent scatter of pair terms.
//!
//! The gather form of an SPH sum (each particle walks its whole neighbour list) evaluates every
//! pair twice, once from each side. Where a pair's terms are antisymmetric or symmetric in
//! (i, j), as the momentum, energy, continuity and velocity-gradient terms of
//! [`super::solid::solid_forces`] are, one evaluation can feed both particles (Newton's third
//! law, as in LAMMPS' half neighbour lists or SWIFT's pair tasks). The price is a write to the
//! neighbour's sums, which threads must not share.
//!
//! The neighbour list comes with strips ([`NeighborList::strips`]): contiguous slot ranges,
//! slabs of whole cell layers, such that a pair joins one strip or two consecutive ones. A strip
//! walks its slots i in order and, for each pair (i, j > i), adds to i and to j, which lie in
//! the strip or the next. So the even strips can run in parallel, each writing only its own and
//! the next strip's slots, and then the odd strips. Every slot takes its terms in one fixed order
//! (its lower neighbour strip's pass and its own, each in slot order) whatever the number of
//! threads, so runs and restarts stay bit-identical across thread counts, as the gather loops
//! were; and no buffer or reduction is needed beyond the sums themselves.

use super::neighbors::NeighborList;
use rayon::prelude::*;

/// Sums a pair loop can merge: `merge` adds (or takes the maximum of) another partial sum.
pub trait Accumulate: Copy + Send + Sync {
    /// The empty sum.
    fn zero() -> Self;
    /// Adds `other` into `self`.
    fn merge(&mut self, other: &Self);
}

/// The sums a strip may write: slot `lo + k` at `buf[k]`, its own slots and the next strip's.
pub struct StripSums<'a, A> {
    lo: usize,
    buf: &'a mut [A],
}

impl<A> StripSums<'_, A> {
    /// The sums of slot `j` (i itself or any j of the `upper` passed with it).
    #[inline(always)]
    pub fn at(&mut self, j: usize) -> &mut A {
        &mut self.buf[j - self.lo]
    }
}

/// The strip boundaries of `nl` for `n` slots, or one strip when the list has none (or they do
/// not cover the slots).
fn bounds(n: usize, nl: &NeighborList) -> Vec<usize> {
    let st = &nl.strips;
    if st.len() >= 2 && st[0] == 0 && *st.last().unwrap_or(&0) as usize == n {
        st.iter().map(|&b| b as usize).collect()
    } else {
        vec![0, n]
    }
}

/// Runs `visit(i, upper, sums, scratch)` for every slot i, where `upper` holds i's neighbours
/// j > i and `sums.at(k)` is the partial sum of slot k (i itself or any j of `upper`), and
/// returns the sums of every slot (module doc). `visit` must add i's side of each pair to
/// `sums.at(i)` and j's side to `sums.at(j)`; `scratch` is the strip's own workspace.
pub fn accumulate<A, S, F>(n: usize, nl: &NeighborList, visit: F) -> Vec<A>
where
    A: Accumulate,
    S: Default + Send,
    F: Fn(usize, &[u32], &mut StripSums<'_, A>, &mut S) + Sync,
{
    let mut out = Vec::new();
    accumulate_into(n, nl, &mut out, visit);
    out
}

/// [`accumulate`] into the caller's buffer `out` (resized to `n` and zeroed), so that a loop run
/// every step allocates nothing once the particle count is reached.
pub fn accumulate_into<A, S, F>(n: usize, nl: &NeighborList, out: &mut Vec<A>, visit: F)
where
    A: Accumulate,
    S: Default + Send,
    F: Fn(usize, &[u32], &mut StripSums<'_, A>, &mut S) + Sync,
{
    let b = bounds(n, nl);
    let strips = b.len() - 1;
    out.clear();
    out.resize(n, A::zero());
    for parity in 0..2 {
        // Strips s = parity, parity + 2, …, each with the slots of s and s + 1: disjoint.
        let mut pieces = Vec::with_capacity(strips / 2 + 1);
        let mut rest: &mut [A] = &mut out[b[parity.min(strips)]..];
        let mut s = parity;
        while s < strips {
            let end = b[(s + 2).min(strips)];
            let (piece, tail) = rest.split_at_mut(end - b[s]);
            pieces.push((s, piece));
            rest = tail;
            s += 2;
        }
        pieces.into_par_iter().for_each(|(s, buf)| {
            let lo = b[s];
            let mut sums = StripSums { lo, buf };
            let mut scratch = S::default();
            for i in lo..b[s + 1] {
                // The list is in increasing slot order: the pairs j > i are its tail.
                debug_assert!(nl.of(i).windows(2).all(|w| w[0] < w[1]));
                visit(i, nl.upper_of(i), &mut sums, &mut scratch);
            }
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::neighbors::{find_neighbors, sort_by_cell};
    use crate::sph::particles::{NewParticle, Particles, Vector};

    #[derive(Clone, Copy, PartialEq, Debug)]
    struct Pull {
        f: [f64; 2],
        count: u32,
        nearest: f64,
    }

    impl Accumulate for Pull {
        fn zero() -> Self {
            Pull {
                f: [0.0; 2],
                count: 0,
                nearest: f64::INFINITY,
            }
        }
        fn merge(&mut self, o: &Self) {
            self.f[0] += o.f[0];
            self.f[1] += o.f[1];
            self.count += o.count;
            self.nearest = self.nearest.min(o.nearest);
        }
    }

    fn cloud(n: usize) -> Particles<2> {
        let mut p = Particles::<2>::default();
        // A scrambled lattice with a hole, so strips and cells are uneven.
        let mut s = 12345u64;
        for k in 0..n {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let jitter = (s >> 33) as f64 / (1u64 << 31) as f64;
            let (ix, iy) = ((k % 61) as f64, (k / 61) as f64);
            if (ix - 30.0).abs() < 5.0 && (iy - 10.0).abs() < 4.0 {
                continue;
            }
            p.push(NewParticle {
                material: 0,
                body: 0,
                fixed: false,
                x: Vector::<2>::new(ix + 0.3 * jitter, iy - 0.2 * jitter),
                v: Vector::<2>::zeros(),
                m: 1.0 + jitter,
                rho: 1.0,
                e: 0.0,
                h: 0.8 + 0.1 * jitter,
            });
        }
        p
    }

    fn pulls(p: &Particles<2>, nl: &NeighborList) -> Vec<Pull> {
        let (x, m) = (&p.x, &p.m);
        accumulate(
            p.len(),
            nl,
            |i, upper, sums: &mut StripSums<'_, Pull>, _: &mut ()| {
                for &j in upper {
                    let j = j as usize;
                    let d = x[j] - x[i];
                    let r = d.norm();
                    let fi = d * (m[j] / r);
                    let fj = d * (-m[i] / r);
                    let a = sums.at(i);
                    a.f[0] += fi[0];
                    a.f[1] += fi[1];
                    a.count += 1;
                    a.nearest = a.nearest.min(r);
                    let b = sums.at(j);
                    b.f[0] += fj[0];
                    b.f[1] += fj[1];
                    b.count += 1;
                    b.nearest = b.nearest.min(r);
                }
            },
        )
    }

    #[test]
    fn one_evaluation_per_pair_matches_the_gather_sum_and_is_deterministic() {
        let mut p = cloud(4000);
        let (grid, _) = sort_by_cell(&mut p);
        let nl = find_neighbors(&p, &grid);
        let strips = bounds(p.len(), &nl).len() - 1;
        assert!(strips >= 8, "{strips} strips");
        let scatter = pulls(&p, &nl);
        // The gather oracle: every particle over its whole list.
        for (i, s) in scatter.iter().enumerate() {
            let (mut f, mut nearest) = (Vector::<2>::zeros(), f64::INFINITY);
            for &j in nl.of(i) {
                let d = p.x[j as usize] - p.x[i];
                f += d * (p.m[j as usize] / d.norm());
                nearest = nearest.min(d.norm());
            }
            assert_eq!(s.count as usize, nl.of(i).len(), "slot {i}");
            assert_eq!(s.nearest, nearest);
            assert!(
                (s.f[0] - f[0]).abs() <= 1e-12 * (1.0 + f.norm()),
                "slot {i}"
            );
            assert!(
                (s.f[1] - f[1]).abs() <= 1e-12 * (1.0 + f.norm()),
                "slot {i}"
            );
        }
        // Newton's third law: the total pull is zero to round-off.
        let momentum: Vector<2> = (0..p.len())
            .map(|i| Vector::<2>::new(scatter[i].f[0], scatter[i].f[1]) * p.m[i])
            .sum();
        assert!(momentum.norm() < 1e-10, "{momentum:?}");
        // Same bits on one thread and on three.
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let three = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap();
        assert_eq!(
            one.install(|| pulls(&p, &nl)),
            three.install(|| pulls(&p, &nl))
        );
    }

    #[test]
    fn a_list_without_strips_is_one_strip() {
        let nl = NeighborList::default();
        assert_eq!(bounds(0, &nl), vec![0, 0]);
        assert_eq!(bounds(5, &nl), vec![0, 5]);
        let out: Vec<Pull> = accumulate(0, &nl, |_, _, _: &mut StripSums<'_, Pull>, _: &mut ()| {});
        assert!(out.is_empty());
        // The gather oracle again, on one strip.
        let mut p = cloud(500);
        let (grid, _) = sort_by_cell(&mut p);
        let mut nl = find_neighbors(&p, &grid);
        let striped = pulls(&p, &nl);
        nl.strips.clear();
        let single = pulls(&p, &nl);
        for (a, b) in striped.iter().zip(&single) {
            assert_eq!(a.count, b.count);
            assert!((a.f[0] - b.f[0]).abs() < 1e-12 && (a.f[1] - b.f[1]).abs() < 1e-12);
        }
    }
}
