//! Rankine–Hugoniot shock states for a material with a linear shock-velocity/particle-velocity
//! Hugoniot `Us = c0 + s up` (the reference curve of the Mie–Grüneisen EOS).
//!
//! For a shock into material at rest with density `ρ0` and zero pressure the jump conditions
//! (conservation of mass, momentum and energy across the shock) give
//! `ρ = ρ0 Us/(Us − up)`, `p = ρ0 Us up`, `e − e0 = up²/2`; eliminating `up` with
//! `η = 1 − ρ0/ρ` gives `p_H(ρ) = ρ0 c0² η/(1 − s η)²`.
//! Flyer-plate problems use these with continuity of pressure and particle velocity at the
//! contact (impedance matching; Meyers 1994, ch. 4). Reference numbers: symmetric impacts at 1
//! and 6.7 km/s computed with the Hugoniots of `data/materials.toml` (Steinberg 1996 via Uintah;
//! Meyers 1994 via Jake-Diamond-9/shock_calculations).

use super::{require_finite, require_positive, ExactError};

/// Linear `Us = c0 + s up` Hugoniot of one material at rest.
#[derive(Clone, Copy, Debug)]
pub struct LinearHugoniot {
    /// Reference (unshocked) density ρ0 (kg/m³).
    pub rho0: f64,
    /// Intercept c0 of the Us–up line, ≈ bulk sound speed (m/s).
    pub c0: f64,
    /// Slope s of the Us–up line (dimensionless).
    pub s: f64,
}

/// State behind a steady shock running into material at rest, in that material's rest frame.
#[derive(Clone, Copy, Debug)]
pub struct ShockState {
    /// Particle-velocity jump up across the shock (m/s).
    pub up: f64,
    /// Shock velocity Us = c0 + s up (m/s).
    pub us: f64,
    /// Shock pressure p = ρ0 Us up (Pa).
    pub p: f64,
    /// Shocked density ρ = ρ0 Us/(Us − up) (kg/m³).
    pub rho: f64,
    /// Specific internal energy jump e − e0 = up²/2 (J/kg).
    pub e: f64,
}

impl LinearHugoniot {
    /// `Ok` if `ρ0`, `c0` are finite and positive and `s` is finite and non-negative.
    pub fn validate(&self) -> Result<(), ExactError> {
        require_positive("rho0", self.rho0)?;
        require_positive("c0", self.c0)?;
        require_finite("s", self.s)?;
        if self.s < 0.0 {
            return Err(ExactError::BadInput {
                what: "s",
                value: self.s,
                why: "Us-up slope must be >= 0",
            });
        }
        Ok(())
    }

    /// Rankine–Hugoniot state for particle-velocity jump `up` (m/s, `up ≥ 0` for compression).
    pub fn state_at_up(&self, up: f64) -> ShockState {
        let us = self.c0 + self.s * up;
        ShockState {
            up,
            us,
            p: self.rho0 * us * up,
            rho: self.rho0 * us / (us - up),
            e: 0.5 * up * up,
        }
    }

    /// Hugoniot pressure `ρ0 c0² η/(1 − sη)²`, `η = 1 − ρ0/ρ`, at density `rho` (kg/m³) (Pa).
    ///
    /// Returns `+∞` at and beyond the limiting compression `η ≥ 1/s`, and the formula's
    /// (negative) value in tension (`ρ < ρ0`), where it is only the usual extrapolation.
    pub fn pressure_at_density(&self, rho: f64) -> f64 {
        let eta = 1.0 - self.rho0 / rho;
        let denom = 1.0 - self.s * eta;
        if denom <= 0.0 {
            return f64::INFINITY;
        }
        self.rho0 * self.c0 * self.c0 * eta / (denom * denom)
    }
}

/// Symmetric impact (same material, flyer speed V): up = V/2.
///
/// By symmetry the contact moves at `V/2`, so each plate is shocked by `up = V/2` in its own rest
/// frame; the returned state is that of either plate.
pub fn symmetric_impact(h: &LinearHugoniot, v: f64) -> ShockState {
    h.state_at_up(0.5 * v)
}

/// Impedance match of a flyer (material a, speed v) onto a stationary target (material b):
/// returns (state in flyer, state in target), solved by bisection/Newton on equal pressure and
/// continuous particle velocity.
///
/// With contact velocity `u` (lab frame), the target is shocked by `up_b = u` and the flyer by
/// `up_a = v − u`; `u ∈ [0, v]` solves `p_a(v − u) = p_b(u)`, an increasing function of `u`,
/// by Newton steps safeguarded with bisection. The flyer state is given in the flyer's rest frame
/// (its lab particle velocity is `v − up`); the target state's `up` is the contact velocity.
///
/// Errors: [`ExactError::BadInput`] for an invalid Hugoniot or `v` not finite and `≥ 0`;
/// [`ExactError::NoConvergence`] if the safeguarded iteration fails (not seen in practice).
pub fn impedance_match(
    flyer: &LinearHugoniot,
    target: &LinearHugoniot,
    v: f64,
) -> Result<(ShockState, ShockState), ExactError> {
    flyer.validate()?;
    target.validate()?;
    if !(v.is_finite() && v >= 0.0) {
        return Err(ExactError::BadInput {
            what: "v",
            value: v,
            why: "impact speed must be finite and >= 0",
        });
    }
    // Residual r(u) = p_b(u) − p_a(v − u) and its derivative; r(0) ≤ 0 ≤ r(v).
    let residual = |u: f64| {
        let w = v - u;
        let r = target.rho0 * (target.c0 + target.s * u) * u
            - flyer.rho0 * (flyer.c0 + flyer.s * w) * w;
        let dr = target.rho0 * (target.c0 + 2.0 * target.s * u)
            + flyer.rho0 * (flyer.c0 + 2.0 * flyer.s * w);
        (r, dr)
    };
    let (mut lo, mut hi) = (0.0, v);
    let mut u = 0.5 * v;
    let scale = flyer.rho0 * flyer.c0 * v.max(f64::MIN_POSITIVE);
    for _ in 0..200 {
        let (r, dr) = residual(u);
        if r.abs() <= 1e-14 * scale || hi - lo <= 1e-15 * v {
            return Ok((flyer.state_at_up(v - u), target.state_at_up(u)));
        }
        if r < 0.0 {
            lo = u;
        } else {
            hi = u;
        }
        let newton = u - r / dr;
        u = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
    }
    Err(ExactError::NoConvergence {
        solver: "impedance match",
        iterations: 200,
        residual: residual(u).0 / scale,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Al 2024-T4 (Steinberg 1996, via Uintah `SCG_Aluminum2024-T4.xml`).
    const AL2024: LinearHugoniot = LinearHugoniot {
        rho0: 2785.0,
        c0: 5328.0,
        s: 1.338,
    };
    /// Tantalum (LLNL/spheral `tests/functional/Strength/PlateImpact/PlateImpact-1d.py`).
    const TA: LinearHugoniot = LinearHugoniot {
        rho0: 16690.0,
        c0: 3410.0,
        s: 1.2,
    };

    fn check(name: &str, h: &LinearHugoniot, v: f64, us: f64, p: f64, tol: f64) {
        let s = symmetric_impact(h, v);
        println!(
            "{name} V={v}: up={} Us={:.2} (ref {us}) P={:.4e} (ref {p:.4e}) rho/rho0={:.4}",
            s.up,
            s.us,
            s.p,
            s.rho / h.rho0
        );
        assert_relative_eq!(s.up, 0.5 * v, max_relative = 1e-15);
        assert_relative_eq!(s.us, us, max_relative = tol);
        assert_relative_eq!(s.p, p, max_relative = tol);
    }

    /// Symmetric impacts at 1 and 6.7 km/s (Rankine–Hugoniot, computed independently), Al2024
    /// to 0.1 %.
    #[test]
    fn symmetric_al2024() {
        check("Al2024", &AL2024, 1000.0, 5997.0, 8.351e9, 1e-3);
        check("Al2024", &AL2024, 6700.0, 9810.3, 91.528e9, 1e-3);
        assert_relative_eq!(
            symmetric_impact(&AL2024, 1000.0).rho / 2785.0,
            1.0910,
            epsilon = 1e-4
        );
    }

    /// The independently computed Ta states (Us 4014.5 / 7437.4 m/s) imply c0 ≈ 3414 m/s, s ≈ 1.201
    /// (close to Kinslow's 3414, 1.2), not the spheral c0 = 3410 m/s used here: they differ
    /// by 0.11 % at 1 km/s, so the tolerance is 0.15 %.
    #[test]
    fn symmetric_tantalum() {
        check("Ta", &TA, 1000.0, 4014.5, 33.501e9, 1.5e-3);
        check("Ta", &TA, 6700.0, 7437.4, 415.833e9, 1.5e-3);
    }

    #[test]
    fn hugoniot_pressure_is_consistent() {
        for up in [10.0, 500.0, 3350.0, 8000.0] {
            let s = AL2024.state_at_up(up);
            assert_relative_eq!(AL2024.pressure_at_density(s.rho), s.p, max_relative = 1e-12);
            // Energy jump equals ½ p (1/ρ0 − 1/ρ) (Rankine–Hugoniot energy equation).
            assert_relative_eq!(
                s.e,
                0.5 * s.p * (1.0 / 2785.0 - 1.0 / s.rho),
                max_relative = 1e-12
            );
        }
        assert_eq!(AL2024.pressure_at_density(2785.0), 0.0);
        assert_eq!(
            AL2024.pressure_at_density(2785.0 / (1.0 - 1.0 / 1.338)),
            f64::INFINITY
        );
    }

    #[test]
    fn impedance_match_onto_itself_is_symmetric() {
        for h in [AL2024, TA] {
            for v in [1000.0, 6700.0] {
                let (flyer, target) = impedance_match(&h, &h, v).unwrap();
                let sym = symmetric_impact(&h, v);
                assert_relative_eq!(flyer.up, sym.up, max_relative = 1e-12);
                assert_relative_eq!(target.up, sym.up, max_relative = 1e-12);
                assert_relative_eq!(target.p, sym.p, max_relative = 1e-12);
            }
        }
    }

    /// Al onto Ta at 6.7 km/s: equal pressures, velocities add up, and the stiffer target takes
    /// the smaller particle velocity.
    #[test]
    fn impedance_match_al_onto_ta() {
        let (flyer, target) = impedance_match(&AL2024, &TA, 6700.0).unwrap();
        println!(
            "Al->Ta 6.7 km/s: u_contact = {:.3} m/s, P = {:.4e} Pa",
            target.up, target.p
        );
        assert_relative_eq!(flyer.p, target.p, max_relative = 1e-12);
        assert_relative_eq!(flyer.up + target.up, 6700.0, max_relative = 1e-14);
        assert!(target.up < 3350.0 && flyer.p > symmetric_impact(&AL2024, 6700.0).p);
        let (zero_f, zero_t) = impedance_match(&AL2024, &TA, 0.0).unwrap();
        assert_eq!((zero_f.p, zero_t.p), (0.0, 0.0));
    }

    #[test]
    fn bad_input_is_an_error() {
        let bad = LinearHugoniot {
            rho0: -1.0,
            ..AL2024
        };
        assert!(impedance_match(&bad, &TA, 1000.0).is_err());
        assert!(impedance_match(&AL2024, &TA, -1.0).is_err());
        assert!(impedance_match(&AL2024, &TA, f64::NAN).is_err());
    }
}
