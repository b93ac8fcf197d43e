//! Exact and similarity solutions used as validation references.
//!
//! Each submodule implements one closed-form or semi-analytic solution of the compressible Euler
//! equations (or of the shock jump conditions) that the SPH runs are compared against:
//!
//! | module | solution | source |
//! | --- | --- | --- |
//! | [`riemann`] | exact Riemann problem, ideal gas | Toro 2009, *Riemann Solvers and Numerical Methods for Fluid Dynamics*, ch. 4 |
//! | [`noh`] | Noh implosion, planar/cylindrical/spherical | Noh 1987, J. Comput. Phys. 72, 78–120 |
//! | [`sedov`] | Sedov–Taylor point blast | Sedov 1959; Kamm & Timmes 2007, LA-UR-07-2849 |
//! | [`hugoniot`] | Rankine–Hugoniot with a linear `Us = c0 + s up` | Rankine–Hugoniot jump conditions |
//!
//! Reference numbers for the tests: Toro (2009) for Sod, lanl/ExactPack (`noh1.py`,
//! `sedov/__init__.py`) for Noh and Sedov, Steinberg (1996) Hugoniots for the flyer plates.
//! All quantities are SI `f64`. No function panics on bad input: the fallible ones return
//! [`ExactError`].

pub mod hugoniot;
pub mod noh;
pub mod riemann;
pub mod sedov;

pub use riemann::GasState;
pub use sedov::Geometry;

/// Why an exact solution could not be produced.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExactError {
    /// An input is out of its physical range (non-positive density or pressure, `γ ≤ 1`, NaN, …).
    #[error("bad input: {what} = {value} ({why})")]
    BadInput {
        /// Name of the offending input.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The condition it violates.
        why: &'static str,
    },
    /// The Riemann data generate vacuum (Toro 2009 eq. 4.40): the velocity jump
    /// `u_R − u_L` reaches the critical `2(c_L + c_R)/(γ − 1)`.
    #[error(
        "vacuum generated: u_R - u_L = {du} >= critical 2(c_L + c_R)/(gamma - 1) = {critical}"
    )]
    VacuumGenerated {
        /// Velocity jump `u_R − u_L` (m/s).
        du: f64,
        /// Critical jump `2(c_L + c_R)/(γ − 1)` (m/s).
        critical: f64,
    },
    /// An iterative solve did not reach its tolerance.
    #[error("{solver} did not converge in {iterations} iterations (last residual {residual})")]
    NoConvergence {
        /// Which iteration failed.
        solver: &'static str,
        /// Iterations spent.
        iterations: usize,
        /// Last relative change or residual.
        residual: f64,
    },
    /// The parameters select a branch of the solution that is not implemented.
    #[error("unsupported case: {0}")]
    Unsupported(&'static str),
}

/// `Ok` if `value` is finite and strictly positive, otherwise [`ExactError::BadInput`].
pub(crate) fn require_positive(what: &'static str, value: f64) -> Result<(), ExactError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ExactError::BadInput {
            what,
            value,
            why: "must be finite and > 0",
        })
    }
}

/// `Ok` if `value` is finite, otherwise [`ExactError::BadInput`].
pub(crate) fn require_finite(what: &'static str, value: f64) -> Result<(), ExactError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ExactError::BadInput {
            what,
            value,
            why: "must be finite",
        })
    }
}

/// `Ok` if the ratio of specific heats is finite and `γ > 1`, otherwise [`ExactError::BadInput`].
pub(crate) fn require_gamma(gamma: f64) -> Result<(), ExactError> {
    if gamma.is_finite() && gamma > 1.0 {
        Ok(())
    } else {
        Err(ExactError::BadInput {
            what: "gamma",
            value: gamma,
            why: "ratio of specific heats must be finite and > 1",
        })
    }
}

/// Adaptive Gauss–Kronrod 7–15 quadrature of `f` on `[0, 1]` to absolute tolerance `tol`
/// (QUADPACK QK15 nodes and weights, bisection of the worst interval).
pub(crate) fn gauss_kronrod(f: &dyn Fn(f64) -> f64, tol: f64) -> Result<f64, ExactError> {
    const XK: [f64; 8] = [
        0.991_455_371_120_812_6,
        0.949_107_912_342_758_5,
        0.864_864_423_359_769_1,
        0.741_531_185_599_394_4,
        0.586_087_235_467_691_1,
        0.405_845_151_377_397_2,
        0.207_784_955_007_898_5,
        0.0,
    ];
    const WK: [f64; 8] = [
        0.022_935_322_010_529_22,
        0.063_092_092_629_978_55,
        0.104_790_010_322_250_2,
        0.140_653_259_715_525_9,
        0.169_004_726_639_267_9,
        0.190_350_578_064_785_4,
        0.204_432_940_075_298_9,
        0.209_482_141_084_727_8,
    ];
    const WG: [f64; 4] = [
        0.129_484_966_168_869_7,
        0.279_705_391_489_276_7,
        0.381_830_050_505_118_9,
        0.417_959_183_673_469_4,
    ];
    let rule = |a: f64, b: f64| {
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        let fc = f(mid);
        let (mut k, mut g) = (WK[7] * fc, WG[3] * fc);
        for i in 0..7 {
            let pair = f(mid - half * XK[i]) + f(mid + half * XK[i]);
            k += WK[i] * pair;
            if i % 2 == 1 {
                g += WG[i / 2] * pair;
            }
        }
        (k * half, ((k - g) * half).abs())
    };
    let mut intervals = vec![(0.0, 1.0, rule(0.0, 1.0))];
    for _ in 0..2000 {
        let total_err: f64 = intervals.iter().map(|iv| iv.2 .1).sum();
        if !total_err.is_finite() {
            break;
        }
        if total_err <= tol {
            return Ok(intervals.iter().map(|iv| iv.2 .0).sum());
        }
        let worst = (0..intervals.len())
            .max_by(|&i, &j| intervals[i].2 .1.total_cmp(&intervals[j].2 .1))
            .unwrap_or(0);
        let (a, b, _) = intervals.swap_remove(worst);
        let m = 0.5 * (a + b);
        intervals.push((a, m, rule(a, m)));
        intervals.push((m, b, rule(m, b)));
    }
    Err(ExactError::NoConvergence {
        solver: "adaptive Gauss-Kronrod quadrature",
        iterations: 2000,
        residual: intervals.iter().map(|iv| iv.2 .1).sum(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn quadrature_is_exact_for_smooth_functions() {
        let poly = gauss_kronrod(&|x| 7.0 * x.powi(6) + 1.0, 1e-14).unwrap();
        assert_relative_eq!(poly, 2.0, max_relative = 1e-14);
        let exp = gauss_kronrod(&|x: f64| x.exp(), 1e-14).unwrap();
        assert_relative_eq!(exp, std::f64::consts::E - 1.0, max_relative = 1e-14);
    }
}
