//! The pair arithmetic of [`super::solid::solid_forces`] laid out for the vector units.
//!
//! Per evaluation, every particle's fields that a pair reads are packed into one record
//! ([`Packed`]): position, velocity, σ/ρ² and the artificial stress R as the 6 (3 in 2D, 1 in
//! 1D) entries of a symmetric matrix, h, c, ρ, 1/ρ, m, V = m/ρ, Δp, the viscosity switches'
//! factors, the contact pressure term, material and body. The records live in a workspace kept
//! by the caller ([`SolidWork`]), so no step allocates them again.
//!
//! Then, for each particle i and its neighbours j > i ([`super::pairs`]), the pairs within the
//! support are taken [`L`] at a time: each lane holds one pair, and the lane loops below read
//! the neighbours' records by index (gathers) and carry no value from one lane to the next,
//! so the compiler turns them into vector instructions. They are compiled three times, for
//! AVX-512, for AVX2 and for the baseline x86-64 (or any other architecture), and the variant is
//! chosen at run time ([`Isa`]). All three perform the same IEEE operations in the same order
//! (Rust contracts no multiply-add into an FMA), so they give the same bits.
//!
//! Sums keep a fixed order: particle i's side of each pair is summed per lane over its list
//! and the lanes are then added in lane order; particle j's side is added to j's sums in slot
//! order by a scalar loop (the scatter). Neither depends on the number of threads, so runs on
//! any number of threads and restarts stay bit-identical. The pair terms are those of the
//! module doc of [`super::solid`]; the order of their operations differs in the last bits from
//! the pair-by-pair loop this replaced (e.g. f_ij = W(r)/W(Δp) is formed as f(r/h)/f(Δp/h),
//! the common σ_D/h^D cancelled).
//!
//! The kernel of a chunk (`chunk`) takes particle i and up to [`L`] neighbours and returns
//! both sides of every pair: a scheme that updates only an active set of particles (individual
//! time steps) can call it for the active i alone and scatter only the sides it needs.

// The lane loops index several arrays by lane and by component: index loops say it plainest.
#![allow(clippy::needless_range_loop)]

use super::kernel::KernelShape;
use super::pairs::{Accumulate, StripSums};
use super::particles::Vector;
use super::stress::Matrix;
use super::viscosity::Viscosity;

/// Pairs per lane group: one AVX-512 register of f64.
pub const L: usize = 8;

/// Entries of a symmetric D×D matrix: 1, 3 or 6.
const fn sym_len(d: usize) -> usize {
    d * (d + 1) / 2
}

/// The slot of entry (a, b) of a symmetric matrix in the packed form: the diagonal first,
/// then (0, 1), (0, 2), (1, 2).
#[inline(always)]
const fn sym(a: usize, b: usize, d: usize) -> usize {
    if a == b {
        a
    } else {
        d + a + b - 1
    }
}

/// The symmetric part (upper triangle) of `m` in the packed form.
pub fn pack_sym<const D: usize>(m: &Matrix<D>, scale: f64) -> [f64; 6] {
    let mut out = [0.0; 6];
    for a in 0..D {
        for b in a..D {
            out[sym(a, b, D)] = m[(a, b)] / scale;
        }
    }
    out
}

/// One particle's fields as the pair loop reads them (module doc).
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub struct Packed<const D: usize> {
    pub x: [f64; D],
    pub h: f64,
    pub v: [f64; D],
    /// σ/ρ², symmetric, packed (the diagonal first, then (0, 1), (0, 2), (1, 2)).
    pub sig: [f64; 6],
    /// The artificial stress R (zero without it), packed.
    pub r: [f64; 6],
    pub c: f64,
    pub rho: f64,
    pub inv_rho: f64,
    pub m: f64,
    /// V = m/ρ.
    pub vol: f64,
    /// Δp, the initial spacing.
    pub dp: f64,
    /// α_i/α_max of the time-dependent viscosity (1 without the switch).
    pub alpha: f64,
    /// Balsara's f_i (1 without the switch).
    pub balsara: f64,
    /// −max(p, 0)/ρ², the only stress between bodies in frictionless contact.
    pub contact: f64,
    pub material: u32,
    pub body: u32,
}

impl<const D: usize> Default for Packed<D> {
    fn default() -> Self {
        Packed {
            x: [0.0; D],
            h: 0.0,
            v: [0.0; D],
            sig: [0.0; 6],
            r: [0.0; 6],
            c: 0.0,
            rho: 0.0,
            inv_rho: 0.0,
            m: 0.0,
            vol: 0.0,
            dp: 0.0,
            alpha: 1.0,
            balsara: 1.0,
            contact: 0.0,
            material: 0,
            body: 0,
        }
    }
}

/// One particle's sums of the solid pair loop ([`super::pairs::accumulate_into`]).
#[derive(Clone, Copy, Debug)]
pub struct PairSums<const D: usize> {
    pub a: Vector<D>,
    pub de: f64,
    pub drho: f64,
    pub mu_max: f64,
    /// max |v_ij|² (the square root is taken once, at the end).
    pub vrel2_max: f64,
    pub grad_v: Matrix<D>,
}

impl<const D: usize> Accumulate for PairSums<D> {
    fn zero() -> Self {
        PairSums {
            a: Vector::<D>::zeros(),
            de: 0.0,
            drho: 0.0,
            mu_max: 0.0,
            vrel2_max: 0.0,
            grad_v: Matrix::<D>::zeros(),
        }
    }
    #[inline(always)]
    fn merge(&mut self, o: &Self) {
        self.a += o.a;
        self.de += o.de;
        self.drho += o.drho;
        self.mu_max = self.mu_max.max(o.mu_max);
        self.vrel2_max = self.vrel2_max.max(o.vrel2_max);
        self.grad_v += o.grad_v;
    }
}

/// The buffers of the solid pair loop, kept from one evaluation to the next (no allocation per
/// step once the particle count is reached).
#[derive(Clone, Debug, Default)]
pub struct SolidWork<const D: usize> {
    pub(super) packed: Vec<Packed<D>>,
    /// x and h of every particle, for the test of the support (a quarter of a record).
    pub(super) xh: Vec<[f64; 4]>,
    pub(super) sums: Vec<PairSums<D>>,
}

/// The instruction set a lane loop was compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// x86-64 with AVX-512F.
    Avx512,
    /// x86-64 with AVX2.
    Avx2,
    /// The target's baseline.
    Baseline,
}

impl Isa {
    /// The widest variant this processor runs.
    pub fn detect() -> Isa {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return Isa::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                return Isa::Avx2;
            }
        }
        Isa::Baseline
    }
}

/// What every pair of one evaluation shares.
#[derive(Clone, Copy)]
pub struct PairParams {
    pub visc: Viscosity,
    pub visc_on: bool,
    /// The artificial stress' exponent n, when it is on.
    pub art_n: Option<f64>,
    pub frictionless: bool,
    pub volume_form: bool,
    /// Whether either viscosity switch is on (else their factors are 1 and not read).
    pub switches: bool,
}

/// A strip's workspace: the neighbours of i within the support.
#[derive(Default)]
pub struct PairScratch {
    kept: Vec<u32>,
}

/// The scalar factors of a chunk's pairs (the first lane loop).
struct Scalars<const D: usize> {
    dx: [[f64; L]; D],
    dv: [[f64; L]; D],
    /// dW/dr / r.
    fac: [f64; L],
    /// r/h_ij and h_ij.
    q: [f64; L],
    hij: [f64; L],
    /// Π_ij × the switches' factor.
    pij: [f64; L],
    /// −μ_ij (≥ 0), or 0.
    mu: [f64; L],
    /// f_ij^n (0 without artificial stress and across a frictionless contact).
    fn_: [f64; L],
    across: [bool; L],
    volume: [bool; L],
}

/// Particle j's side of a chunk's pairs, for the scatter.
struct JSide {
    a: [[f64; L]; 3],
    de: [f64; L],
    drho: [f64; L],
    mu: [f64; L],
    dv2: [f64; L],
    gv: [[f64; L]; 9],
}

/// Particle i's sums per lane.
struct ISide {
    a: [[f64; L]; 3],
    de: [f64; L],
    drho: [f64; L],
    mu: [f64; L],
    dv2: [f64; L],
    gv: [[f64; L]; 9],
}

impl ISide {
    fn zero() -> Self {
        ISide {
            a: [[0.0; L]; 3],
            de: [0.0; L],
            drho: [0.0; L],
            mu: [0.0; L],
            dv2: [0.0; L],
            gv: [[0.0; L]; 9],
        }
    }
}

/// Particle i's neighbours j > i (`upper`) within the support, into `kept` (the test of the
/// search, [`within`](super::neighbors::within), branch-free, on the compact positions and smoothing lengths `xh`),
/// leaving out coincident pairs (r = 0), which carry no gradient.
#[inline(always)]
fn within_support<const D: usize>(i: usize, upper: &[u32], xh: &[[f64; 4]], kept: &mut Vec<u32>) {
    let xi = Vector::<D>::from_fn(|a, _| xh[i][a]);
    let hi = xh[i][3];
    kept.clear();
    kept.resize(upper.len(), 0);
    let mut k = 0;
    for &j in upper {
        let pj = &xh[j as usize];
        let xj = Vector::<D>::from_fn(|a, _| pj[a]);
        kept[k] = j;
        let r2 = (xi - xj).norm_squared();
        let reach = hi + pj[3];
        // `within`'s test, on the same r², and r > 0.
        k += usize::from((r2 < reach * reach) & (r2 > 0.0));
    }
    kept.truncate(k);
}

/// The first lane loops: separations, kernel gradient factor, viscosity, f_ij^n. Fields that
/// only an option reads (the switches' factors, body, material, Δp) are gathered in loops of
/// their own, run only when the option is on.
#[inline(always)]
fn scalars<const D: usize, K: KernelShape>(
    pi: &Packed<D>,
    idx: &[usize; L],
    pk: &[Packed<D>],
    prm: &PairParams,
    s: &mut Scalars<D>,
) {
    let last = pk.len() - 1;
    let mut switch = [1.0; L];
    if prm.switches {
        for l in 0..L {
            let pj = &pk[idx[l].min(last)];
            switch[l] = (0.5 * (pi.alpha + pj.alpha)) * (0.5 * (pi.balsara + pj.balsara));
        }
    }
    if prm.frictionless {
        for l in 0..L {
            s.across[l] = pi.body != pk[idx[l].min(last)].body;
        }
    }
    if prm.volume_form {
        for l in 0..L {
            s.volume[l] = pi.material != pk[idx[l].min(last)].material;
        }
    }
    for l in 0..L {
        let pj = &pk[idx[l].min(last)];
        let mut r2 = 0.0;
        let mut vdotr = 0.0;
        for a in 0..D {
            let dx = pi.x[a] - pj.x[a];
            let dv = pi.v[a] - pj.v[a];
            s.dx[a][l] = dx;
            s.dv[a][l] = dv;
            r2 += dx * dx;
            vdotr += dv * dx;
        }
        let r = r2.sqrt();
        let hij = 0.5 * (pi.h + pj.h);
        let q = r / hij;
        s.q[l] = q;
        s.hij[l] = hij;
        s.fac[l] = K::dw_dr_scale(hij, D) * K::df(q, D) / r;
        let (pij, mu) = prm
            .visc
            .pi(vdotr, r2, hij, 0.5 * (pi.c + pj.c), 0.5 * (pi.rho + pj.rho));
        s.pij[l] = if prm.visc_on { pij * switch[l] } else { 0.0 };
        s.mu[l] = if prm.visc_on { -mu } else { 0.0 };
    }
    match prm.art_n {
        Some(n) => {
            let n4 = n == 4.0;
            for l in 0..L {
                let pj = &pk[idx[l].min(last)];
                // f_ij = W(r)/W(Δp) at h_ij: the σ_D/h^D of both cancel.
                let f = K::f(s.q[l], D) / K::f(0.5 * (pi.dp + pj.dp) / s.hij[l], D);
                let f2 = f * f;
                let v = if n4 { f2 * f2 } else { f };
                s.fn_[l] = if s.across[l] { 0.0 } else { v };
            }
            if !n4 {
                for f in s.fn_.iter_mut() {
                    *f = f.powf(n);
                }
            }
        }
        None => s.fn_ = [0.0; L],
    }
}

/// The second lane loop: the tensor terms of both sides. `binv` holds B⁻ᵀ per particle when
/// `CORR` (the corrected gradient), else nothing.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn tensors<const D: usize, const CORR: bool>(
    pi: &Packed<D>,
    binv_i: &Matrix<D>,
    idx: &[usize; L],
    live: usize,
    pk: &[Packed<D>],
    binv: &[Matrix<D>],
    s: &Scalars<D>,
    (art, frictionless, volume_form): (bool, bool, bool),
    isum: &mut ISide,
    j: &mut JSide,
) {
    let last = pk.len() - 1;
    let blast = binv.len().saturating_sub(1);
    let ns = sym_len(D);
    // f_ij^n (R_i + R_j) ∇W, only with artificial stress.
    let mut rsg = [[0.0; L]; D];
    if art {
        for l in 0..L {
            let pj = &pk[idx[l].min(last)];
            let mut rs = [0.0; 6];
            for k in 0..ns {
                rs[k] = pi.r[k] + pj.r[k];
            }
            for a in 0..D {
                let mut z = 0.0;
                for b in 0..D {
                    z += rs[sym(a, b, D)] * (s.dx[b][l] * s.fac[l]);
                }
                rsg[a][l] = s.fn_[l] * z;
            }
        }
    }
    // The contact term of j (frictionless contact only).
    let mut cj = [0.0; L];
    if frictionless {
        for l in 0..L {
            cj[l] = pk[idx[l].min(last)].contact;
        }
    }
    // The volume form's ρ_i/ρ_j, ρ_j/ρ_i, ρ_i V_j and ρ_j V_i (only across materials).
    let (mut qi, mut qj) = ([1.0; L], [1.0; L]);
    let (mut ri_vj, mut rj_vi) = ([0.0; L], [0.0; L]);
    if volume_form {
        for l in 0..L {
            let pj = &pk[idx[l].min(last)];
            if s.volume[l] {
                qi[l] = pi.rho * pj.inv_rho;
                qj[l] = pj.rho * pi.inv_rho;
            }
            ri_vj[l] = pi.rho * pj.vol;
            rj_vi[l] = pj.rho * pi.vol;
        }
    }
    for l in 0..L {
        let jl = idx[l].min(last);
        let pj = &pk[jl];
        let fac = s.fac[l];
        let mut g = [0.0; D];
        let mut dv = [0.0; D];
        for a in 0..D {
            g[a] = s.dx[a][l] * fac;
            dv[a] = s.dv[a][l];
        }
        // ∇̃_i W = B_i⁻ᵀ ∇W, ∇̃_j W = B_j⁻ᵀ ∇W.
        let (mut gi, mut gj) = (g, g);
        if CORR {
            let bj = &binv[jl.min(blast)];
            for a in 0..D {
                let (mut si, mut sj) = (0.0, 0.0);
                for b in 0..D {
                    si += binv_i[(a, b)] * g[b];
                    sj += bj[(a, b)] * g[b];
                }
                gi[a] = si;
                gj[a] = sj;
            }
        }
        let across = s.across[l];
        let volume = s.volume[l];
        // σ_i/ρ_i² and σ_j/ρ_j² (−max(p, 0)/ρ² I across a frictionless contact; × ρ_i/ρ_j and
        // × ρ_j/ρ_i in the volume form).
        let mut si = [0.0; 6];
        let mut sj = [0.0; 6];
        for k in 0..ns {
            let diag = k < D;
            let ci = if diag { pi.contact } else { 0.0 };
            let cjk = if diag { cj[l] } else { 0.0 };
            si[k] = (if across { ci } else { pi.sig[k] }) * qi[l];
            sj[k] = (if across { cjk } else { pj.sig[k] }) * qj[l];
        }
        let pij = s.pij[l];
        let mut ti = [0.0; D];
        let mut tj = [0.0; D];
        let mut symg = [0.0; D];
        for a in 0..D {
            let (mut x, mut y) = (0.0, 0.0);
            for b in 0..D {
                let k = sym(a, b, D);
                x += si[k] * gi[b];
                y += sj[k] * gj[b];
            }
            ti[a] = x;
            tj[a] = y;
            // (−Π_ij I + f_ij^n (R_i + R_j)) ∇W.
            symg[a] = rsg[a][l] - pij * g[a];
        }
        let (mut wi, mut wj, mut dvg, mut dv2) = (0.0, 0.0, 0.0, 0.0);
        for a in 0..D {
            let half = 0.5 * symg[a];
            wi += dv[a] * (ti[a] + half);
            wj += dv[a] * (tj[a] + half);
            dvg += dv[a] * g[a];
            dv2 += dv[a] * dv[a];
        }
        let (drho_i, drho_j) = if volume {
            (ri_vj[l] * dvg, rj_vi[l] * dvg)
        } else {
            (pj.m * dvg, pi.m * dvg)
        };
        let on = l < live;
        let keep = |x: f64| if on { x } else { 0.0 };
        for a in 0..D {
            let force = ti[a] + tj[a] + symg[a];
            isum.a[a][l] += keep(force * pj.m);
            j.a[a][l] = force * pi.m;
        }
        isum.de[l] -= keep(pj.m * wi);
        j.de[l] = pi.m * wj;
        isum.drho[l] += keep(drho_i);
        j.drho[l] = drho_j;
        let mu = keep(s.mu[l]);
        isum.mu[l] = isum.mu[l].max(mu);
        j.mu[l] = mu;
        isum.dv2[l] = isum.dv2[l].max(keep(dv2));
        j.dv2[l] = dv2;
        // L_i −= V_j v_ij ⊗ ∇̃_i W, L_j −= V_i v_ij ⊗ ∇̃_j W, not across a frictionless contact.
        let (vj, vi) = if across { (0.0, 0.0) } else { (pj.vol, pi.vol) };
        for a in 0..D {
            for b in 0..D {
                isum.gv[a * D + b][l] -= keep(dv[a] * gi[b] * vj);
                j.gv[a * D + b][l] = dv[a] * gj[b] * vi;
            }
        }
    }
}

/// One chunk: up to [`L`] neighbours `idx[..live]` of particle i (the rest repeat one of them
/// and are masked); i's side into `isum`, j's side into `j`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn chunk<const D: usize, K: KernelShape, const CORR: bool>(
    i: usize,
    idx: &[usize; L],
    live: usize,
    pk: &[Packed<D>],
    binv: &[Matrix<D>],
    prm: &PairParams,
    isum: &mut ISide,
    j: &mut JSide,
) {
    let pi = pk[i];
    let binv_i = if CORR {
        binv[i]
    } else {
        Matrix::<D>::identity()
    };
    let mut s = Scalars::<D> {
        dx: [[0.0; L]; D],
        dv: [[0.0; L]; D],
        fac: [0.0; L],
        q: [0.0; L],
        hij: [0.0; L],
        pij: [0.0; L],
        mu: [0.0; L],
        fn_: [0.0; L],
        across: [false; L],
        volume: [false; L],
    };
    scalars::<D, K>(&pi, idx, pk, prm, &mut s);
    let flags = (prm.art_n.is_some(), prm.frictionless, prm.volume_form);
    tensors::<D, CORR>(&pi, &binv_i, idx, live, pk, binv, &s, flags, isum, j);
}

/// Particle i's visit of the pair loop ([`super::pairs::accumulate_into`]): its pairs j > i in
/// chunks of [`L`], i's side summed per lane and then in lane order, j's side scattered in slot
/// order.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn visit<const D: usize, K: KernelShape, const CORR: bool>(
    i: usize,
    upper: &[u32],
    sums: &mut StripSums<'_, PairSums<D>>,
    scratch: &mut PairScratch,
    pk: &[Packed<D>],
    xh: &[[f64; 4]],
    binv: &[Matrix<D>],
    prm: &PairParams,
) {
    within_support::<D>(i, upper, xh, &mut scratch.kept);
    let mut isum = ISide::zero();
    let mut js = JSide {
        a: [[0.0; L]; 3],
        de: [0.0; L],
        drho: [0.0; L],
        mu: [0.0; L],
        dv2: [0.0; L],
        gv: [[0.0; L]; 9],
    };
    for group in scratch.kept.chunks(L) {
        let live = group.len();
        let idx: [usize; L] = std::array::from_fn(|l| group[l.min(live - 1)] as usize);
        chunk::<D, K, CORR>(i, &idx, live, pk, binv, prm, &mut isum, &mut js);
        for (l, &jl) in idx.iter().enumerate().take(live) {
            let t = sums.at(jl);
            for a in 0..D {
                t.a[a] -= js.a[a][l];
            }
            t.de -= js.de[l];
            t.drho += js.drho[l];
            t.mu_max = t.mu_max.max(js.mu[l]);
            t.vrel2_max = t.vrel2_max.max(js.dv2[l]);
            for a in 0..D {
                for b in 0..D {
                    t.grad_v[(a, b)] -= js.gv[a * D + b][l];
                }
            }
        }
    }
    let mut s = PairSums::<D>::zero();
    for l in 0..L {
        for a in 0..D {
            s.a[a] += isum.a[a][l];
        }
        s.de += isum.de[l];
        s.drho += isum.drho[l];
        s.mu_max = s.mu_max.max(isum.mu[l]);
        s.vrel2_max = s.vrel2_max.max(isum.dv2[l]);
        for a in 0..D {
            for b in 0..D {
                s.grad_v[(a, b)] += isum.gv[a * D + b][l];
            }
        }
    }
    sums.at(i).merge(&s);
}

/// [`visit`] compiled for AVX-512.
///
/// # Safety
/// The processor must support AVX-512F ([`Isa::detect`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx512vl")]
#[allow(clippy::too_many_arguments)]
unsafe fn visit_avx512<const D: usize, K: KernelShape, const CORR: bool>(
    i: usize,
    upper: &[u32],
    sums: &mut StripSums<'_, PairSums<D>>,
    scratch: &mut PairScratch,
    pk: &[Packed<D>],
    xh: &[[f64; 4]],
    binv: &[Matrix<D>],
    prm: &PairParams,
) {
    visit::<D, K, CORR>(i, upper, sums, scratch, pk, xh, binv, prm)
}

/// [`visit`] compiled for AVX2.
///
/// # Safety
/// The processor must support AVX2 ([`Isa::detect`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
unsafe fn visit_avx2<const D: usize, K: KernelShape, const CORR: bool>(
    i: usize,
    upper: &[u32],
    sums: &mut StripSums<'_, PairSums<D>>,
    scratch: &mut PairScratch,
    pk: &[Packed<D>],
    xh: &[[f64; 4]],
    binv: &[Matrix<D>],
    prm: &PairParams,
) {
    visit::<D, K, CORR>(i, upper, sums, scratch, pk, xh, binv, prm)
}

/// `visit` in the variant `isa` (detected by the caller), for the corrected gradient when
/// `binv` is not empty.
#[allow(clippy::too_many_arguments)]
pub fn visit_with<const D: usize, K: KernelShape>(
    isa: Isa,
    i: usize,
    upper: &[u32],
    sums: &mut StripSums<'_, PairSums<D>>,
    scratch: &mut PairScratch,
    pk: &[Packed<D>],
    xh: &[[f64; 4]],
    binv: &[Matrix<D>],
    prm: &PairParams,
) {
    let corr = !binv.is_empty();
    match (isa, corr) {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `Isa::detect` found AVX-512F on this processor.
        (Isa::Avx512, false) => unsafe {
            visit_avx512::<D, K, false>(i, upper, sums, scratch, pk, xh, binv, prm)
        },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        (Isa::Avx512, true) => unsafe {
            visit_avx512::<D, K, true>(i, upper, sums, scratch, pk, xh, binv, prm)
        },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `Isa::detect` found AVX2 on this processor.
        (Isa::Avx2, false) => unsafe {
            visit_avx2::<D, K, false>(i, upper, sums, scratch, pk, xh, binv, prm)
        },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        (Isa::Avx2, true) => unsafe {
            visit_avx2::<D, K, true>(i, upper, sums, scratch, pk, xh, binv, prm)
        },
        (_, false) => visit::<D, K, false>(i, upper, sums, scratch, pk, xh, binv, prm),
        (_, true) => visit::<D, K, true>(i, upper, sums, scratch, pk, xh, binv, prm),
    }
}

#[cfg(test)]
#[path = "solid_pairs_tests.rs"]
mod tests;
