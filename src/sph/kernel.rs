//! Smoothing kernels W(r, h) with compact support 2h.
//!
//! Convention (MAGI, Libersky et al.; Monaghan & Lattanzio 1985): `h` is the smoothing length and
//! every kernel here vanishes at and beyond `r = 2h`, i.e. q = r/h ∈ [0, 2]. A kernel is normalised
//! so that ∫ W dV = 1 in its dimension D ∈ {1, 2, 3}: W(r, h) = σ_D / h^D · f(q).
//!
//! - Cubic B-spline (Monaghan & Lattanzio 1985, the paper's kernel):
//!   f = 1 − 3/2 q² + 3/4 q³ on [0, 1], ¼ (2 − q)³ on [1, 2]; σ = 2/3, 10/(7π), 1/π.
//! - Wendland C2 (Wendland 1995; Dehnen & Aly 2012), rescaled to support 2h:
//!   D = 1: f = (1 − q/2)³ (1.5 q + 1), σ = 5/8;
//!   D = 2, 3: f = (1 − q/2)⁴ (2 q + 1), σ = 7/(4π), 21/(16π).
//! - Wendland C4 and C6 (Wendland 1995; Dehnen & Aly 2012, MNRAS 425, 1068, Table 1), with
//!   u = q/2 the variable of their support H = 2h and σ = σ_H/2^D:
//!   C4, D = 1: (1 − u)⁵ (1 + 5u + 8u²), σ = 3/4; D = 2, 3: (1 − u)⁶ (1 + 6u + 35/3 u²),
//!   σ = 9/(4π), 495/(256π);
//!   C6, D = 1: (1 − u)⁷ (1 + 7u + 19u² + 21u³), σ = 55/64; D = 2, 3:
//!   (1 − u)⁸ (1 + 8u + 25u² + 32u³), σ = 39/(14π), 1365/(512π).
//! - Quintic B-spline (Morris, Fox & Zhu 1997, J. Comput. Phys. 136, 214), support 3h_M
//!   rescaled to 2h (s = 3q/2): f = (3 − s)⁵ − 6 (2 − s)⁵ + 15 (1 − s)⁵ (each term where
//!   positive), σ = 1.5^D × (1/120, 7/(478π), 1/(120π)).
//!
//! Neighbour numbers: all supports are 2h, so a particle on a lattice of spacing Δx sees
//! N = 4 h/Δx neighbours in 1D, π (2h/Δx)² in 2D and (4π/3)(2h/Δx)³ in 3D, whatever the
//! kernel; what differs is the width of the kernel inside the support. The higher-order
//! kernels are narrower for the same h: the h/Δx with the standard deviation of the cubic
//! spline at h = 1.3 Δx (√(∫ r² W dV / D), by quadrature) is 1.38 for Wendland C2, 1.57 for
//! C4, 1.74 for C6 and 1.56 for the quintic in 3D (1.22, 1.45, 1.66 and 1.59 in 1D), i.e.
//! N ≈ 74 (cubic), 88 (C2), 130 (C4), 178 (C6) and 128 (quintic) neighbours in 3D. Dehnen &
//! Aly (2012) find the Wendland kernels free of the pairing instability at any N, the
//! B-splines not, and use them at larger N than that for lower noise.
//!
//! Kernels are zero-sized types implementing [`KernelShape`] so that the pair loops are
//! monomorphised per kernel (no dispatch per pair); [`Kernel`] is the deck's choice.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The deck's kernel choice (`sph.kernel`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Kernel {
    /// Cubic B-spline, support 2h (the MAGI paper's kernel). Default.
    #[default]
    CubicSpline,
    /// Wendland C2, support 2h: no pairing instability at large neighbour numbers.
    WendlandC2,
    /// Wendland C4, support 2h.
    WendlandC4,
    /// Wendland C6, support 2h.
    WendlandC6,
    /// Quintic B-spline (Morris et al. 1997) rescaled to support 2h.
    QuinticSpline,
}

/// The radial shape of a kernel: `f(q)` and `df/dq` with q = r/h, support q < 2, and the
/// normalisation σ_D.
pub trait KernelShape: Copy + Send + Sync + 'static {
    /// Normalisation σ_D such that ∫ σ_D / h^D f(r/h) dV = 1.
    fn sigma(dim: usize) -> f64;
    /// f(q) for q in [0, 2); zero beyond.
    fn f(q: f64, dim: usize) -> f64;
    /// df/dq for q in [0, 2); zero beyond.
    fn df(q: f64, dim: usize) -> f64;

    /// W(r, h) in 1/m^D.
    #[inline(always)]
    fn w(r: f64, h: f64, dim: usize) -> f64 {
        Self::sigma(dim) / h.powi(dim as i32) * Self::f(r / h, dim)
    }
    /// dW/dr(r, h) in 1/m^(D+1).
    #[inline(always)]
    fn dw_dr(r: f64, h: f64, dim: usize) -> f64 {
        Self::dw_dr_scale(h, dim) * Self::df(r / h, dim)
    }
    /// σ_D / h^(D+1), the factor of dW/dr that depends on h alone: a pair loop over neighbours
    /// of equal h computes it once and forms dW/dr as `dw_dr_scale(h) * df(r / h)`, the same
    /// operations as [`dw_dr`](Self::dw_dr), so bit for bit the same value.
    #[inline(always)]
    fn dw_dr_scale(h: f64, dim: usize) -> f64 {
        Self::sigma(dim) / h.powi(dim as i32 + 1)
    }
}

/// Cubic B-spline, support 2h.
#[derive(Clone, Copy, Debug)]
pub struct CubicSpline;

impl KernelShape for CubicSpline {
    #[inline(always)]
    fn sigma(dim: usize) -> f64 {
        match dim {
            1 => 2.0 / 3.0,
            2 => 10.0 / (7.0 * PI),
            _ => 1.0 / PI,
        }
    }
    #[inline(always)]
    fn f(q: f64, _dim: usize) -> f64 {
        if q < 1.0 {
            1.0 - 1.5 * q * q + 0.75 * q * q * q
        } else if q < 2.0 {
            let t = 2.0 - q;
            0.25 * t * t * t
        } else {
            0.0
        }
    }
    #[inline(always)]
    fn df(q: f64, _dim: usize) -> f64 {
        if q < 1.0 {
            -3.0 * q + 2.25 * q * q
        } else if q < 2.0 {
            let t = 2.0 - q;
            -0.75 * t * t
        } else {
            0.0
        }
    }
}

/// Wendland C2, support 2h.
#[derive(Clone, Copy, Debug)]
pub struct WendlandC2;

impl KernelShape for WendlandC2 {
    #[inline(always)]
    fn sigma(dim: usize) -> f64 {
        match dim {
            1 => 5.0 / 8.0,
            2 => 7.0 / (4.0 * PI),
            _ => 21.0 / (16.0 * PI),
        }
    }
    #[inline(always)]
    fn f(q: f64, dim: usize) -> f64 {
        if q >= 2.0 {
            return 0.0;
        }
        let t = 1.0 - 0.5 * q;
        if dim == 1 {
            t * t * t * (1.5 * q + 1.0)
        } else {
            let t2 = t * t;
            t2 * t2 * (2.0 * q + 1.0)
        }
    }
    #[inline(always)]
    fn df(q: f64, dim: usize) -> f64 {
        if q >= 2.0 {
            return 0.0;
        }
        let t = 1.0 - 0.5 * q;
        if dim == 1 {
            // d/dq [t³ (1.5q + 1)] = −1.5 t² (1.5q + 1) + 1.5 t³ = −3 q t²
            -3.0 * q * t * t
        } else {
            // d/dq [t⁴ (2q + 1)] = −2 t³ (2q + 1) + 2 t⁴ = −5 q t³
            -5.0 * q * t * t * t
        }
    }
}

/// f = t^k P(q) with t = 1 − q/2 on [0, 2), and its derivative −(k/2) t^(k−1) P + t^k P′: the
/// Wendland functions in the variable q = r/h of support 2h.
#[inline(always)]
fn wendland(q: f64, k: i32, p: f64, dp: f64) -> (f64, f64) {
    let t = 1.0 - 0.5 * q;
    let tk1 = t.powi(k - 1);
    (tk1 * t * p, tk1 * (t * dp - 0.5 * k as f64 * p))
}

/// Wendland C4, support 2h.
#[derive(Clone, Copy, Debug)]
pub struct WendlandC4;

impl WendlandC4 {
    #[inline(always)]
    fn parts(q: f64, dim: usize) -> (f64, f64) {
        if dim == 1 {
            // (1 − u)⁵ (1 + 5u + 8u²), u = q/2
            wendland(q, 5, 1.0 + q * (2.5 + 2.0 * q), 2.5 + 4.0 * q)
        } else {
            // (1 − u)⁶ (1 + 6u + 35/3 u²)
            wendland(
                q,
                6,
                1.0 + q * (3.0 + 35.0 / 12.0 * q),
                3.0 + 35.0 / 6.0 * q,
            )
        }
    }
}

impl KernelShape for WendlandC4 {
    #[inline(always)]
    fn sigma(dim: usize) -> f64 {
        match dim {
            1 => 3.0 / 4.0,
            2 => 9.0 / (4.0 * PI),
            _ => 495.0 / (256.0 * PI),
        }
    }
    #[inline(always)]
    fn f(q: f64, dim: usize) -> f64 {
        if q >= 2.0 {
            return 0.0;
        }
        Self::parts(q, dim).0
    }
    #[inline(always)]
    fn df(q: f64, dim: usize) -> f64 {
        if q >= 2.0 {
            return 0.0;
        }
        Self::parts(q, dim).1
    }
}

/// Wendland C6, support 2h.
#[derive(Clone, Copy, Debug)]
pub struct WendlandC6;

impl WendlandC6 {
    #[inline(always)]
    fn parts(q: f64, dim: usize) -> (f64, f64) {
        if dim == 1 {
            // (1 − u)⁷ (1 + 7u + 19u² + 21u³), u = q/2
            wendland(
                q,
                7,
                1.0 + q * (3.5 + q * (4.75 + 2.625 * q)),
                3.5 + q * (9.5 + 7.875 * q),
            )
        } else {
            // (1 − u)⁸ (1 + 8u + 25u² + 32u³)
            wendland(
                q,
                8,
                1.0 + q * (4.0 + q * (6.25 + 4.0 * q)),
                4.0 + q * (12.5 + 12.0 * q),
            )
        }
    }
}

impl KernelShape for WendlandC6 {
    #[inline(always)]
    fn sigma(dim: usize) -> f64 {
        match dim {
            1 => 55.0 / 64.0,
            2 => 39.0 / (14.0 * PI),
            _ => 1365.0 / (512.0 * PI),
        }
    }
    #[inline(always)]
    fn f(q: f64, dim: usize) -> f64 {
        if q >= 2.0 {
            return 0.0;
        }
        Self::parts(q, dim).0
    }
    #[inline(always)]
    fn df(q: f64, dim: usize) -> f64 {
        if q >= 2.0 {
            return 0.0;
        }
        Self::parts(q, dim).1
    }
}

/// Quintic B-spline (Morris, Fox & Zhu 1997), rescaled from support 3h to 2h.
#[derive(Clone, Copy, Debug)]
pub struct QuinticSpline;

impl KernelShape for QuinticSpline {
    #[inline(always)]
    fn sigma(dim: usize) -> f64 {
        // Morris et al.'s σ (support 3h) times 1.5^D for the rescaled variable s = 1.5 q.
        match dim {
            1 => 1.5 / 120.0,
            2 => 2.25 * 7.0 / (478.0 * PI),
            _ => 3.375 / (120.0 * PI),
        }
    }
    #[inline(always)]
    fn f(q: f64, _dim: usize) -> f64 {
        let s = 1.5 * q;
        let p5 = |a: f64| {
            let t = (a - s).max(0.0);
            let t2 = t * t;
            t2 * t2 * t
        };
        if s >= 3.0 {
            0.0
        } else {
            p5(3.0) - 6.0 * p5(2.0) + 15.0 * p5(1.0)
        }
    }
    #[inline(always)]
    fn df(q: f64, _dim: usize) -> f64 {
        let s = 1.5 * q;
        let p4 = |a: f64| {
            let t = (a - s).max(0.0);
            let t2 = t * t;
            t2 * t2
        };
        if s >= 3.0 {
            0.0
        } else {
            -7.5 * (p4(3.0) - 6.0 * p4(2.0) + 15.0 * p4(1.0))
        }
    }
}

/// Ratio of the kernel support radius to h: every kernel here vanishes at r = 2h.
pub const SUPPORT: f64 = 2.0;

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ W dV by the midpoint rule on the radial integral with the D-sphere's surface measure.
    fn integral<K: KernelShape>(dim: usize) -> f64 {
        let h = 0.37;
        let n = 200_000;
        let dr = 2.0 * h / n as f64;
        let surface = |r: f64| match dim {
            1 => 2.0,
            2 => 2.0 * PI * r,
            _ => 4.0 * PI * r * r,
        };
        (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                K::w(r, h, dim) * surface(r) * dr
            })
            .sum()
    }

    #[test]
    fn higher_order_kernels_are_normalised_smooth_and_vanish_at_2h() {
        fn check<K: KernelShape>(name: &str) {
            for dim in 1..=3 {
                let i = integral::<K>(dim);
                println!("{name} dim {dim}: ∫W = {i:.9}");
                assert!((i - 1.0).abs() < 1e-6, "{name} dim {dim}: {i}");
                assert_eq!(K::w(2.0, 1.0, dim), 0.0);
                assert!(K::dw_dr(2.0, 1.0, dim).abs() < 1e-15);
                assert!(
                    K::dw_dr(1e-9, 1.0, dim).abs() < 1e-6,
                    "{name}: flat at the centre"
                );
                for &q in &[0.1, 0.5, 0.66, 0.67, 0.99, 1.01, 1.33, 1.34, 1.5, 1.9] {
                    let (h, d) = (0.5, 1e-7);
                    let r = q * h;
                    let fd = (K::w(r + d, h, dim) - K::w(r - d, h, dim)) / (2.0 * d);
                    let an = K::dw_dr(r, h, dim);
                    assert!(
                        (fd - an).abs() < 1e-5 * fd.abs().max(1.0),
                        "{name} q {q}: {fd} vs {an}"
                    );
                    assert!(an <= 0.0, "{name} decreasing");
                }
            }
        }
        check::<WendlandC4>("wendland_c4");
        check::<WendlandC6>("wendland_c6");
        check::<QuinticSpline>("quintic_spline");
    }

    #[test]
    fn kernels_are_normalised_and_vanish_at_2h() {
        for dim in 1..=3 {
            let c = integral::<CubicSpline>(dim);
            let w = integral::<WendlandC2>(dim);
            println!("dim {dim}: ∫W cubic = {c:.9}, wendland = {w:.9}");
            assert!((c - 1.0).abs() < 1e-6, "cubic spline dim {dim}: {c}");
            assert!((w - 1.0).abs() < 1e-6, "wendland dim {dim}: {w}");
            assert_eq!(CubicSpline::w(2.0, 1.0, dim), 0.0);
            assert_eq!(WendlandC2::w(2.0, 1.0, dim), 0.0);
            assert_eq!(CubicSpline::dw_dr(2.0, 1.0, dim), 0.0);
            assert_eq!(WendlandC2::dw_dr(2.0, 1.0, dim), 0.0);
        }
    }

    #[test]
    fn derivative_matches_finite_difference() {
        for dim in 1..=3 {
            for &q in &[0.1, 0.5, 0.99, 1.01, 1.5, 1.9] {
                let h = 0.5;
                let r = q * h;
                let d = 1e-7;
                let fd_c =
                    (CubicSpline::w(r + d, h, dim) - CubicSpline::w(r - d, h, dim)) / (2.0 * d);
                let fd_w =
                    (WendlandC2::w(r + d, h, dim) - WendlandC2::w(r - d, h, dim)) / (2.0 * d);
                assert!((fd_c - CubicSpline::dw_dr(r, h, dim)).abs() < 1e-5 * fd_c.abs().max(1.0));
                assert!((fd_w - WendlandC2::dw_dr(r, h, dim)).abs() < 1e-5 * fd_w.abs().max(1.0));
            }
        }
    }
}
