//! The Noh implosion problem (Noh 1987, "Errors for calculations of strong shocks using an
//! artificial viscosity and an artificial heat flux", J. Comput. Phys. 72, 78–120).
//!
//! A cold (`e0 = p0 = 0`) ideal gas of density `ρ0` flows with uniform velocity `u0 < 0` toward a
//! reflecting wall (planar, `x = 0`), axis (cylindrical) or centre (spherical). A shock leaves the
//! origin at constant speed `D = |u0|(γ − 1)/2`; behind it the gas is at rest with
//! `ρ2 = ρ0((γ+1)/(γ−1))^k`, `e2 = u0²/2`, `p2 = (γ − 1)ρ2 e2`; ahead of it the converging flow has
//! `ρ = ρ0(1 + |u0| t/r)^(k−1)`, `u = u0`, `p = 0`, with `k = 1, 2, 3` for planar, cylindrical,
//! spherical. These are the formulas of lanl/ExactPack `exactpack/solvers/noh/noh1.py`.

use super::sedov::Geometry;
use super::{require_finite, require_gamma, require_positive, ExactError, GasState};

/// Noh state at `(x, t)` for geometry exponent `k` (1, 2, 3); no input checks.
fn noh_state(x: f64, t: f64, gamma: f64, rho0: f64, u0: f64, k: i32) -> GasState {
    let speed = u0.abs();
    if x < noh_shock_position(t, gamma, u0) {
        let rho = rho0 * ((gamma + 1.0) / (gamma - 1.0)).powi(k);
        GasState {
            rho,
            u: 0.0,
            p: (gamma - 1.0) * rho * 0.5 * u0 * u0,
        }
    } else {
        let compression = if t > 0.0 { 1.0 + speed * t / x } else { 1.0 };
        GasState {
            rho: rho0 * compression.powi(k - 1),
            u: u0,
            p: 0.0,
        }
    }
}

/// Planar Noh solution at position `x ≥ 0` (m) and time `t ≥ 0` (s) for inflow `u0 < 0` (m/s)
/// onto a reflecting wall at `x = 0` (Noh 1987 §5): the shocked state at rest behind
/// [`noh_shock_position`], the inflow `(ρ0, u0, 0)` ahead of it.
///
/// This closed form does not validate its inputs (γ ≤ 1 gives non-finite values); use [`noh`]
/// for a checked evaluation in any geometry.
pub fn noh_planar(x: f64, t: f64, gamma: f64, rho0: f64, u0: f64) -> GasState {
    noh_state(x, t, gamma, rho0, u0, 1)
}

/// Shock position `|u0| t (γ − 1)/2` (m) of the Noh problem, the same in every geometry
/// (Noh 1987; lanl/ExactPack `noh1.py`).
pub fn noh_shock_position(t: f64, gamma: f64, u0: f64) -> f64 {
    u0.abs() * t * (gamma - 1.0) / 2.0
}

/// Planar post-shock density `ρ0 (γ + 1)/(γ − 1)` (kg/m³): the strong-shock limit of the
/// Rankine–Hugoniot compression, reached exactly because the inflow is cold.
pub fn noh_post_shock_density(gamma: f64, rho0: f64) -> f64 {
    rho0 * (gamma + 1.0) / (gamma - 1.0)
}

/// Checked Noh solution in planar, cylindrical or spherical geometry at radius `x ≥ 0` (m) and
/// time `t ≥ 0` (s); `u` of the result is the radial velocity.
///
/// Errors with [`ExactError::BadInput`] unless `γ > 1`, `ρ0 > 0`, `u0 ≤ 0` and `x`, `t ≥ 0`
/// (all finite).
pub fn noh(
    x: f64,
    t: f64,
    gamma: f64,
    rho0: f64,
    u0: f64,
    geometry: Geometry,
) -> Result<GasState, ExactError> {
    require_gamma(gamma)?;
    require_positive("rho0", rho0)?;
    require_finite("u0", u0)?;
    require_finite("x", x)?;
    require_finite("t", t)?;
    let non_negative = |what, value: f64| {
        if value < 0.0 {
            Err(ExactError::BadInput {
                what,
                value,
                why: "must be >= 0",
            })
        } else {
            Ok(())
        }
    };
    non_negative("x", x)?;
    non_negative("t", t)?;
    if u0 > 0.0 {
        return Err(ExactError::BadInput {
            what: "u0",
            value: u0,
            why: "Noh inflow must point toward the origin (u0 <= 0)",
        });
    }
    let k = geometry.dimension() as i32;
    Ok(noh_state(x, t, gamma, rho0, u0, k))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const GAMMA: f64 = 5.0 / 3.0;

    /// γ = 5/3: D = 1/3, ρ2 = 4, 16, 64 and p2 = 4/3, 16/3, 64/3 (lanl/ExactPack `noh1.py`).
    #[test]
    fn planar_gamma_5_3_jumps() {
        let (rho0, u0, t) = (1.0, -1.0, 0.6);
        let d = noh_shock_position(t, GAMMA, u0) / t;
        println!("Noh planar gamma=5/3: D = {d:.7} (ref 0.333333)");
        assert_relative_eq!(d, 1.0 / 3.0, max_relative = 1e-14);
        assert_relative_eq!(
            noh_post_shock_density(GAMMA, rho0),
            4.0,
            max_relative = 1e-14
        );
        let behind = noh_planar(0.1, t, GAMMA, rho0, u0);
        println!("Noh planar behind shock: {behind:?} (ref rho 4, u 0, p 4/3)");
        assert_relative_eq!(behind.rho, 4.0, max_relative = 1e-14);
        assert_eq!(behind.u, 0.0);
        assert_relative_eq!(behind.p, 4.0 / 3.0, max_relative = 1e-14);
        let ahead = noh_planar(0.3, t, GAMMA, rho0, u0);
        assert_eq!(
            ahead,
            GasState {
                rho: 1.0,
                u: -1.0,
                p: 0.0
            }
        );
    }

    /// Shocked density and pressure in each geometry for γ = 5/3 (lanl/ExactPack `noh1.py`).
    #[test]
    fn all_geometries_gamma_5_3() {
        let geometries = [Geometry::Planar, Geometry::Cylindrical, Geometry::Spherical];
        let rho2 = [4.0, 16.0, 64.0];
        let p2 = [1.333333, 5.333333, 21.333333];
        for ((g, r), p) in geometries.into_iter().zip(rho2).zip(p2) {
            let s = noh(0.05, 0.6, GAMMA, 1.0, -1.0, g).unwrap();
            println!("Noh {g:?}: rho2 = {} p2 = {} (ref {r}, {p})", s.rho, s.p);
            assert_relative_eq!(s.rho, r, max_relative = 1e-14);
            assert!((s.p - p).abs() < 1e-6);
            // Pre-shock convergence: rho0 (1 + |u0| t / r)^(k-1) at r = 0.4, t = 0.6.
            let ahead = noh(0.4, 0.6, GAMMA, 1.0, -1.0, g).unwrap();
            let want = (1.0_f64 + 0.6 / 0.4).powi(g.dimension() as i32 - 1);
            assert_relative_eq!(ahead.rho, want, max_relative = 1e-14);
            assert_eq!(ahead.u, -1.0);
        }
    }

    /// Mass conservation in the planar case: the wall region [0, L] gains |u0| ρ0 t.
    #[test]
    fn planar_mass_balance() {
        let (rho0, u0, t, len) = (1.5, -2.0, 0.7, 2.0);
        let xs = noh_shock_position(t, GAMMA, u0);
        let mass = noh_post_shock_density(GAMMA, rho0) * xs + rho0 * (len - xs);
        assert_relative_eq!(mass, rho0 * len + rho0 * u0.abs() * t, max_relative = 1e-14);
        // At t = 0 there is no shocked region and the inflow is uniform.
        assert_eq!(noh_planar(0.0, 0.0, GAMMA, rho0, u0).rho, rho0);
        assert_eq!(
            noh(0.0, 0.0, GAMMA, rho0, u0, Geometry::Spherical)
                .unwrap()
                .rho,
            rho0
        );
    }

    #[test]
    fn bad_input_is_an_error() {
        let g = Geometry::Planar;
        assert!(noh(0.1, 1.0, 1.0, 1.0, -1.0, g).is_err());
        assert!(noh(0.1, 1.0, GAMMA, 0.0, -1.0, g).is_err());
        assert!(noh(0.1, 1.0, GAMMA, 1.0, 1.0, g).is_err());
        assert!(noh(-0.1, 1.0, GAMMA, 1.0, -1.0, g).is_err());
        assert!(noh(0.1, -1.0, GAMMA, 1.0, -1.0, g).is_err());
        assert!(noh(f64::NAN, 1.0, GAMMA, 1.0, -1.0, g).is_err());
    }
}
