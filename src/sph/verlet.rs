//! A Verlet neighbour list: the cell search of [`super::neighbors`] run out to a skin beyond the
//! kernel support, kept over many steps (Verlet 1967; the neighbour skin of LAMMPS and of most
//! SPH codes).
//!
//! A search out to r_ij < h_i + h_j + s holds every pair of the exact list until some pair has
//! closed by s, which cannot happen while every particle i has moved by d_i and grown its
//! smoothing length by δh_i with 2 max_i (d_i + max(δh_i, 0)) < s. Until then each step only
//! filters the candidates ([`NeighborList::exact`]), which gives exactly the list a new search
//! on the same grid would, and the particles are neither sorted again nor moved in memory.
//! Any change of the particle set (ids, order or count: freeze, wake, fracture) rebuilds.
//!
//! The skin is [`SKIN`] × h_max. While particles move slowly against the skin the list lives
//! several steps, and the search and the sort give way to a filter over (2.8/2)^D × the exact
//! pairs (rebuild counts and stage times of MAGI Figures 3 and 5: `validation/magi/README.md`). Loops that skip pairs beyond the support
//! themselves (the solid loop, [`super::solid::solid_forces`]) take the candidates as they are
//! ([`VerletList::candidates`]); the gather loops take the exact list.

use super::neighbors::{find_neighbors_with_skin, sort_by_cell_with_skin, NeighborList};
use super::particles::{Particles, Vector};
use rayon::prelude::*;

/// The skin as a fraction of the largest smoothing length: 0.8 h is two fifths of the support,
/// so the candidates are (2.8/2)^D times the exact pairs (1.96 in 2D, 2.74 in 3D). The solid
/// loop filters them branch-free at about a nanosecond each, so a wide skin costs little and
/// about halves the rebuilds of 0.4 h (measured on MAGI Figures 3 and 5:
/// `validation/magi/README.md`, "Speed, third pass").
pub const SKIN: f64 = 0.8;

/// The candidates of a Verlet list and what they were built for.
#[derive(Clone, Debug, Default)]
pub struct VerletList<const D: usize> {
    candidates: NeighborList,
    /// Positions and smoothing lengths at the build, in slot order.
    x0: Vec<Vector<D>>,
    h0: Vec<f64>,
    /// Particle ids at the build, in slot order.
    ids: Vec<u64>,
    /// The skin s, m.
    skin: f64,
    /// Builds so far (a statistic).
    pub builds: u64,
}

fn skin_for(h: &[f64]) -> f64 {
    SKIN * h
        .iter()
        .copied()
        .filter(|h| h.is_finite())
        .fold(0.0, f64::max)
}

impl<const D: usize> VerletList<D> {
    /// Whether the candidates still hold every pair of `p` (module doc); false when the
    /// particle set changed or any displacement is not finite.
    pub fn holds(&self, p: &Particles<D>) -> bool {
        if self.ids != p.id || self.x0.len() != p.len() {
            return false;
        }
        let worst = (0..p.len())
            .into_par_iter()
            .with_min_len(super::PAR_MIN_LEN)
            .map(|i| {
                let d = (p.x[i] - self.x0[i]).norm() + (p.h[i] - self.h0[i]).max(0.0);
                if d.is_nan() {
                    f64::INFINITY
                } else {
                    d
                }
            })
            .reduce(|| 0.0, f64::max);
        2.0 * worst < self.skin
    }

    /// Sorts `p` by cell and searches out to the skin; returns the permutation applied to the
    /// particles (as [`sort_by_cell_with_skin`]), for the caller's own per-particle arrays.
    pub fn rebuild(&mut self, p: &mut Particles<D>) -> Option<Vec<u32>> {
        self.skin = skin_for(&p.h);
        let (grid, perm) = sort_by_cell_with_skin(p, self.skin);
        self.candidates = find_neighbors_with_skin(p, &grid, self.skin);
        self.x0.clone_from(&p.x);
        self.h0.clone_from(&p.h);
        self.ids.clone_from(&p.id);
        self.builds += 1;
        perm
    }

    /// The candidates: every pair within h_i + h_j + skin at the build, and more (valid while
    /// [`holds`](Self::holds)); for loops that skip pairs beyond the support themselves.
    pub fn candidates(&self) -> &NeighborList {
        &self.candidates
    }

    /// The exact neighbour list of `p` (valid while [`holds`](Self::holds)).
    pub fn exact(&self, p: &Particles<D>) -> NeighborList {
        self.candidates.exact(&p.x, &p.h)
    }

    /// The positions (flattened) and smoothing lengths of the last build, for a checkpoint:
    /// with them [`restore`](Self::restore) gives a restarted run the same candidates, so it
    /// continues bit for bit. Empty before the first build.
    pub fn saved(&self) -> (Vec<f64>, Vec<f64>) {
        let x0 = self.x0.iter().flat_map(|x| x.iter().copied()).collect();
        (x0, self.h0.clone())
    }

    /// The list of the checkpointed build `x0`, `h0` for particles `p` (same slots): the search
    /// is run again at those positions without reordering. `None` (the caller then rebuilds)
    /// when the sizes do not match or the slots are not in the build's cell order, which a
    /// checkpoint of [`saved`](Self::saved) never gives.
    pub fn restore(p: &Particles<D>, x0: &[f64], h0: &[f64]) -> Option<Self> {
        if p.is_empty() || x0.len() != p.len() * D || h0.len() != p.len() {
            return None;
        }
        let mut at_build = Particles::<D> {
            x: x0.chunks(D).map(Vector::<D>::from_column_slice).collect(),
            h: h0.to_vec(),
            ..Default::default()
        };
        let skin = skin_for(h0);
        let (grid, perm) = sort_by_cell_with_skin(&mut at_build, skin);
        if perm.is_some() {
            return None;
        }
        Some(VerletList {
            candidates: find_neighbors_with_skin(&at_build, &grid, skin),
            x0: at_build.x,
            h0: at_build.h,
            ids: p.id.clone(),
            skin,
            builds: 0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::neighbors::find_neighbors_naive;
    use crate::sph::particles::NewParticle;

    fn lattice(n: usize) -> Particles<2> {
        let mut p = Particles::<2>::default();
        for k in 0..n {
            let (ix, iy) = ((k % 50) as f64, (k / 50) as f64);
            p.push(NewParticle {
                material: 0,
                body: 0,
                fixed: false,
                x: Vector::<2>::new(ix + 0.1 * (k as f64 * 0.37).sin(), iy),
                v: Vector::<2>::new((k as f64).cos(), (k as f64 * 1.3).sin()),
                m: 1.0,
                rho: 1.0,
                e: 0.0,
                h: 0.65,
            });
        }
        p
    }

    #[test]
    fn the_list_is_exact_while_it_holds_and_rebuilds_when_it_does_not() {
        let mut p = lattice(2000);
        let mut list = VerletList::<2>::default();
        assert!(!list.holds(&p));
        list.rebuild(&mut p);
        let mut steps_held = 0;
        for _ in 0..40 {
            for k in 0..p.len() {
                let v = p.v[k];
                p.x[k] += v * 0.01;
            }
            if !list.holds(&p) {
                list.rebuild(&mut p);
            } else {
                steps_held += 1;
            }
            let exact = list.exact(&p);
            let oracle = find_neighbors_naive(&p);
            for (i, o) in oracle.iter().enumerate() {
                assert_eq!(exact.of(i), &o[..], "slot {i}");
            }
        }
        // 0.4 × 0.65 skin, speeds up to √2: held about 9 steps in 10.
        assert!(
            list.builds >= 3 && steps_held >= 30,
            "{} builds",
            list.builds
        );
        // A NaN position or a new particle set rebuilds.
        let mut q = p.clone();
        q.x[7][0] = f64::NAN;
        assert!(!list.holds(&q));
        let mut q = p.clone();
        q.id[3] = 99_999;
        assert!(!list.holds(&q));
    }

    #[test]
    fn a_restored_list_is_the_saved_one() {
        let mut p = lattice(1500);
        let mut list = VerletList::<2>::default();
        list.rebuild(&mut p);
        for k in 0..p.len() {
            let v = p.v[k];
            p.x[k] += v * 0.02;
        }
        assert!(list.holds(&p));
        let (x0, h0) = list.saved();
        let back = VerletList::<2>::restore(&p, &x0, &h0).expect("restorable");
        assert_eq!(back.candidates.offsets, list.candidates.offsets);
        assert_eq!(back.candidates.neighbors, list.candidates.neighbors);
        assert_eq!(back.candidates.strips, list.candidates.strips);
        assert!(back.holds(&p));
        assert!(VerletList::<2>::restore(&p, &x0[2..], &h0).is_none());
    }
}
