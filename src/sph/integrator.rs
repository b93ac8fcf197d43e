//! Kick–drift–kick leapfrog (velocity Verlet), second order, one force evaluation per step
//! (Springel 2005; SWIFT's `kick → drift → force → kick`).
//!
//! With derivatives (a, ė, ρ̇, ḣ) at t_n:
//! 1. `kick1`: half-step values v½ = vₙ + aₙ dt/2, and likewise e½, ρ½, h½;
//! 2. `drift`: xₙ₊₁ = xₙ + v½ dt; the other fields are predicted at tₙ₊₁ with the old rates
//!    (v = v½ + aₙ dt/2, …) for the force evaluation;
//! 3. forces at tₙ₊₁ (done by the caller);
//! 4. `kick2`: vₙ₊₁ = v½ + aₙ₊₁ dt/2, and likewise e, ρ (continuity) and h.
//!
//! Fixed particles are never moved and keep their internal energy (the work done on them is
//! the budget's boundary work), but their density (continuity) and deviatoric stress evolve, so
//! that a clamp or wall carries stress like the matter it holds. With summation density, ρ is recomputed from positions at
//! step 3 and is not integrated.
//!
//! The continuity density advances as ρ ← ρ exp(ρ̇ Δt/ρ) ([`advance_density`]): the exact solution
//! of dρ/dt = ρ ∇·v over the half step with ∇·v = ρ̇/ρ held, equal to ρ + ρ̇ Δt to first order
//! and never negative. The linear update crossed zero where a light fluid separates from a dense
//! solid (CCl4 from a steel casing, MAGI Figure 5): there the mass-weighted continuity sum
//! Σ m_j v_ij · ∇W_ij removes density ρ_j/ρ_i times faster than the fluid's own neighbours would.

use super::particles::{Particles, Vector};
use super::PAR_MIN_LEN;
use rayon::prelude::*;

/// ρ after `dt` at rate `drhodt`: ρ exp(ρ̇ dt/ρ), positive whenever ρ is (module doc).
#[inline]
pub fn advance_density(rho: f64, drhodt: f64, dt: f64) -> f64 {
    rho * (drhodt * dt / rho).exp()
}

/// The half-step values kept between `kick1` and `kick2`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HalfStep<const D: usize> {
    /// v at t + dt/2.
    pub v: Vec<Vector<D>>,
    /// e at t + dt/2.
    pub e: Vec<f64>,
    /// ρ at t + dt/2 (continuity only).
    pub rho: Vec<f64>,
    /// h at t + dt/2.
    pub h: Vec<f64>,
}

impl<const D: usize> HalfStep<D> {
    /// Reorders the half-step values like the particles (see `neighbors::sort_by_cell`).
    pub fn permute(&mut self, perm: &[u32]) {
        super::particles::apply(&mut self.v, perm);
        super::particles::apply(&mut self.e, perm);
        super::particles::apply(&mut self.rho, perm);
        super::particles::apply(&mut self.h, perm);
    }
}

/// First half kick, then drift and prediction of the fields to the end of the step.
pub fn kick_drift<const D: usize>(
    p: &mut Particles<D>,
    half: &mut HalfStep<D>,
    dt: f64,
    integrate_density: bool,
    integrate_h: bool,
) {
    let n = p.len();
    half.v.resize(n, Vector::<D>::zeros());
    half.e.resize(n, 0.0);
    half.rho.resize(n, 0.0);
    half.h.resize(n, 0.0);
    let hdt = 0.5 * dt;
    let fixed = &p.fixed;
    let (dvdt, dedt, drhodt, dhdt) = (&p.dvdt, &p.dedt, &p.drhodt, &p.dhdt);
    p.x.par_iter_mut()
        .zip(p.v.par_iter_mut())
        .zip(half.v.par_iter_mut())
        .enumerate()
        .with_min_len(PAR_MIN_LEN)
        .for_each(|(i, ((x, v), vh))| {
            if fixed[i] {
                *vh = *v;
                return;
            }
            *vh = *v + dvdt[i] * hdt;
            *x += *vh * dt;
            *v = *vh + dvdt[i] * hdt;
        });
    p.e.par_iter_mut()
        .zip(half.e.par_iter_mut())
        .enumerate()
        .with_min_len(PAR_MIN_LEN)
        .for_each(|(i, (e, eh))| {
            if fixed[i] {
                *eh = *e;
                return;
            }
            *eh = *e + dedt[i] * hdt;
            *e = *eh + dedt[i] * hdt;
        });
    if integrate_h {
        p.h.par_iter_mut()
            .zip(half.h.par_iter_mut())
            .enumerate()
            .with_min_len(PAR_MIN_LEN)
            .for_each(|(i, (h, hh))| {
                *hh = *h + dhdt[i] * hdt;
                *h = *hh + dhdt[i] * hdt;
            });
    }
    if let Some(st) = p.stress.as_mut() {
        let dsdt = &st.dsdt;
        st.s.par_iter_mut()
            .zip(st.s_half.par_iter_mut())
            .enumerate()
            .with_min_len(PAR_MIN_LEN)
            .for_each(|(i, (s, sh))| {
                *sh = *s + dsdt[i] * hdt;
                *s = *sh + dsdt[i] * hdt;
            });
    }
    if integrate_density {
        p.rho
            .par_iter_mut()
            .zip(half.rho.par_iter_mut())
            .enumerate()
            .with_min_len(PAR_MIN_LEN)
            .for_each(|(i, (rho, rh))| {
                *rh = advance_density(*rho, drhodt[i], hdt);
                *rho = advance_density(*rh, drhodt[i], hdt);
            });
    }
}

/// Second half kick with the derivatives at the end of the step.
pub fn kick<const D: usize>(
    p: &mut Particles<D>,
    half: &HalfStep<D>,
    dt: f64,
    integrate_density: bool,
    integrate_h: bool,
) {
    let hdt = 0.5 * dt;
    let fixed = &p.fixed;
    let (dvdt, dedt, drhodt, dhdt) = (&p.dvdt, &p.dedt, &p.drhodt, &p.dhdt);
    p.v.par_iter_mut()
        .enumerate()
        .with_min_len(PAR_MIN_LEN)
        .for_each(|(i, v)| {
            if !fixed[i] {
                *v = half.v[i] + dvdt[i] * hdt;
            }
        });
    p.e.par_iter_mut()
        .enumerate()
        .with_min_len(PAR_MIN_LEN)
        .for_each(|(i, e)| {
            if !fixed[i] {
                *e = half.e[i] + dedt[i] * hdt;
            }
        });
    if integrate_h {
        p.h.par_iter_mut()
            .enumerate()
            .with_min_len(PAR_MIN_LEN)
            .for_each(|(i, h)| {
                *h = half.h[i] + dhdt[i] * hdt;
            });
    }
    if let Some(st) = p.stress.as_mut() {
        let (dsdt, s_half) = (&st.dsdt, &st.s_half);
        st.s.par_iter_mut()
            .enumerate()
            .with_min_len(PAR_MIN_LEN)
            .for_each(|(i, s)| {
                *s = s_half[i] + dsdt[i] * hdt;
            });
    }
    if integrate_density {
        p.rho
            .par_iter_mut()
            .enumerate()
            .with_min_len(PAR_MIN_LEN)
            .for_each(|(i, rho)| {
                *rho = advance_density(half.rho[i], drhodt[i], hdt);
            });
    }
}
