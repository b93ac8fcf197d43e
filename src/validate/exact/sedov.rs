//! Sedov–Taylor point blast in a uniform cold ideal gas (Sedov 1959, *Similarity and
//! Dimensional Methods in Mechanics*, ch. IV; Kamm & Timmes 2007, "On efficient generation of
//! numerically robust Sedov solutions", LA-UR-07-2849).
//!
//! The shock radius is `R(t) = ξ0 (E t²/ρ0)^(1/(ν+2))` with `ν = 1, 2, 3` and
//! `ξ0 = α^(−1/(ν+2))`, where the energy constant `α` is defined by
//! `E = α ρ0 R^(ν+2)/t²` and `E = σ_ν ∫_0^R (½ρu² + p/(γ−1)) r^(ν−1) dr`, `σ = 1, 2π, 4π`.
//! So `E` is the energy per unit area of the half space `x > 0` (planar; a symmetric slab
//! `−R..R` holds `2E`), per unit length (cylindrical), or the total energy (spherical): the
//! convention of lanl/ExactPack (`exactpack/solvers/sedov/__init__.py`).
//!
//! Behind the shock the flow is given by Kamm & Timmes' closed-form parametric solution of the
//! standard case (uniform ambient density, `ω = 0`, eqs. 29–47 there) in the parameter
//! `V ∈ (V0, V2]`, `V0 = 2/((ν+2)γ)` at the centre and `V2 = 4/((ν+2)(γ+1))` at the shock. We
//! reparametrise `V = V0 + (V2 − V0) τ^q` with `q = −1/a2` so that `λ = r/R` is regular and
//! `∝ τ` at the centre; the energy integrals are then smooth in `τ ∈ [0, 1]` and are evaluated by
//! adaptive Gauss–Kronrod (7–15) quadrature. `γ = 2`, where Kamm & Timmes' exponents `a4`, `a5`
//! are singular (`ν(2 − γ) = 0`), uses their special-case formulas. The vacuum and singular
//! families (spherical `γ ≥ 7`) are not implemented.
//!
//! Accuracy: the profile satisfies mass, energy-flux and entropy conservation pointwise to
//! ~1e-15 (tested). For γ = 1.4 the kinetic integrals match Kamm & Timmes' Table 4 to 7 digits,
//! but the thermal integral `I2` is 0.1759116 / 0.0495670 / 0.0211651 (planar / cylindrical /
//! spherical) against their 0.175834 / 0.0495650 / 0.0211647, whose integrand is singular at
//! `V0` in their variable. Hence our planar `ξ0 = 1.228965` is 1.2e-4 below the 1.229113
//! derived from ExactPack's E0 and R(1) (taken from that table); the cylindrical and spherical
//! values agree to 1e-5.

use super::{gauss_kronrod, require_gamma, require_positive, ExactError, GasState};

/// Symmetry of the flow: the exponent `ν` of `r^(ν−1) dr`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Geometry {
    /// Slab symmetry, `ν = 1`.
    Planar,
    /// Axial symmetry, `ν = 2`.
    Cylindrical,
    /// Point symmetry, `ν = 3`.
    Spherical,
}

impl Geometry {
    /// `ν = 1, 2, 3`: the number of dimensions the flow spreads into.
    pub fn dimension(self) -> u32 {
        match self {
            Geometry::Planar => 1,
            Geometry::Cylindrical => 2,
            Geometry::Spherical => 3,
        }
    }

    /// `σ_ν = 1, 2π, 4π` of the volume element `dV = σ_ν r^(ν−1) dr` (planar counts one side).
    pub fn measure(self) -> f64 {
        match self {
            Geometry::Planar => 1.0,
            Geometry::Cylindrical => 2.0 * std::f64::consts::PI,
            Geometry::Spherical => 4.0 * std::f64::consts::PI,
        }
    }
}

/// Kamm & Timmes (2007) constants of the standard `ω = 0` Sedov solution for one `(γ, ν)`,
/// with the energy constant `α`, ready to evaluate shock radii and profiles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SedovSolution {
    gamma: f64,
    geometry: Geometry,
    nu: f64,
    a0: f64,
    a1: f64,
    a2: f64,
    a3: f64,
    a4: f64,
    a5: f64,
    a: f64,
    b: f64,
    c: f64,
    d: f64,
    e: f64,
    v0: f64,
    v2: f64,
    /// `γ ≈ 2`: Kamm & Timmes' special singularity `ν(2 − γ) − ω = 0`.
    special: bool,
    /// Kinetic-energy integral `I1` (`eval1` of Kamm & Timmes Table 4).
    i_kinetic: f64,
    /// Thermal-energy integral `I2` (`eval2` of Kamm & Timmes Table 4).
    i_thermal: f64,
    alpha: f64,
}

/// Similarity functions at one parameter value: `λ = r/R`, `dλ/dτ`, and the velocity, density
/// and pressure in units of their post-shock values (`f`, `g`, `h` of Kamm & Timmes).
struct Point {
    lambda: f64,
    dlambda: f64,
    v: f64,
    f: f64,
    g: f64,
    h: f64,
}

impl SedovSolution {
    /// Set up the standard Sedov solution for `γ > 1` in `geometry` and compute `α`.
    ///
    /// Errors: [`ExactError::BadInput`] for `γ ≤ 1`; [`ExactError::Unsupported`] for the
    /// vacuum/singular families (`V2 ≥ V*`, i.e. spherical `γ ≥ 7`);
    /// [`ExactError::NoConvergence`] if the quadrature misses its tolerance.
    pub fn new(gamma: f64, geometry: Geometry) -> Result<Self, ExactError> {
        require_gamma(gamma)?;
        let nu = f64::from(geometry.dimension());
        let (gm1, gp1, j2) = (gamma - 1.0, gamma + 1.0, nu + 2.0);
        let v2 = 4.0 / (j2 * gp1);
        let v_star = 2.0 / (gm1 * nu + 2.0);
        if v2 >= v_star - 1e-4 {
            return Err(ExactError::Unsupported(
                "Sedov vacuum/singular family (spherical gamma >= 7)",
            ));
        }
        // Kamm & Timmes eqs. 42–47 with omega = 0.
        let denom2 = 2.0 * gm1 + nu;
        let denom3 = nu * (2.0 - gamma);
        let special = denom3.abs() <= 1e-4 * nu;
        let a2 = -gm1 / denom2;
        let a1 = j2 * gamma / (2.0 + nu * gm1) * (2.0 * denom3 / (gamma * j2 * j2) - a2);
        let mut s = Self {
            gamma,
            geometry,
            nu,
            a0: 2.0 / j2,
            a1,
            a2,
            a3: nu / denom2,
            a4: if special { 0.0 } else { j2 * nu * a1 / denom3 },
            a5: if special { 0.0 } else { -2.0 * nu / denom3 },
            // Kamm & Timmes eqs. 33–37.
            a: 0.25 * j2 * gp1,
            b: gp1 / gm1,
            c: 0.5 * j2 * gamma,
            d: j2 * gp1 / (j2 * gp1 - 2.0 * (2.0 + nu * gm1)),
            e: 0.5 * (2.0 + nu * gm1),
            v0: 2.0 / (j2 * gamma),
            v2,
            special,
            i_kinetic: f64::NAN,
            i_thermal: f64::NAN,
            alpha: f64::NAN,
        };
        // E = σ ρ0 R^(ν+2)/t² (½ I1 + I2/(γ−1)); I1 kinetic, I2 thermal (in units of p2).
        let z = 8.0 / (j2 * j2 * gp1);
        let kinetic = gauss_kronrod(
            &|tau| {
                let pt = s.point(tau);
                pt.dlambda * pt.lambda.powf(nu + 1.0) * s.b * pt.g * pt.v * pt.v
            },
            1e-13,
        )?;
        let thermal = gauss_kronrod(
            &|tau| {
                let pt = s.point(tau);
                pt.dlambda * pt.lambda.powf(nu - 1.0) * pt.h * z
            },
            1e-13,
        )?;
        s.i_kinetic = kinetic;
        s.i_thermal = thermal;
        s.alpha = geometry.measure() * (0.5 * kinetic + thermal / gm1);
        Ok(s)
    }

    /// Kamm & Timmes eqs. 38–41 (or, for γ = 2, their special-case formulas) at
    /// `V = V0 + (V2 − V0) τ^q`, `q = −1/a2`, written so that `λ = τ K(τ)` stays regular.
    fn point(&self, tau: f64) -> Point {
        let q = -1.0 / self.a2;
        let dv = self.v2 - self.v0;
        let tq = tau.powf(q);
        let v = self.v0 + dv * tq;
        let dv_dtau = dv * q * tau.powf(q - 1.0);
        let x1 = self.a * v;
        let x2 = self.b * self.c * dv * tq; // = b (c V − 1), exact near the centre
        let x3 = self.d * (1.0 - self.e * v);
        let x4 = (self.b * (1.0 - 0.5 * (self.nu + 2.0) * v)).max(1e-300);
        let (k, dlnk, g, h);
        if self.special {
            let beta0 = 1.0 / (2.0 * self.e);
            let c6 = 0.5 * (self.gamma + 1.0);
            let pp3 = -self.nu * self.gamma * (self.gamma + 1.0) * beta0 * (1.0 - x1) / (c6 - x1);
            let pp4 = 2.0 * (self.nu * (self.gamma - 1.0) - self.gamma) * beta0;
            k = x1.powf(-self.a0) * (self.b * self.c * dv).powf(-self.a2) * x4.powf(-self.a1);
            dlnk =
                (-self.a0 * self.a / x1 + self.a1 * self.b * 0.5 * (self.nu + 2.0) / x4) * dv_dtau;
            g = (self.a3 * x2.ln() + (1.0 - 4.0 * beta0) * x4.ln() + pp3).exp();
            h = (self.a0 * self.nu * x1.ln() + pp4 * x4.ln() + pp3).exp();
        } else {
            k = x1.powf(-self.a0) * (self.b * self.c * dv).powf(-self.a2) * x3.powf(-self.a1);
            dlnk = (-self.a0 * self.a / x1 + self.a1 * self.d * self.e / x3) * dv_dtau;
            // Log space: near γ = 2 the exponents a4, a5 are large and of opposite sign.
            g = (self.a3 * x2.ln() + self.a4 * x3.ln() + self.a5 * x4.ln()).exp();
            h = (self.a0 * self.nu * x1.ln()
                + (self.a4 - 2.0 * self.a1) * x3.ln()
                + (1.0 + self.a5) * x4.ln())
            .exp();
        }
        let lambda = tau * k;
        Point {
            lambda,
            dlambda: k * (1.0 + tau * dlnk),
            v,
            f: x1 * lambda,
            g,
            h,
        }
    }

    /// Energy constant `α` in `E = α ρ0 R^(ν+2)/t²` (dimensionless).
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// Dimensionless shock-radius constant `ξ0 = α^(−1/(ν+2))`.
    pub fn xi0(&self) -> f64 {
        self.alpha.powf(-1.0 / (self.nu + 2.0))
    }

    /// Shock radius `ξ0 (E t²/ρ0)^(1/(ν+2))` (m) for blast energy `e0` (J, J/m, J/m²: see the
    /// module doc), ambient density `rho0` (kg/m³) and time `t ≥ 0` (s).
    pub fn shock_radius(&self, e0: f64, rho0: f64, t: f64) -> Result<f64, ExactError> {
        require_positive("e0", e0)?;
        require_positive("rho0", rho0)?;
        if !(t.is_finite() && t >= 0.0) {
            return Err(ExactError::BadInput {
                what: "t",
                value: t,
                why: "must be finite and >= 0",
            });
        }
        Ok(self.xi0() * (e0 * t * t / rho0).powf(1.0 / (self.nu + 2.0)))
    }

    /// Gas state at radius `r ≥ 0` (m) and time `t > 0` (s): the similarity profile behind the
    /// shock (found by bisection on `λ(τ) = r/R`, monotone in the standard case), the ambient
    /// `(ρ0, 0, 0)` ahead of it. Post-shock values are the strong-shock jumps
    /// `ρ2 = ρ0(γ+1)/(γ−1)`, `u2 = 2U/(γ+1)`, `p2 = 2ρ0U²/(γ+1)` with `U = dR/dt = 2R/((ν+2)t)`.
    pub fn state(&self, r: f64, t: f64, e0: f64, rho0: f64) -> Result<GasState, ExactError> {
        require_positive("t", t)?;
        if !(r.is_finite() && r >= 0.0) {
            return Err(ExactError::BadInput {
                what: "r",
                value: r,
                why: "must be finite and >= 0",
            });
        }
        let radius = self.shock_radius(e0, rho0, t)?;
        if r > radius {
            return Ok(GasState {
                rho: rho0,
                u: 0.0,
                p: 0.0,
            });
        }
        let lambda_want = r / radius;
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if self.point(mid).lambda < lambda_want {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let pt = self.point(0.5 * (lo + hi));
        let gp1 = self.gamma + 1.0;
        let us = 2.0 * radius / ((self.nu + 2.0) * t);
        Ok(GasState {
            rho: rho0 * gp1 / (self.gamma - 1.0) * pt.g,
            u: 2.0 * us / gp1 * pt.f,
            p: 2.0 * rho0 * us * us / gp1 * pt.h,
        })
    }

    /// Geometry the solution was built for.
    pub fn geometry(&self) -> Geometry {
        self.geometry
    }
}

/// Shock-radius constant `ξ0(γ, ν)` of the Sedov blast, computed from the similarity solution
/// (not tabulated). See [`SedovSolution::new`] for the errors.
pub fn sedov_xi0(gamma: f64, geometry: Geometry) -> Result<f64, ExactError> {
    Ok(SedovSolution::new(gamma, geometry)?.xi0())
}

/// Sedov shock radius `ξ0 (E t²/ρ0)^(1/(ν+2))` (m); `e0` is the energy per unit area (planar,
/// one side), per unit length (cylindrical) or total (spherical).
pub fn sedov_shock_radius(
    e0: f64,
    rho0: f64,
    t: f64,
    gamma: f64,
    geometry: Geometry,
) -> Result<f64, ExactError> {
    SedovSolution::new(gamma, geometry)?.shock_radius(e0, rho0, t)
}

/// Full Sedov profile at radius `r` and time `t`: see [`SedovSolution::state`]. Build one
/// [`SedovSolution`] instead when evaluating many points (this recomputes `α` each call).
pub fn sedov_profile(
    r: f64,
    t: f64,
    e0: f64,
    rho0: f64,
    gamma: f64,
    geometry: Geometry,
) -> Result<GasState, ExactError> {
    SedovSolution::new(gamma, geometry)?.state(r, t, e0, rho0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use Geometry::{Cylindrical, Planar, Spherical};

    const ALL: [Geometry; 3] = [Planar, Cylindrical, Spherical];
    /// γ = 1.4, ρ0 = 1: E0 and R(t = 1) of lanl/ExactPack `exactpack/solvers/sedov/__init__.py`;
    /// ξ0 = R(1) (ρ0/E0)^(1/(k+2)) derived from them (k = 1, 2, 3).
    const XI0: [f64; 3] = [1.229113, 1.004030, 1.032777];
    const E0: [f64; 3] = [0.0673185, 0.311357, 0.851072];
    const R_T1: [f64; 3] = [0.5, 0.75, 1.0];
    const U2_T1: [f64; 3] = [0.277778, 0.3125, 0.333333];
    const P2_T1: [f64; 3] = [0.092593, 0.117188, 0.133333];

    #[test]
    fn xi0_gamma_1_4_matches_reference() {
        for (i, g) in ALL.into_iter().enumerate() {
            let sol = SedovSolution::new(1.4, g).unwrap();
            let xi0 = sedov_xi0(1.4, g).unwrap();
            let radius = sedov_shock_radius(E0[i], 1.0, 1.0, 1.4, g).unwrap();
            println!(
                "Sedov {g:?}: I1 = {:.7} I2 = {:.7} alpha = {:.7}, xi0 = {xi0:.7} (ref {}), \
                 R(t=1, E0) = {radius:.7} (ref {})",
                sol.i_kinetic,
                sol.i_thermal,
                sol.alpha(),
                XI0[i],
                R_T1[i]
            );
            // Planar: the reference xi0 (and E0 for R = 0.5) follow Kamm & Timmes Table 4's
            // alpha = 0.538548, whose I2 = 0.175834 is 4.4e-4 below ours (0.175912, checked by
            // `profile_satisfies_conservation_laws` and `profile_holds_the_blast_energy`): the
            // entry conflicts at 1.2e-4 in xi0, so it is held to 2e-4 only.
            let tol = if g == Planar { 2e-4 } else { 1e-5 };
            assert_relative_eq!(xi0, XI0[i], max_relative = tol);
            assert_relative_eq!(radius, R_T1[i], max_relative = tol);
            // Kinetic integral I1 = eval1 of Kamm & Timmes Table 4 (6 digits).
            let eval1 = [0.197928, 6.54053e-2, 2.96269e-2][i];
            assert!(
                (sol.i_kinetic - eval1).abs() < 1e-6 * eval1 * 10.0,
                "I1 {}",
                sol.i_kinetic
            );
        }
    }

    /// ξ0 ≈ 1.152 for γ = 5/3 spherical (`xi0_spherical_gamma_5_3`, marked unverified there).
    #[test]
    fn xi0_gamma_5_3_spherical() {
        let xi0 = sedov_xi0(5.0 / 3.0, Spherical).unwrap();
        println!("Sedov spherical gamma=5/3: xi0 = {xi0:.7} (ref 1.152, unverified)");
        assert!((xi0 - 1.152).abs() < 1e-3);
    }

    /// The γ = 2 special case (Kamm & Timmes' `ω3` singularity) joins the general formula.
    #[test]
    fn gamma_2_special_case_is_continuous() {
        for g in ALL {
            let [below, at, above] = [1.999, 2.0, 2.001].map(|gamma| sedov_xi0(gamma, g).unwrap());
            println!("Sedov {g:?}: xi0(1.999, 2, 2.001) = {below:.7} {at:.7} {above:.7}");
            assert_relative_eq!(at, 0.5 * (below + above), max_relative = 1e-5);
        }
    }

    /// Post-shock jumps at t = 1 for the shock at `R_at_t1` (energy set from our α so that the
    /// planar case is not shifted by the reference's E0 conflict, see above).
    #[test]
    fn profile_jumps_at_t1() {
        for (i, g) in ALL.into_iter().enumerate() {
            let sol = SedovSolution::new(1.4, g).unwrap();
            let e0 = sol.alpha() * R_T1[i].powi(g.dimension() as i32 + 2);
            let radius = sol.shock_radius(e0, 1.0, 1.0).unwrap();
            assert_relative_eq!(radius, R_T1[i], max_relative = 1e-14);
            let behind = sol.state(radius * (1.0 - 1e-12), 1.0, e0, 1.0).unwrap();
            println!(
                "Sedov {g:?} behind shock: {behind:?} (ref rho 6, u {}, p {})",
                U2_T1[i], P2_T1[i]
            );
            assert_relative_eq!(behind.rho, 6.0, max_relative = 1e-6);
            assert!((behind.u - U2_T1[i]).abs() < 1e-5);
            assert!((behind.p - P2_T1[i]).abs() < 1e-5);
            let ahead = sol.state(radius * 1.001, 1.0, e0, 1.0).unwrap();
            assert_eq!(
                ahead,
                GasState {
                    rho: 1.0,
                    u: 0.0,
                    p: 0.0
                }
            );
            // Near the centre u → V0 r/t with V0 = 2/((ν+2)γ) (Kamm & Timmes eq. 29 limit).
            let r = 1e-3 * radius;
            let centre = sol.state(r, 1.0, e0, 1.0).unwrap();
            let v0 = 2.0 / ((f64::from(g.dimension()) + 2.0) * 1.4);
            assert_relative_eq!(centre.u / r, v0, max_relative = 1e-3);
        }
    }

    /// Re-integrating ½ρu² + p/(γ−1) over the sampled profile returns the blast energy:
    /// checks the profile inversion independently of the λ-space energy integrals.
    #[test]
    fn profile_holds_the_blast_energy() {
        for (i, g) in ALL.into_iter().enumerate() {
            let sol = SedovSolution::new(1.4, g).unwrap();
            let (t, rho0, e0) = (2.0, 3.0, 5.0 * E0[i]);
            let radius = sol.shock_radius(e0, rho0, t).unwrap();
            let nu = f64::from(g.dimension());
            let density = |x: f64| match sol.state(x * radius, t, e0, rho0) {
                Ok(s) => (0.5 * s.rho * s.u * s.u + s.p / 0.4) * x.powf(nu - 1.0),
                Err(_) => f64::NAN,
            };
            let energy = g.measure() * radius.powf(nu) * gauss_kronrod(&density, 1e-10).unwrap();
            println!("Sedov {g:?}: re-integrated E = {energy:.8} (set {e0:.8})");
            assert_relative_eq!(energy, e0, max_relative = 1e-6);
        }
    }

    /// Pointwise conservation laws of the similarity flow, independent of the reference tables:
    /// mass through the surface `r = λR(t)` (`ν ∫_0^λ g s^(ν−1) ds = g λ^(ν−1)(λ − 2f/(γ+1))`),
    /// zero energy flux through it (Sedov's energy integral), and constant entropy `p/ρ^γ` of a
    /// fluid element since it was shocked (`h/g^γ = μ^(−ν)`, `μ` its Lagrangian radius / R).
    #[test]
    fn profile_satisfies_conservation_laws() {
        for g in ALL {
            for gamma in [1.2, 1.4, 5.0 / 3.0, 2.0, 3.0] {
                let sol = SedovSolution::new(gamma, g).unwrap();
                let (nu, b, w) = (sol.nu, sol.b, 2.0 / (gamma + 1.0));
                let mut worst = 0.0_f64;
                for tau in [0.3, 0.6, 0.8, 0.9, 0.97, 0.995] {
                    let mass = gauss_kronrod(
                        &|x| {
                            let p = sol.point(x * tau);
                            tau * p.dlambda * p.lambda.powf(nu - 1.0) * p.g
                        },
                        1e-15,
                    )
                    .unwrap();
                    let p = sol.point(tau);
                    let flux = p.g * p.lambda.powf(nu - 1.0) * (p.lambda - w * p.f);
                    let energy = (p.g * p.f * p.f + p.h) / (gamma - 1.0) * (w * p.f - p.lambda)
                        + p.h * w * p.f;
                    let mu = (nu * b * mass).powf(1.0 / nu);
                    let entropy = p.h / p.g.powf(gamma) * mu.powf(nu) - 1.0;
                    worst = worst
                        .max((nu * mass - flux).abs() / flux)
                        .max(energy.abs() / p.h)
                        .max(entropy.abs());
                }
                println!("Sedov {g:?} gamma={gamma:.4}: worst conservation residual {worst:.2e}");
                assert!(worst < 1e-9, "{g:?} gamma {gamma}: {worst}");
            }
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(matches!(
            sedov_xi0(1.0, Planar),
            Err(ExactError::BadInput { .. })
        ));
        assert!(matches!(
            sedov_xi0(8.0, Spherical),
            Err(ExactError::Unsupported(_))
        ));
        assert!(sedov_shock_radius(-1.0, 1.0, 1.0, 1.4, Planar).is_err());
        assert!(sedov_profile(0.1, 0.0, 1.0, 1.0, 1.4, Planar).is_err());
        assert!(sedov_profile(f64::NAN, 1.0, 1.0, 1.0, 1.4, Planar).is_err());
    }
}
