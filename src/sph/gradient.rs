//! The corrected kernel gradient of the fluid loop (`sph.fluid_gradient = "corrected"`).
//!
//! Bonet & Lok (1999), "Variational and momentum preservation aspects of smooth particle
//! hydrodynamic formulations", Comput. Methods Appl. Mech. Engrg. 180, 97 (their "corrected
//! gradient"; the same matrix as Randles & Libersky 1996): with V_j = m_j/ρ_j, x_ij = x_i − x_j and ∇_i W_ij the kernel gradient
//! at x_i,
//!
//! - M_i = −Σ_j V_j ∇_i W_ij ⊗ x_ij, the moment matrix; on any particle arrangement
//!   Σ_j V_j (f_j − f_i) L_i ∇_i W_ij = ∇f exactly for every linear f when L_i = M_i⁻¹;
//! - ∇̃_i W_ij = L_i ∇_i W_ij, the corrected gradient.
//!
//! The corrected gradient alone is not antisymmetric in i ↔ j (L_i ≠ L_j), so pair forces built
//! on it would not conserve momentum. The fluid loop uses the symmetrised pair gradient
//!
//! - G_ij = ½ (L_i + L_j) ∇_i W_ij, with G_ji = −G_ij,
//!
//! (the pair mean of the two particles' corrections: Bonet & Lok 1999 show that momentum is
//! conserved when the pair's gradient is antisymmetric), in the momentum equation, the energy equation and continuity of [`super::equations::forces`] in place of
//! ∇_i W_ij: the pair force stays antisymmetric (linear momentum conserved to round-off) and the
//! energy equation is still the momentum equation's work (total energy conserved as with the
//! kernel gradient; compatible energy records G_ij). G_ij is not parallel to x_ij where L is
//! not isotropic, so angular momentum is not conserved exactly (in 1D there is none).
//!
//! Why it is there (validation/noh/README.md): on a regular lattice Σ_j V_j |x_ij| |W′_ij| is
//! not 1 (the kernel's lattice sum at the h/Δx of the run), so the continuity equation's
//! divergence, and the momentum equation's pressure flux, carry a bias of a fraction of a
//! percent that does not refine away; L_i removes it, for any h/Δx.
//!
//! A wall ghost j′ of j (mirror image, [`super::walls`]) enters M_i like a neighbour, with
//! L_j′ = R L_j R (R the wall's reflection), so a free-slip wall is still the mirror problem.
//! Artificial conductivity keeps the kernel's dW/dr (a second-derivative term, not a gradient
//! of a linear field). Fluids only: the solid loop has its own correction
//! (`sph.corrected_gradient`, [`super::solid`]), and the deck refuses this key with strength.

use super::kernel::KernelShape;
use super::neighbors::NeighborList;
use super::particles::{Particles, Vector};
use super::stress::Matrix;
use super::walls::{self, Walls};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The kernel gradient of the fluid loop (`sph.fluid_gradient`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FluidGradient {
    /// ∇_i W_ij as it is (default).
    #[default]
    Kernel,
    /// The symmetrised corrected gradient G_ij (module doc).
    Corrected,
}

/// L_i of every particle, or nothing (the kernel gradient).
#[derive(Clone, Debug, Default)]
pub struct Correction<const D: usize> {
    l: Vec<Matrix<D>>,
}

impl<const D: usize> Correction<D> {
    /// No correction: [`Self::pair`] gives ∇_i W_ij itself.
    pub fn none() -> Self {
        Correction { l: Vec::new() }
    }

    /// L_i = M_i⁻¹ over the neighbours in `nl` (exact list) and the wall ghosts; the identity
    /// where M_i is singular or not finite (an isolated particle). Fixed particles get theirs
    /// too (they are partners of moving ones).
    pub fn compute<K: KernelShape>(p: &Particles<D>, nl: &NeighborList, walls: &Walls) -> Self {
        let (x, m, rho, h) = (&p.x, &p.m, &p.rho, &p.h);
        let mut moments: Vec<Matrix<D>> = (0..p.len())
            .into_par_iter()
            .map(|i| {
                let mut mi = Matrix::<D>::zeros();
                for &j in nl.of(i) {
                    let j = j as usize;
                    let dx = x[i] - x[j];
                    let r2 = dx.norm_squared();
                    if r2 == 0.0 {
                        continue;
                    }
                    let r = r2.sqrt();
                    let grad = dx * (K::dw_dr(r, 0.5 * (h[i] + h[j]), D) / r);
                    mi -= grad * dx.transpose() * (m[j] / rho[j]);
                }
                mi
            })
            .collect();
        if !walls.is_empty() {
            walls::add_ghost_moments::<D, K>(p, nl, walls, &mut moments);
        }
        let l = moments
            .into_par_iter()
            .map(|mi| match mi.try_inverse() {
                Some(li) if li.iter().all(|c| c.is_finite()) => li,
                _ => Matrix::<D>::identity(),
            })
            .collect();
        Correction { l }
    }

    /// True when there is no correction.
    pub fn is_none(&self) -> bool {
        self.l.is_empty()
    }

    /// G_ij = ½ (L_i + L_j) ∇_i W_ij, or ∇_i W_ij without correction.
    #[inline(always)]
    pub fn pair(&self, i: usize, j: usize, grad: Vector<D>) -> Vector<D> {
        if self.l.is_empty() {
            grad
        } else {
            (self.l[i] + self.l[j]) * grad * 0.5
        }
    }

    /// G_ij′ = ½ (L_i + R L_j R) ∇_i W_ij′ for the ghost j′ of j behind a wall of reflection R.
    #[inline(always)]
    pub fn ghost_pair(
        &self,
        i: usize,
        j: usize,
        reflect: &Matrix<D>,
        grad: Vector<D>,
    ) -> Vector<D> {
        if self.l.is_empty() {
            grad
        } else {
            (self.l[i] + reflect * self.l[j] * reflect) * grad * 0.5
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::kernel::CubicSpline;

    /// A 1D lattice of spacing dx and h = 1.3 dx: the kernel's lattice sum Σ V_j |x_ij| |W′| is
    /// not 1, the corrected one is, and G_ij is antisymmetric.
    #[test]
    fn corrected_gradient_differentiates_a_linear_field_exactly() {
        let dx = 0.01;
        let n = 40;
        let mut p = Particles::<1>::default();
        for k in 0..n {
            p.push(crate::sph::particles::NewParticle {
                material: 0,
                body: 0,
                fixed: false,
                x: Vector::<1>::new(k as f64 * dx),
                v: Default::default(),
                m: dx,
                rho: 1.0,
                e: 0.0,
                h: 1.3 * dx,
            });
        }
        let (grid, _) = crate::sph::neighbors::sort_by_cell(&mut p);
        let nl = crate::sph::neighbors::find_neighbors(&p, &grid);
        let walls = Walls::default();
        let c = Correction::<1>::compute::<CubicSpline>(&p, &nl, &walls);
        let i = (0..n)
            .find(|&k| (p.x[k][0] - 20.0 * dx).abs() < 1e-12)
            .expect("the lattice's middle particle");
        // Σ_j V_j (f_j − f_i) ∇W for f = x: the kernel's lattice sum, then the corrected one.
        let (mut plain, mut corrected) = (0.0, 0.0);
        for &j in nl.of(i) {
            let j = j as usize;
            let d = p.x[i] - p.x[j];
            let r = d.norm();
            let grad = d * (CubicSpline::dw_dr(r, 1.3 * dx, 1) / r);
            let vj = p.m[j] / p.rho[j];
            plain += vj * (p.x[j][0] - p.x[i][0]) * grad[0];
            corrected += vj * (p.x[j][0] - p.x[i][0]) * c.pair(i, j, grad)[0];
            let back = c.pair(j, i, -grad);
            assert!((back[0] + c.pair(i, j, grad)[0]).abs() < 1e-12);
        }
        assert!((plain - 1.0).abs() > 1e-3, "lattice sum {plain}");
        assert!((corrected - 1.0).abs() < 1e-12, "corrected {corrected}");
    }
}
