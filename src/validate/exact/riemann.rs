//! Exact solution of the Riemann problem for the ideal (γ-law) gas, after Toro 2009,
//! *Riemann Solvers and Numerical Methods for Fluid Dynamics*, 3rd ed., ch. 4.
//!
//! The star-region pressure `p*` is the root of the pressure function
//! `f(p) = f_L(p) + f_R(p) + (u_R − u_L)` (Toro eqs. 4.5–4.7), found by Newton iteration
//! (Toro §4.3.2) from the adaptive initial guess of Toro §9.5.1 (PVRS / two-rarefaction /
//! two-shock). Data that generate vacuum (Toro eq. 4.40) are rejected with
//! [`ExactError::VacuumGenerated`]. The solution is sampled on the similarity coordinate
//! `ξ = (x − x0)/t` following Toro §4.5 (Fig. 4.14).
//!
//! Conventions: `rho` density (kg/m³), `u` velocity (m/s), `p` pressure (Pa), `c` sound speed
//! (m/s), `e = p/((γ − 1)ρ)` specific internal energy (J/kg).

use super::{require_finite, require_gamma, require_positive, ExactError};

/// Primitive state of an ideal gas: what a sample of the Riemann, Noh or Sedov solution returns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GasState {
    /// Density ρ (kg/m³).
    pub rho: f64,
    /// Velocity u (m/s); the radial velocity in cylindrical and spherical problems.
    pub u: f64,
    /// Pressure p (Pa).
    pub p: f64,
}

/// Relative change of `p*` between Newton iterates at which the iteration stops.
const TOL_P: f64 = 1e-14;
/// Newton iterations allowed before [`ExactError::NoConvergence`].
const MAX_ITER: usize = 100;

/// Exact solution of one Riemann problem (Toro 2009 ch. 4): the two initial states, `γ`, and
/// the star region `p*`, `u*`, `ρ*_L`, `ρ*_R` from which any point of the self-similar solution
/// is sampled.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RiemannSolution {
    left: GasState,
    right: GasState,
    gamma: f64,
    c_left: f64,
    c_right: f64,
    p_star: f64,
    u_star: f64,
    rho_star_left: f64,
    rho_star_right: f64,
}

/// Toro's `f_K(p)` and `f_K'(p)` for one side (eqs. 4.6, 4.7, 4.37): shock branch for
/// `p > p_K`, rarefaction branch otherwise.
fn pressure_function(p: f64, s: GasState, c: f64, gamma: f64) -> (f64, f64) {
    if p > s.p {
        let a = 2.0 / ((gamma + 1.0) * s.rho);
        let b = (gamma - 1.0) / (gamma + 1.0) * s.p;
        let q = (a / (b + p)).sqrt();
        ((p - s.p) * q, (1.0 - 0.5 * (p - s.p) / (b + p)) * q)
    } else {
        let ratio = p / s.p;
        let f = 2.0 * c / (gamma - 1.0) * (ratio.powf((gamma - 1.0) / (2.0 * gamma)) - 1.0);
        let df = ratio.powf(-(gamma + 1.0) / (2.0 * gamma)) / (s.rho * c);
        (f, df)
    }
}

/// Adaptive initial guess for `p*` (Toro §9.5.1, routine GUESSP): the PVRS value when the
/// pressure ratio is mild, else the two-rarefaction (eq. 4.46) or two-shock (eq. 4.47) value.
fn initial_guess(l: GasState, r: GasState, cl: f64, cr: f64, gamma: f64) -> f64 {
    let g1 = (gamma - 1.0) / (2.0 * gamma);
    let cup = 0.25 * (l.rho + r.rho) * (cl + cr);
    let ppv = (0.5 * (l.p + r.p) + 0.5 * (l.u - r.u) * cup).max(0.0);
    let (pmin, pmax) = (l.p.min(r.p), l.p.max(r.p));
    let guess = if pmax / pmin <= 2.0 && (pmin..=pmax).contains(&ppv) {
        ppv
    } else if ppv < pmin {
        let pq = (l.p / r.p).powf(g1);
        let um =
            (pq * l.u / cl + r.u / cr + 2.0 / (gamma - 1.0) * (pq - 1.0)) / (pq / cl + 1.0 / cr);
        let ptl = 1.0 + 0.5 * (gamma - 1.0) * (l.u - um) / cl;
        let ptr = 1.0 + 0.5 * (gamma - 1.0) * (um - r.u) / cr;
        0.5 * (l.p * ptl.powf(1.0 / g1) + r.p * ptr.powf(1.0 / g1))
    } else {
        let ge = |s: GasState| {
            (2.0 / ((gamma + 1.0) * s.rho) / ((gamma - 1.0) / (gamma + 1.0) * s.p + ppv)).sqrt()
        };
        let (gl, gr) = (ge(l), ge(r));
        (gl * l.p + gr * r.p - (r.u - l.u)) / (gl + gr)
    };
    if guess.is_finite() && guess > 0.0 {
        guess
    } else {
        TOL_P * pmin
    }
}

fn check_state(s: GasState) -> Result<(), ExactError> {
    require_positive("rho", s.rho)?;
    require_positive("p", s.p)?;
    require_finite("u", s.u)
}

impl RiemannSolution {
    /// Solve the Riemann problem with `left` state for `x < x0` and `right` for `x > x0`.
    ///
    /// Errors: [`ExactError::BadInput`] for non-positive/non-finite density or pressure or
    /// `γ ≤ 1`; [`ExactError::VacuumGenerated`] if `u_R − u_L ≥ 2(c_L + c_R)/(γ − 1)`
    /// (Toro eq. 4.40); [`ExactError::NoConvergence`] if Newton fails (not seen in practice).
    pub fn solve(left: GasState, right: GasState, gamma: f64) -> Result<Self, ExactError> {
        check_state(left)?;
        check_state(right)?;
        require_gamma(gamma)?;
        let cl = (gamma * left.p / left.rho).sqrt();
        let cr = (gamma * right.p / right.rho).sqrt();
        let du = right.u - left.u;
        let critical = 2.0 * (cl + cr) / (gamma - 1.0);
        if du >= critical {
            return Err(ExactError::VacuumGenerated { du, critical });
        }
        let mut p = initial_guess(left, right, cl, cr, gamma);
        let mut change = f64::INFINITY;
        let mut converged = false;
        for _ in 0..MAX_ITER {
            let (fl, dfl) = pressure_function(p, left, cl, gamma);
            let (fr, dfr) = pressure_function(p, right, cr, gamma);
            let mut p_new = p - (fl + fr + du) / (dfl + dfr);
            if p_new.is_nan() || p_new <= 0.0 {
                // Toro §4.3.2: a negative iterate is reset to a small positive pressure.
                p_new = TOL_P * p;
            }
            change = 2.0 * (p_new - p).abs() / (p_new + p);
            p = p_new;
            if change < TOL_P {
                converged = true;
                break;
            }
        }
        if !converged {
            return Err(ExactError::NoConvergence {
                solver: "Riemann p* Newton iteration",
                iterations: MAX_ITER,
                residual: change,
            });
        }
        let (fl, _) = pressure_function(p, left, cl, gamma);
        let (fr, _) = pressure_function(p, right, cr, gamma);
        let u_star = 0.5 * (left.u + right.u) + 0.5 * (fr - fl);
        let g6 = (gamma - 1.0) / (gamma + 1.0);
        // Toro eqs. 4.50/4.53 (shock) and 4.54/4.60 (rarefaction).
        let rho_star = |s: GasState| {
            let ratio = p / s.p;
            if p > s.p {
                s.rho * (ratio + g6) / (g6 * ratio + 1.0)
            } else {
                s.rho * ratio.powf(1.0 / gamma)
            }
        };
        Ok(Self {
            left,
            right,
            gamma,
            c_left: cl,
            c_right: cr,
            p_star: p,
            u_star,
            rho_star_left: rho_star(left),
            rho_star_right: rho_star(right),
        })
    }

    /// Star-region pressure `p*` (Pa), common to both sides of the contact.
    pub fn p_star(&self) -> f64 {
        self.p_star
    }

    /// Star-region velocity `u*` (m/s), the speed of the contact discontinuity (Toro eq. 4.9).
    pub fn u_star(&self) -> f64 {
        self.u_star
    }

    /// Density `ρ*_L` between the left wave and the contact (kg/m³).
    pub fn rho_star_left(&self) -> f64 {
        self.rho_star_left
    }

    /// Density `ρ*_R` between the contact and the right wave (kg/m³).
    pub fn rho_star_right(&self) -> f64 {
        self.rho_star_right
    }

    /// Ratio of specific heats γ the problem was solved with.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// `true` if the left wave is a shock (`p* > p_L`), `false` for a rarefaction.
    pub fn left_is_shock(&self) -> bool {
        self.p_star > self.left.p
    }

    /// `true` if the right wave is a shock (`p* > p_R`), `false` for a rarefaction.
    pub fn right_is_shock(&self) -> bool {
        self.p_star > self.right.p
    }

    /// Speeds (head, tail) of the left wave (m/s): both equal the shock speed
    /// `S_L = u_L − c_L √((γ+1)/(2γ) p*/p_L + (γ−1)/(2γ))` (Toro eq. 4.52) for a shock, else the
    /// rarefaction head `u_L − c_L` and tail `u* − c*_L` (Toro eqs. 4.55–4.56).
    pub fn left_wave_speeds(&self) -> (f64, f64) {
        let (g, s) = (self.gamma, self.left);
        let ratio = self.p_star / s.p;
        if self.left_is_shock() {
            let speed =
                s.u - self.c_left * ((g + 1.0) / (2.0 * g) * ratio + (g - 1.0) / (2.0 * g)).sqrt();
            (speed, speed)
        } else {
            let c_star = self.c_left * ratio.powf((g - 1.0) / (2.0 * g));
            (s.u - self.c_left, self.u_star - c_star)
        }
    }

    /// Speeds (head, tail) of the right wave (m/s): the shock speed
    /// `S_R = u_R + c_R √((γ+1)/(2γ) p*/p_R + (γ−1)/(2γ))` twice (Toro eq. 4.59) for a shock,
    /// else the rarefaction head `u_R + c_R` and tail `u* + c*_R` (Toro eqs. 4.62–4.63).
    pub fn right_wave_speeds(&self) -> (f64, f64) {
        let (g, s) = (self.gamma, self.right);
        let ratio = self.p_star / s.p;
        if self.right_is_shock() {
            let speed =
                s.u + self.c_right * ((g + 1.0) / (2.0 * g) * ratio + (g - 1.0) / (2.0 * g)).sqrt();
            (speed, speed)
        } else {
            let c_star = self.c_right * ratio.powf((g - 1.0) / (2.0 * g));
            (s.u + self.c_right, self.u_star + c_star)
        }
    }

    /// State at similarity coordinate xi = (x - x0)/t.
    ///
    /// Follows Toro §4.5: left of the contact (`ξ ≤ u*`) the left state, the left fan
    /// (eq. 4.56) or the left star state; right of it the mirror image (eq. 4.63).
    pub fn sample(&self, xi: f64) -> GasState {
        let g = self.gamma;
        let (g3, g4, g5, g6, g7) = (
            2.0 * g / (g - 1.0),
            2.0 / (g - 1.0),
            2.0 / (g + 1.0),
            (g - 1.0) / (g + 1.0),
            0.5 * (g - 1.0),
        );
        let (p, u) = (self.p_star, self.u_star);
        if xi <= u {
            let (l, c) = (self.left, self.c_left);
            let star = GasState {
                rho: self.rho_star_left,
                u,
                p,
            };
            let (head, tail) = self.left_wave_speeds();
            if xi <= head {
                l
            } else if xi >= tail {
                star
            } else {
                let base = g5 + g6 / c * (l.u - xi);
                GasState {
                    rho: l.rho * base.powf(g4),
                    u: g5 * (c + g7 * l.u + xi),
                    p: l.p * base.powf(g3),
                }
            }
        } else {
            let (r, c) = (self.right, self.c_right);
            let star = GasState {
                rho: self.rho_star_right,
                u,
                p,
            };
            let (head, tail) = self.right_wave_speeds();
            if xi >= head {
                r
            } else if xi <= tail {
                star
            } else {
                let base = g5 - g6 / c * (r.u - xi);
                GasState {
                    rho: r.rho * base.powf(g4),
                    u: g5 * (-c + g7 * r.u + xi),
                    p: r.p * base.powf(g3),
                }
            }
        }
    }

    /// Specific internal energy p/((γ-1)ρ) of a state.
    pub fn internal_energy(&self, s: GasState) -> f64 {
        s.p / ((self.gamma - 1.0) * s.rho)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn gs(rho: f64, u: f64, p: f64) -> GasState {
        GasState { rho, u, p }
    }

    /// Sod's tube, Toro (2009) ch. 4 test 1: p* = 0.303130, u* = 0.927453.
    #[test]
    fn sod_star_region_and_waves() {
        let sol = RiemannSolution::solve(gs(1.0, 0.0, 1.0), gs(0.125, 0.0, 0.1), 1.4).unwrap();
        let (head, tail) = sol.left_wave_speeds();
        let (shock, _) = sol.right_wave_speeds();
        let e_l = sol.internal_energy(gs(sol.rho_star_left(), sol.u_star(), sol.p_star()));
        let e_r = sol.internal_energy(gs(sol.rho_star_right(), sol.u_star(), sol.p_star()));
        println!(
            "Sod: p*={:.7} u*={:.7} rho*L={:.7} rho*R={:.7} e*L={:.7} e*R={:.7}",
            sol.p_star(),
            sol.u_star(),
            sol.rho_star_left(),
            sol.rho_star_right(),
            e_l,
            e_r
        );
        println!("Sod: head={head:.7} tail={tail:.7} shock={shock:.7}");
        let close = |a: f64, b: f64| assert!((a - b).abs() < 1e-5, "{a} vs {b}");
        close(sol.p_star(), 0.303130);
        close(sol.u_star(), 0.927453);
        close(sol.rho_star_left(), 0.426319);
        close(sol.rho_star_right(), 0.265574);
        close(e_l, 1.777600);
        close(e_r, 2.853541);
        close(head, -1.183216);
        close(tail, -0.070273);
        close(shock, 1.752156);
        assert!(!sol.left_is_shock() && sol.right_is_shock());
        // Classic set-up: x0 = 0.5, t = 0.2.
        let (x0, t) = (0.5, 0.2);
        close(x0 + head * t, 0.26336);
        close(x0 + tail * t, 0.48595);
        close(x0 + sol.u_star() * t, 0.68549);
        close(x0 + shock * t, 0.85043);
        // PySPH set-up: x0 = 0, t = 0.15.
        close(0.15 * head, -0.17748);
        close(0.15 * shock, 0.26282);
    }

    #[test]
    fn sod_sampling_is_piecewise_and_continuous_in_fan() {
        let (l, r) = (gs(1.0, 0.0, 1.0), gs(0.125, 0.0, 0.1));
        let sol = RiemannSolution::solve(l, r, 1.4).unwrap();
        let (head, tail) = sol.left_wave_speeds();
        let (shock, _) = sol.right_wave_speeds();
        assert_eq!(sol.sample(head - 1e-9), l);
        assert_eq!(sol.sample(shock + 1e-9), r);
        let eps = 1e-10;
        let fan_head = sol.sample(head + eps);
        assert_relative_eq!(fan_head.rho, l.rho, max_relative = 1e-8);
        assert_relative_eq!(fan_head.p, l.p, max_relative = 1e-8);
        let fan_tail = sol.sample(tail - eps);
        assert_relative_eq!(fan_tail.rho, sol.rho_star_left(), max_relative = 1e-8);
        assert_relative_eq!(fan_tail.u, sol.u_star(), max_relative = 1e-8);
        assert_relative_eq!(fan_tail.p, sol.p_star(), max_relative = 1e-8);
        let behind_contact = sol.sample(sol.u_star() + 1e-9);
        assert_relative_eq!(
            behind_contact.rho,
            sol.rho_star_right(),
            max_relative = 1e-12
        );
        // Fan is isentropic: p / rho^gamma constant.
        let mid = sol.sample(0.5 * (head + tail));
        assert_relative_eq!(mid.p / mid.rho.powf(1.4), 1.0, max_relative = 1e-12);
    }

    /// Toro 2009 Tables 4.2/4.3 (tests 2–5, γ = 1.4): p*, u*, ρ*_L, ρ*_R within one unit of the
    /// last digit Toro prints (given here as the second number of each pair); test 5 starts
    /// from Toro's rounded star states, so its u* carries 2.4e-5 of input rounding.
    #[test]
    fn toro_tests_2_to_5() {
        type Want = [(f64, f64); 4];
        let cases: [(&str, GasState, GasState, Want); 4] = [
            (
                "test 2 (123)",
                gs(1.0, -2.0, 0.4),
                gs(1.0, 2.0, 0.4),
                [
                    (0.00189, 1e-5),
                    (0.0, 1e-12),
                    (0.02185, 1e-5),
                    (0.02185, 1e-5),
                ],
            ),
            (
                "test 3",
                gs(1.0, 0.0, 1000.0),
                gs(1.0, 0.0, 0.01),
                [
                    (460.894, 1e-3),
                    (19.5975, 1e-4),
                    (0.57506, 1e-5),
                    (5.99924, 1e-5),
                ],
            ),
            (
                "test 4",
                gs(1.0, 0.0, 0.01),
                gs(1.0, 0.0, 100.0),
                [
                    (46.0950, 1e-4),
                    (-6.19633, 1e-5),
                    (5.99242, 1e-5),
                    (0.57511, 1e-5),
                ],
            ),
            (
                "test 5",
                gs(5.99924, 19.5975, 460.894),
                gs(5.99242, -6.19633, 46.0950),
                [
                    (1691.64, 1e-2),
                    (8.68975, 5e-5),
                    (14.2823, 1e-4),
                    (31.0426, 1e-4),
                ],
            ),
        ];
        for (name, l, r, want) in cases {
            let sol = RiemannSolution::solve(l, r, 1.4).unwrap();
            let got = [
                sol.p_star(),
                sol.u_star(),
                sol.rho_star_left(),
                sol.rho_star_right(),
            ];
            println!("Toro {name}: [p*, u*, rho*L, rho*R] = {got:?}");
            for (g, (w, tol)) in got.iter().zip(want) {
                assert!((g - w).abs() <= tol, "{name}: {g} vs {w} (tol {tol})");
            }
        }
    }

    #[test]
    fn vacuum_and_bad_input_are_errors() {
        let err = RiemannSolution::solve(gs(1.0, -5.0, 0.4), gs(1.0, 5.0, 0.4), 1.4).unwrap_err();
        assert!(matches!(err, ExactError::VacuumGenerated { .. }), "{err}");
        let bad = [
            RiemannSolution::solve(gs(0.0, 0.0, 1.0), gs(1.0, 0.0, 1.0), 1.4),
            RiemannSolution::solve(gs(1.0, 0.0, -1.0), gs(1.0, 0.0, 1.0), 1.4),
            RiemannSolution::solve(gs(1.0, f64::NAN, 1.0), gs(1.0, 0.0, 1.0), 1.4),
            RiemannSolution::solve(gs(1.0, 0.0, 1.0), gs(1.0, 0.0, 1.0), 1.0),
        ];
        for b in bad {
            assert!(matches!(b, Err(ExactError::BadInput { .. })), "{b:?}");
        }
    }

    #[test]
    fn uniform_state_is_its_own_solution() {
        let s = gs(2.0, 3.0, 5.0);
        let sol = RiemannSolution::solve(s, s, 5.0 / 3.0).unwrap();
        assert_relative_eq!(sol.p_star(), 5.0, max_relative = 1e-13);
        assert_relative_eq!(sol.u_star(), 3.0, max_relative = 1e-13);
        assert_relative_eq!(sol.sample(0.0).rho, 2.0, max_relative = 1e-13);
    }
}
