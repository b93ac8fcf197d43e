//! The cell list finds exactly the pairs the O(N²) oracle finds, including pairs at exactly 2h
//! (which are not neighbours: W(2h) = 0).
use breakup::sph::neighbors::{find_neighbors, find_neighbors_naive, sort_by_cell};
use breakup::sph::particles::NewParticle;
use breakup::sph::{Particles, Vector};

/// A small deterministic generator (xorshift64*), so the clouds are reproducible.
pub struct Rng(pub u64);
impl Rng {
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545F4914F6CDD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

pub fn cloud<const D: usize>(n: usize, seed: u64, h_spread: f64) -> Particles<D> {
    let mut rng = Rng(seed);
    let mut p = Particles::<D>::default();
    for _ in 0..n {
        let mut x = Vector::<D>::zeros();
        for k in 0..D {
            x[k] = rng.next_f64();
        }
        let h = 0.03 * (1.0 + h_spread * rng.next_f64());
        p.push(NewParticle {
            material: 0,
            body: 0,
            fixed: false,
            x,
            v: Vector::<D>::zeros(),
            m: 1.0,
            rho: 1.0,
            e: 0.0,
            h,
        });
    }
    p
}

fn check<const D: usize>(mut p: Particles<D>) -> usize {
    let (grid, _) = sort_by_cell(&mut p);
    let fast = find_neighbors(&p, &grid);
    let naive = find_neighbors_naive(&p);
    let mut pairs = 0;
    for (i, expected) in naive.iter().enumerate() {
        let mut got = fast.of(i).to_vec();
        got.sort_unstable();
        assert_eq!(&got, expected, "particle {i} in {D}D");
        pairs += got.len();
    }
    pairs
}

#[test]
fn cell_list_equals_naive_search_on_random_clouds() {
    for seed in 1..4 {
        let n1 = check(cloud::<1>(300, seed, 1.0));
        let n2 = check(cloud::<2>(800, seed, 1.0));
        let n3 = check(cloud::<3>(1500, seed, 1.0));
        println!("seed {seed}: pairs 1D {n1}, 2D {n2}, 3D {n3}");
        assert!(n1 > 0 && n2 > 0 && n3 > 0);
    }
}

#[test]
fn pairs_at_exactly_two_h_are_not_neighbours() {
    // h = 0.25: particles 0.5 apart (exactly 2h, exactly representable) must not pair; 0.5 − ε must.
    let mut p = cloud::<2>(0, 1, 0.0);
    for (x, y) in [
        (0.0, 0.0),
        (0.5, 0.0),
        (0.0, 0.5 - 1e-12),
        (1.5, 1.5),
        (2.0, 1.5),
    ] {
        p.push(NewParticle {
            material: 0,
            body: 0,
            fixed: false,
            x: Vector::<2>::new(x, y),
            v: Vector::<2>::zeros(),
            m: 1.0,
            rho: 1.0,
            e: 0.0,
            h: 0.25,
        });
    }
    let pairs = check(p.clone());
    // Only (0,0)–(0,0.5−ε) pairs, in both directions.
    assert_eq!(pairs, 2);
}
