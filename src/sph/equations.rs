//! The SPH equations of the MAGI paper (Libersky, Allahdadi & Carney; Libersky & Petschek 1991):
//!
//! - (6) summation density ρ_i = Σ_j m_j W_ij (self term included);
//! - continuity, the alternative: dρ_i/dt = Σ_j m_j v_ij · ∇_i W_ij;
//! - (7) momentum dv_i/dt = −Σ_j m_j (P_i/ρ_i² + P_j/ρ_j² + Π_ij) ∇_i W_ij;
//! - (8) energy de_i/dt = (P_i/ρ_i²) Σ_j m_j v_ij · ∇_i W_ij + ½ Σ_j m_j Π_ij v_ij · ∇_i W_ij;
//! - variable smoothing length dh_i/dt = −(h_i / (D ρ_i)) dρ_i/dt (Benz 1990);
//! - with `[sph.conductivity]`, Price's (2008) artificial conductivity in (8)
//!   ([`super::conductivity`]).
//! - with `sph.fluid_gradient = "corrected"`, the symmetrised corrected gradient
//!   G_ij = ½ (L_i + L_j) ∇_i W_ij (Bonet & Lok 1999) in place of ∇_i W_ij in (7), (8) and
//!   continuity ([`super::gradient`]).
//!
//! W_ij = W(r_ij, h_ij) with the symmetric h_ij = (h_i + h_j)/2 and ∇_i W_ij = W'(r_ij) x_ij / r_ij,
//! x_ij = x_i − x_j, v_ij = v_i − v_j. Every loop gathers over the neighbours of one particle in a
//! fixed order, so results do not depend on the thread count; the pair term of (7) is exactly
//! antisymmetric in i ↔ j, so total momentum is conserved to round-off.

use super::compatible::{PairShare, PairWork};
use super::gradient::Correction;
use super::kernel::KernelShape;
use super::neighbors::NeighborList;
use super::particles::{Particles, Vector};
use super::switches::ViscosityScale;
use super::viscosity::Viscosity;
use super::PAR_MIN_LEN;
use crate::material::Material;
use rayon::prelude::*;

/// Options of the force evaluation that come from the deck.
#[derive(Clone, Copy, Debug)]
pub struct ForceOptions {
    /// Artificial viscosity coefficients.
    pub viscosity: Viscosity,
    /// Variable smoothing length.
    pub variable_h: bool,
    /// Integrate h with dh/dt = −h/(Dρ) dρ/dt (continuity density); with summation density h
    /// is set from the density instead.
    pub integrate_h: bool,
    /// Pair form between particles of different materials ([`super::solid::InterfaceForm`]).
    pub interface: super::solid::InterfaceForm,
    /// Artificial conductivity (Price 2008), fluids only; `None` = off.
    pub conductivity: Option<super::conductivity::Conductivity>,
    /// The kernel gradient of the fluid loop ([`super::gradient`]).
    pub gradient: super::gradient::FluidGradient,
}

/// Summation density, equation (6). Fixed particles keep their density.
pub fn summation_density<const D: usize, K: KernelShape>(p: &mut Particles<D>, nl: &NeighborList) {
    let (x, m, h, fixed) = (&p.x, &p.m, &p.h, &p.fixed);
    // A neighbour sum per particle: split at the default grain, unlike the cheap passes.
    p.rho.par_iter_mut().enumerate().for_each(|(i, rho)| {
        if fixed[i] {
            return;
        }
        let mut sum = m[i] * K::w(0.0, h[i], D);
        for &j in nl.of(i) {
            let j = j as usize;
            let hij = 0.5 * (h[i] + h[j]);
            let r = (x[i] - x[j]).norm();
            sum += m[j] * K::w(r, hij, D);
        }
        *rho = sum;
    });
}

/// Pressure and sound speed from each material's EOS. Dispatch is per material: the particles
/// of one material are swept with that material's EOS.
pub fn update_eos<const D: usize>(p: &mut Particles<D>, materials: &[Material]) {
    let (rho, e, mat) = (&p.rho, &p.e, &p.material);
    // One pass, each particle with its own material's EOS.
    p.p.par_iter_mut()
        .zip(p.c.par_iter_mut())
        .enumerate()
        .with_min_len(PAR_MIN_LEN)
        .for_each(|(i, (pi, ci))| {
            if let Some(material) = materials.get(mat[i] as usize) {
                let (pp, cc) = material.eos.pressure_and_sound_speed(rho[i], e[i]);
                *pi = pp;
                *ci = cc;
            }
        });
}

/// The per-particle sums of one force evaluation.
#[derive(Clone, Copy)]
pub(crate) struct Sums<const D: usize> {
    /// Acceleration.
    pub a: Vector<D>,
    /// de/dt.
    pub de: f64,
    /// dρ/dt.
    pub drho: f64,
    /// Largest |μ_ij|.
    pub mu_max: f64,
    /// Largest |v_ij|.
    pub vrel_max: f64,
}

/// Momentum (7), energy (8), continuity and dh/dt, with Monaghan–Gingold viscosity.
/// Fixed particles receive no derivatives.
pub fn forces<const D: usize, K: KernelShape>(
    p: &mut Particles<D>,
    nl: &NeighborList,
    opt: &ForceOptions,
) {
    let none = Correction::none();
    forces_scaled::<D, K>(p, nl, opt, &ViscosityScale::default(), &none, None);
}

/// [`forces`] with Π_ij multiplied by the switches' pair factor `scale.pair(i, j)`, the pair
/// gradient `corr.pair(i, j, ∇_i W_ij)` in momentum, energy and continuity (∇_i W_ij itself
/// without correction, [`super::gradient`]), recording each pair's share of the work into
/// `work` when given (compatible energy, [`super::compatible`]; its rows must be reset to the
/// particle count).
pub fn forces_scaled<const D: usize, K: KernelShape>(
    p: &mut Particles<D>,
    nl: &NeighborList,
    opt: &ForceOptions,
    scale: &ViscosityScale,
    corr: &Correction<D>,
    work: Option<&mut PairWork<D>>,
) {
    let record = work.is_some();
    let n = p.len();
    let visc = opt.viscosity;
    let visc_on = !visc.is_off();
    let sums: Vec<(Sums<D>, Vec<PairShare<D>>, f64)> = {
        let (x, v, m, rho, pr, c, h) = (&p.x, &p.v, &p.m, &p.rho, &p.p, &p.c, &p.h);
        let (material, e) = (&p.material, &p.e);
        let cond = opt.conductivity;
        let volume_form = opt.interface == super::solid::InterfaceForm::Volume;
        (0..n)
            .into_par_iter()
            .map(|i| {
                let mut s = Sums {
                    a: Vector::<D>::zeros(),
                    de: 0.0,
                    drho: 0.0,
                    mu_max: 0.0,
                    vrel_max: 0.0,
                };
                let (xi, vi, hi, ci, rhoi) = (x[i], v[i], h[i], c[i], rho[i]);
                let pi_rho2 = pr[i] / (rhoi * rhoi);
                let mut vdw_sum = 0.0;
                let mut visc_de = 0.0;
                let mut cond_de = 0.0;
                let mut row = Vec::new();
                for &j in nl.of(i) {
                    let j = j as usize;
                    let dx = xi - x[j];
                    let r2 = dx.norm_squared();
                    if r2 == 0.0 {
                        continue;
                    }
                    let r = r2.sqrt();
                    let hij = 0.5 * (hi + h[j]);
                    let dw_dr = K::dw_dr(r, hij, D);
                    let grad = corr.pair(i, j, dx * (dw_dr / r));
                    if let Some(k) = &cond {
                        let rho_mean = 0.5 * (rhoi + rho[j]);
                        cond_de += m[j] * k.de(e[i] - e[j], pr[i] - pr[j], rho_mean, dw_dr);
                    }
                    let dv = vi - v[j];
                    let vdotr = dv.dot(&dx);
                    let vdw = dv.dot(&grad);
                    let mj = m[j];
                    // Across materials in the volume form (InterfaceForm::Volume), p/ρ² →
                    // p/(ρ_i ρ_j) and m_j → ρ_i V_j: the pressure pair and continuity weigh m_j
                    // by ρ_i/ρ_j with p_j/ρ_j² → p_j/ρ_i²; the viscosity keeps m_j (symmetric).
                    let cross = volume_form && material[i] != material[j];
                    let (mp, pj_rho2) = if cross {
                        (mj * rhoi / rho[j], pr[j] / (rhoi * rhoi))
                    } else {
                        (mj, pr[j] / (rho[j] * rho[j]))
                    };
                    let mut coef = pi_rho2 + pj_rho2;
                    let mut pij_pair = 0.0;
                    if visc_on {
                        let (pij, mu) =
                            visc.pi(vdotr, r2, hij, 0.5 * (ci + c[j]), 0.5 * (rhoi + rho[j]));
                        let pij = pij * scale.pair(i, j);
                        pij_pair = pij;
                        if cross {
                            s.a -= grad * (mj * pij);
                        } else {
                            coef += pij;
                        }
                        visc_de += mj * pij * vdw;
                        s.mu_max = s.mu_max.max(-mu);
                    }
                    s.a -= grad * (mp * coef);
                    if record {
                        // w_ij = (m'_j p_i/ρ_i² + ½ m_j Π_ij) ∇_i W_ij: de_i/dt = Σ w_ij·v_ij.
                        let share = grad * (mp * pi_rho2 + 0.5 * mj * pij_pair);
                        row.push((j as u32, 0u8, share));
                    }
                    vdw_sum += mp * vdw;
                    s.vrel_max = s.vrel_max.max(dv.norm_squared());
                }
                s.vrel_max = s.vrel_max.sqrt();
                s.de = pi_rho2 * vdw_sum + 0.5 * visc_de + cond_de;
                s.drho = vdw_sum;
                (s, row, cond_de)
            })
            .collect()
    };
    let mut work = work;
    for (i, (s, row, cond)) in sums.into_iter().enumerate() {
        store(p, i, &s, opt);
        if let Some(w) = work.as_deref_mut() {
            w.rows[i] = row;
            w.other[i] = cond;
        }
    }
}

/// Stores one particle's pair sums as its derivatives (shared by the fluid and solid loops).
/// Fixed particles keep their state, but their de/dt is the work the rest of the matter does on
/// them (the boundary-work term of the energy budget) and their density still evolves. Their
/// dv/dt is the force per unit mass the matter exerts on them, never integrated (the integrator
/// skips fixed particles) but summed into the wrench on a rigid body by
/// [`crate::coupling::boundary`].
#[inline]
pub(crate) fn store<const D: usize>(
    p: &mut Particles<D>,
    i: usize,
    s: &Sums<D>,
    opt: &ForceOptions,
) {
    p.dvdt[i] = s.a;
    p.dedt[i] = s.de;
    p.drhodt[i] = s.drho;
    p.mu_max[i] = s.mu_max;
    p.vrel_max[i] = s.vrel_max;
    p.dhdt[i] = if opt.variable_h && opt.integrate_h && !p.fixed[i] {
        -p.h[i] / (D as f64 * p.rho[i]) * s.drho
    } else {
        0.0
    };
}
