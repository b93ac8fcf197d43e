//! The pair loops of solids: the velocity gradient (with the optional Randles–Libersky /
//! Bonet–Lok correction), Monaghan's artificial stress, and momentum and energy with the full
//! Cauchy stress σ = −p I + S (Libersky & Petschek 1991; Gray, Monaghan & Swift 2001).
//!
//! - Corrected kernel gradient (Randles & Libersky 1996; Bonet & Lok 1999), when the deck asks:
//!   ∇̃_i W_ij = B_i⁻ᵀ ∇_i W_ij with B_i = Σ_j V_j (x_j − x_i) ⊗ ∇_i W_ij, V_j = m_j/ρ_j, which
//!   makes the velocity gradient exact for linear fields, also at free surfaces; else B = I.
//! - Velocity gradient: L_i = Σ_j V_j (v_j − v_i) ⊗ ∇̃_i W_ij.
//! - Momentum: dv_i/dt = Σ_j m_j (σ_i/ρ_i² ∇̃_i W_ij + σ_j/ρ_j² ∇̃_j W_ij −
//!   (Π_ij I − f_ij^n (R_i + R_j)) ∇_i W_ij), with ∇̃_j W_ij = B_j⁻ᵀ ∇_i W_ij: each particle's
//!   stress acts through its own correction, so the pair force stays antisymmetric and momentum
//!   is conserved to round-off. Correcting the momentum equation as well as L matters where the
//!   kernel is truncated: uncorrected, the outer rows of a bent plate pass on only a fraction of
//!   their axial stress gradient, and the plate is too soft (its period too long; the errors
//!   with L alone corrected and with both: `validation/oscillating_plate/README.md`).
//! - Energy: de_i/dt = −Σ_j m_j v_ij · (σ_i/ρ_i²) ∇̃_i W_ij + ½ Σ_j m_j Π_ij v_ij · ∇_i W_ij
//!   − ½ Σ_j m_j f_ij^n v_ij · (R_i + R_j) ∇_i W_ij, which conserves total energy exactly with
//!   the momentum equation above (for σ = −pI and B = I it is the paper's eq. 8).
//! - Artificial stress (Gray et al. 2001): in the principal frame of σ_i, R_i = −ε σ_a/ρ_i² for
//!   each tensile principal stress σ_a > 0, else 0; f_ij = W(r_ij)/W(Δp), with Δp the initial
//!   spacing; defaults ε = 0.3, n = 4.

use super::equations::ForceOptions;
use super::kernel::KernelShape;
use super::neighbors::{within, NeighborList};
use super::pairs::{self, StripSums};
use super::particles::{Particles, Vector};
use super::solid_pairs::{self, Isa, Packed, PairParams, PairScratch, PairSums, SolidWork};
use super::stress::{effective_stress, Matrix, StressFields};
use super::switches::ViscosityScale;
use super::PAR_MIN_LEN;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// `[sph.artificial_stress]`: Monaghan's cure of the tensile instability.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArtificialStress {
    /// ε, the fraction of the tensile stress; default 0.3 (Gray et al. 2001).
    #[serde(default = "default_eps")]
    pub epsilon: f64,
    /// n, the exponent of f_ij = W(r)/W(Δp); default 4 (Gray et al. 2001).
    #[serde(default = "default_n")]
    pub n: f64,
}

fn default_eps() -> f64 {
    0.3
}
fn default_n() -> f64 {
    4.0
}

impl Default for ArtificialStress {
    fn default() -> Self {
        ArtificialStress {
            epsilon: default_eps(),
            n: default_n(),
        }
    }
}

/// How particles of different bodies interact (`[sph] body_contact`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BodyContact {
    /// One continuum: bodies interact through the full stress, like the particles of one body
    /// (the MAGI paper's treatment; default).
    #[default]
    Continuum,
    /// Frictionless contact: between particles of different bodies only compressive pressure
    /// (and viscosity) acts, no shear, no tension and no artificial stress, and neither sees the
    /// other in its velocity gradient; so bodies that touch can slide and part again instead of
    /// sticking (the contact treatment of e.g. Campbell, Vignjevic & Libersky 2000).
    Frictionless,
}

/// How a pair of particles of different materials enters momentum, energy and continuity
/// (`[sph] material_interface`).
///
/// - `mass` (default): the standard forms, with σ_i/ρ_i² + σ_j/ρ_j² and dρ_i/dt ∋ m_j v_ij·∇W_ij
///   for every pair.
/// - `volume`: across materials only, the two-phase forms of Colagrossi & Landrini (2003,
///   J. Comput. Phys. 191, 448; also Hu & Adams 2006, J. Comput. Phys. 213, 844), pair by pair:
///   m_i dv_i/dt ∋ V_i V_j (σ_i + σ_j) ∇W_ij, i.e. σ/ρ_i² → σ/(ρ_i ρ_j);
///   de_i/dt ∋ −(m_j/(ρ_i ρ_j)) v_ij · σ_i ∇W_ij; dρ_i/dt ∋ ρ_i V_j v_ij · ∇W_ij (V = m/ρ).
///   Each pair's force stays antisymmetric and its work balances the two energy terms, so
///   momentum and total energy are conserved as before, and de_i = (p_i/ρ_i²) dρ_i holds pair
///   by pair (thermodynamically consistent). Why: with the mass form a light particle beside a
///   dense one has its density changed ρ_j/ρ_i times faster than the velocity divergence says
///   (5× for CCl4 on steel), and its own σ_i/ρ_i² acts with the neighbour's mass: a liquid
///   particle leaving the casing of `decks/magi_figure5.toml` is drained to ρ → 0 and blown
///   away (|v| → 7e3 km/s, then NaN). Within one material both forms are the same
///   to first order, and pairs of one material keep the mass form.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InterfaceForm {
    /// σ/ρ² and m_j in every pair.
    #[default]
    Mass,
    /// Volume (two-phase) form between particles of different materials.
    Volume,
}

/// Options of the solid pair loops.
#[derive(Clone, Copy, Debug)]
pub struct SolidOptions {
    /// Kernel-gradient correction of the velocity gradient.
    pub corrected_gradient: bool,
    /// Artificial stress, when enabled.
    pub artificial_stress: Option<ArtificialStress>,
    /// Interaction between particles of different bodies.
    pub body_contact: BodyContact,
}

/// R_i of the artificial stress of one particle (module doc) from its effective stress `sig`.
fn artificial_stress_tensor<const D: usize>(sig: Matrix<D>, rho: f64, eps: f64) -> Matrix<D> {
    let mut r = Matrix::<D>::zeros();
    if all_compressive(&sig) {
        // Every principal stress < 0: R = 0, as the rotations below would give.
        return r;
    }
    let (lam, q) = symmetric_eigen(sig);
    let rho2 = rho * rho;
    for a in 0..D {
        if lam[a] > 0.0 {
            let qa = q.column(a);
            r -= qa * qa.transpose() * (eps * lam[a] / rho2);
        }
    }
    r
}

/// True when every eigenvalue of the symmetric `a` is negative by a margin that the round-off
/// of [`symmetric_eigen`] (a few ulps of |a|) cannot cross: each Gershgorin disc,
/// a_kk + Σ_{l≠k} |a_kl|, lies below −10⁻⁹ |a|. A compressed particle (most of them in an
/// impact) then skips the rotations, with the same R = 0 they would give.
fn all_compressive<const D: usize>(a: &Matrix<D>) -> bool {
    let margin = 1e-9 * a.norm();
    (0..D).all(|k| {
        let off: f64 = (0..D).filter(|&l| l != k).map(|l| a[(k, l)].abs()).sum();
        a[(k, k)] + off < -margin
    })
}

/// Eigenvalues and eigenvectors (columns) of a symmetric D×D matrix by cyclic Jacobi rotations
/// (Golub & Van Loan §8.5), exact to round-off for D ≤ 3 within a few sweeps.
pub fn symmetric_eigen<const D: usize>(mut a: Matrix<D>) -> (Vector<D>, Matrix<D>) {
    let mut q = Matrix::<D>::identity();
    for _ in 0..16 {
        let off: f64 = (0..D)
            .flat_map(|i| (0..D).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[(i, j)] * a[(i, j)])
            .sum();
        if off <= 1e-30 * a.norm_squared().max(f64::MIN_POSITIVE) {
            break;
        }
        for pi in 0..D {
            for qi in pi + 1..D {
                let apq = a[(pi, qi)];
                if apq == 0.0 {
                    continue;
                }
                let theta = (a[(qi, qi)] - a[(pi, pi)]) / (2.0 * apq);
                let sign = if theta >= 0.0 { 1.0 } else { -1.0 };
                let t = sign / (theta.abs() + (theta * theta + 1.0).sqrt());
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                let mut rot = Matrix::<D>::identity();
                rot[(pi, pi)] = c;
                rot[(qi, qi)] = c;
                rot[(pi, qi)] = s;
                rot[(qi, pi)] = -s;
                a = rot.transpose() * a * rot;
                q *= rot;
            }
        }
    }
    (Vector::<D>::from_fn(|k, _| a[(k, k)]), q)
}

/// B_i⁻ᵀ for every particle, B_i = −Σ_j V_j (x_i − x_j) ⊗ ∇_i W_ij over the pairs that enter
/// the velocity gradient; the identity where B is singular or not finite (an isolated particle).
fn correction_matrices<const D: usize, K: KernelShape>(
    p: &Particles<D>,
    nl: &NeighborList,
    frictionless: bool,
) -> Vec<Matrix<D>> {
    let (x, m, rho, h, body) = (&p.x, &p.m, &p.rho, &p.h, &p.body);
    (0..p.len())
        .into_par_iter()
        .map(|i| {
            let mut b = Matrix::<D>::zeros();
            for &j in nl.of(i) {
                let j = j as usize;
                if frictionless && body[i] != body[j] {
                    continue;
                }
                // Verlet candidates beyond the support are skipped (the test of the search).
                if !within(&x[i], &x[j], h[i] + h[j]) {
                    continue;
                }
                let dx = x[i] - x[j];
                let r2 = dx.norm_squared();
                if r2 == 0.0 {
                    continue;
                }
                let r = r2.sqrt();
                let grad = dx * (K::dw_dr(r, 0.5 * (h[i] + h[j]), D) / r);
                b -= dx * grad.transpose() * (m[j] / rho[j]);
            }
            match b.try_inverse() {
                Some(bi) if bi.iter().all(|c| c.is_finite()) => bi.transpose(),
                _ => Matrix::<D>::identity(),
            }
        })
        .collect()
}

/// Momentum, energy and continuity with the full stress; fills the same derivative fields as
/// [`super::equations::forces`], and the velocity gradient `st.grad_v` (module doc) in the same
/// neighbour pass: the forces use the stress predicted at the end of the step, the gradient feeds
/// the next stress rate. Fixed particles receive no acceleration. `nl` may hold pairs beyond
/// the support, as a Verlet list's candidates do ([`super::verlet`]): they are skipped with the
/// test of [`NeighborList::exact`], so either list gives the same bits.
pub fn solid_forces<const D: usize, K: KernelShape>(
    p: &mut Particles<D>,
    st: &mut StressFields<D>,
    nl: &NeighborList,
    opt: &ForceOptions,
    solid: &SolidOptions,
) {
    solid_forces_scaled::<D, K>(p, st, nl, opt, solid, &ViscosityScale::default());
}

/// [`solid_forces`] with Π_ij multiplied by the switches' pair factor `visc_scale.pair(i, j)`.
pub fn solid_forces_scaled<const D: usize, K: KernelShape>(
    p: &mut Particles<D>,
    st: &mut StressFields<D>,
    nl: &NeighborList,
    opt: &ForceOptions,
    solid: &SolidOptions,
    visc_scale: &ViscosityScale,
) {
    let mut work = SolidWork::default();
    solid_forces_in::<D, K>(p, st, nl, opt, solid, visc_scale, &mut work);
}

/// [`solid_forces_scaled`] with the buffers of `work`, kept by the caller from one evaluation to
/// the next. The pair arithmetic is [`super::solid_pairs`]'.
pub fn solid_forces_in<const D: usize, K: KernelShape>(
    p: &mut Particles<D>,
    st: &mut StressFields<D>,
    nl: &NeighborList,
    opt: &ForceOptions,
    solid: &SolidOptions,
    visc_scale: &ViscosityScale,
    work: &mut SolidWork<D>,
) {
    let n = p.len();
    let prm = PairParams {
        visc: opt.viscosity,
        visc_on: !opt.viscosity.is_off(),
        art_n: solid.artificial_stress.map(|a| a.n),
        frictionless: solid.body_contact == BodyContact::Frictionless,
        volume_form: opt.interface == InterfaceForm::Volume,
        switches: !visc_scale.is_identity(),
    };
    let eps = solid.artificial_stress.map(|a| a.epsilon);
    pack(p, st, eps, visc_scale, &mut work.packed, &mut work.xh);
    // B_i⁻ᵀ per particle when corrected (identity otherwise: no pass, no cost).
    let binv_t: Vec<Matrix<D>> = if solid.corrected_gradient {
        correction_matrices::<D, K>(p, nl, prm.frictionless)
    } else {
        Vec::new()
    };
    let isa = Isa::detect();
    let (pk, xh) = (&work.packed, &work.xh);
    // One evaluation per pair ([`pairs`]): with x_ji = −x_ij, v_ji = −v_ij and the symmetric
    // h_ij, Π_ij, f_ij and R_i + R_j, particle j's terms of the module doc's sums are the
    // pair's force with the opposite sign, −m_i m_j F_ij, its own work
    // −m_i v_ij·(σ_j/ρ_j² ∇̃_j W_ij + ½ (Π…) ∇W_ij), its continuity term m_i v_ij·∇W_ij and
    // its velocity gradient −V_i v_ij ⊗ ∇̃_j W_ij.
    pairs::accumulate_into(
        n,
        nl,
        &mut work.sums,
        |i, upper, sums: &mut StripSums<'_, PairSums<D>>, scratch: &mut PairScratch| {
            solid_pairs::visit_with::<D, K>(isa, i, upper, sums, scratch, pk, xh, &binv_t, &prm);
        },
    );
    for (i, s) in work.sums.iter().enumerate() {
        let pair = super::equations::Sums {
            a: s.a,
            de: s.de,
            drho: s.drho,
            mu_max: s.mu_max,
            vrel_max: s.vrel2_max.sqrt(),
        };
        super::equations::store(p, i, &pair, opt);
        st.grad_v[i] = s.grad_v;
    }
}

/// Fills `packed` with every particle's record ([`Packed`]) and `xh` with its x and h: σ/ρ² with σ = −p I + S (damage
/// applied), R_i of the artificial stress when `eps` is given, the switches' factors.
fn pack<const D: usize>(
    p: &Particles<D>,
    st: &StressFields<D>,
    eps: Option<f64>,
    scale: &ViscosityScale,
    packed: &mut Vec<Packed<D>>,
    xh: &mut Vec<[f64; 4]>,
) {
    packed.resize(p.len(), Packed::default());
    xh.resize(p.len(), [0.0; 4]);
    packed
        .par_iter_mut()
        .zip(xh.par_iter_mut())
        .with_min_len(PAR_MIN_LEN)
        .enumerate()
        .for_each(|(i, (k, xh))| {
            xh[..D].copy_from_slice(p.x[i].as_slice());
            xh[3] = p.h[i];
            let (pr, rho) = (p.p[i], p.rho[i]);
            let sig = effective_stress(pr, &st.s[i], st.damage[i]);
            let r = eps.map_or([0.0; 6], |e| {
                solid_pairs::pack_sym(&artificial_stress_tensor(sig, rho, e), 1.0)
            });
            *k = Packed {
                x: p.x[i].into(),
                h: p.h[i],
                v: p.v[i].into(),
                sig: solid_pairs::pack_sym(&sig, rho * rho),
                r,
                c: p.c[i],
                rho,
                inv_rho: 1.0 / rho,
                m: p.m[i],
                vol: p.m[i] / rho,
                dp: st.spacing[i],
                alpha: scale.alpha.get(i).copied().unwrap_or(1.0),
                balsara: scale.balsara.get(i).copied().unwrap_or(1.0),
                contact: -(pr.max(0.0) / (rho * rho)),
                material: p.material[i],
                body: p.body[i],
            };
        });
}
