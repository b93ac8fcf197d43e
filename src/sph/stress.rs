//! Deviatoric stress of solids: the fields, Hooke's law with the Jaumann rate, and the von Mises
//! radial return (Wilkins 1964; Libersky & Petschek 1991; Libersky et al. 1993).
//!
//! Conventions. The Cauchy stress is σ = −p I + S with S the deviatoric stress, of which the
//! particles carry the in-plane D×D block. The out-of-plane components follow from the
//! kinematics: 2D is plane strain (ε_zz = 0) and 1D is uniaxial strain (ε_yy = ε_zz = 0), so with
//! S traceless in 3D, S_zz = −(S_xx + S_yy) in 2D and S_yy = S_zz = −S_xx/2 in 1D. Those
//! components enter J2 = ½ S:S, so the yield criterion √(3 J2) ≤ Y is the 3D one.
//!
//! Stress rate (Jaumann): Ṡ = 2G (ε̇ − ⅓ tr ε̇ I) + Ω S − S Ω, with ε̇ = ½(L + Lᵀ),
//! Ω = ½(L − Lᵀ), L_αβ = ∂v_α/∂x_β.

use super::particles::apply;
use super::PAR_MIN_LEN;
use crate::material::damage::{Damage, FlawSet};
use crate::material::strength::StrengthParams;
use nalgebra::SMatrix;
use rayon::prelude::*;

/// A D×D matrix of `f64`.
pub type Matrix<const D: usize> = SMatrix<f64, D, D>;

/// The strength fields of the particles (allocated only when a material has strength).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StressFields<const D: usize> {
    /// In-plane deviatoric stress S, Pa.
    pub s: Vec<Matrix<D>>,
    /// dS/dt, Pa/s.
    pub dsdt: Vec<Matrix<D>>,
    /// S at the half step (integrator).
    pub s_half: Vec<Matrix<D>>,
    /// Equivalent plastic strain ε_p.
    pub eps_p: Vec<f64>,
    /// Equivalent strain rate √(⅔ ε̇':ε̇'), 1/s (for rate-dependent yield).
    pub eps_dot: Vec<f64>,
    /// Velocity gradient L (corrected when the deck asks for it), 1/s.
    pub grad_v: Vec<Matrix<D>>,
    /// Initial particle spacing Δp = (m/ρ0)^(1/D), m (artificial stress).
    pub spacing: Vec<f64>,
    /// Damage D ∈ [0, 1] (zero without a damage model).
    pub damage: Vec<f64>,
    /// Plastic work per unit mass W_p = Σ Y Δε_p/ρ, J/kg (the heat source of Taylor–Quinney
    /// heating, [`crate::material::strength::TemperatureSource`]).
    #[serde(default)]
    pub plastic_work: Vec<f64>,
    /// Weibull flaws of every particle (only with a Grady–Kipp damage model; particles of
    /// other materials hold none).
    pub flaws: Option<FlawSet>,
}

impl<const D: usize> StressFields<D> {
    /// Zeroed fields for `n` particles with their initial spacings.
    pub fn new(spacing: Vec<f64>) -> Self {
        let n = spacing.len();
        StressFields {
            s: vec![Matrix::<D>::zeros(); n],
            dsdt: vec![Matrix::<D>::zeros(); n],
            s_half: vec![Matrix::<D>::zeros(); n],
            eps_p: vec![0.0; n],
            eps_dot: vec![0.0; n],
            grad_v: vec![Matrix::<D>::zeros(); n],
            spacing,
            damage: vec![0.0; n],
            plastic_work: vec![0.0; n],
            flaws: None,
        }
    }

    /// Reorders like the particles.
    pub fn permute(&mut self, perm: &[u32]) {
        apply(&mut self.s, perm);
        apply(&mut self.dsdt, perm);
        apply(&mut self.s_half, perm);
        apply(&mut self.eps_p, perm);
        apply(&mut self.eps_dot, perm);
        apply(&mut self.grad_v, perm);
        apply(&mut self.spacing, perm);
        apply(&mut self.damage, perm);
        apply(&mut self.plastic_work, perm);
        if let Some(f) = self.flaws.as_mut() {
            apply(&mut f.count, perm);
            apply(&mut f.eps_min, perm);
            apply(&mut f.eps_max, perm);
        }
    }

    /// Moves the entries where `take` is true into a new set (see
    /// [`Particles::split_off`](crate::sph::Particles::split_off)).
    pub fn split_off(&mut self, take: &[bool]) -> Self {
        use crate::sph::particles::split_by;
        StressFields {
            s: split_by(&mut self.s, take),
            dsdt: split_by(&mut self.dsdt, take),
            s_half: split_by(&mut self.s_half, take),
            eps_p: split_by(&mut self.eps_p, take),
            eps_dot: split_by(&mut self.eps_dot, take),
            grad_v: split_by(&mut self.grad_v, take),
            spacing: split_by(&mut self.spacing, take),
            damage: split_by(&mut self.damage, take),
            plastic_work: split_by(&mut self.plastic_work, take),
            flaws: self.flaws.as_mut().map(|f| FlawSet {
                count: split_by(&mut f.count, take),
                eps_min: split_by(&mut f.eps_min, take),
                eps_max: split_by(&mut f.eps_max, take),
            }),
        }
    }

    /// Appends every entry of `other`; flaws of `other` are kept when both hold flaws (else
    /// the appended particles get none).
    pub fn append(&mut self, mut other: Self) {
        let n = other.spacing.len();
        self.s.append(&mut other.s);
        self.dsdt.append(&mut other.dsdt);
        self.s_half.append(&mut other.s_half);
        self.eps_p.append(&mut other.eps_p);
        self.eps_dot.append(&mut other.eps_dot);
        self.grad_v.append(&mut other.grad_v);
        self.spacing.append(&mut other.spacing);
        self.damage.append(&mut other.damage);
        // Fields saved before W_p existed come back empty: zeros.
        other.plastic_work.resize(n, 0.0);
        self.plastic_work.append(&mut other.plastic_work);
        if let Some(f) = self.flaws.as_mut() {
            match other.flaws {
                Some(mut o) => {
                    f.count.append(&mut o.count);
                    f.eps_min.append(&mut o.eps_min);
                    f.eps_max.append(&mut o.eps_max);
                }
                None => {
                    let k = f.count.len() + n;
                    f.count.resize(k, 0);
                    f.eps_min.resize(k, f64::INFINITY);
                    f.eps_max.resize(k, f64::INFINITY);
                }
            }
        }
    }

    /// Appends zeroed fields for particles with initial spacings `spacing` (matter woken into
    /// SPH mid-run, [`crate::coupling::wake`]).
    pub fn extend_zeroed(&mut self, spacing: &[f64]) {
        let n = self.s.len() + spacing.len();
        self.s.resize(n, Matrix::<D>::zeros());
        self.dsdt.resize(n, Matrix::<D>::zeros());
        self.s_half.resize(n, Matrix::<D>::zeros());
        self.eps_p.resize(n, 0.0);
        self.eps_dot.resize(n, 0.0);
        self.grad_v.resize(n, Matrix::<D>::zeros());
        self.spacing.extend_from_slice(spacing);
        self.damage.resize(n, 0.0);
        self.plastic_work.resize(n, 0.0);
        if let Some(f) = self.flaws.as_mut() {
            f.count.resize(n, 0);
            f.eps_min.resize(n, f64::INFINITY);
            f.eps_max.resize(n, f64::INFINITY);
        }
    }
}

/// The implied out-of-plane diagonal components of a traceless tensor whose in-plane block is
/// `m` (see the module doc): their sum of squares.
#[inline]
fn out_of_plane_sq<const D: usize>(m: &Matrix<D>) -> f64 {
    match D {
        1 => 0.5 * m[(0, 0)] * m[(0, 0)],
        2 => {
            let zz = -(m[(0, 0)] + m[(1, 1)]);
            zz * zz
        }
        _ => 0.0,
    }
}

/// The out-of-plane deviatoric stress S_zz (2D) or S_yy = S_zz (1D); 0 in 3D.
#[inline]
pub fn s_zz<const D: usize>(s: &Matrix<D>) -> f64 {
    match D {
        1 => -0.5 * s[(0, 0)],
        2 => -(s[(0, 0)] + s[(1, 1)]),
        _ => 0.0,
    }
}

/// J2 = ½ S:S including the out-of-plane components.
#[inline]
pub fn j2<const D: usize>(s: &Matrix<D>) -> f64 {
    0.5 * (s.norm_squared() + out_of_plane_sq(s))
}

/// Hooke's law with the Jaumann rate, and the equivalent strain rate.
#[inline]
pub fn stress_rate<const D: usize>(l: &Matrix<D>, s: &Matrix<D>, g: f64) -> (Matrix<D>, f64) {
    let eps = (l + l.transpose()) * 0.5;
    let omega = (l - l.transpose()) * 0.5;
    let dev = eps - Matrix::<D>::identity() * (eps.trace() / 3.0);
    let eps_dot = (2.0 / 3.0 * (dev.norm_squared() + out_of_plane_sq(&dev))).sqrt();
    (dev * (2.0 * g) + omega * s - s * omega, eps_dot)
}

/// Per-material strength: `Some` for solids, indexed by material.
pub type StrengthTable = [Option<StrengthParams>];

/// Stress rates of every strength particle from its velocity gradient.
pub fn update_stress_rates<const D: usize>(
    st: &mut StressFields<D>,
    material: &[u32],
    table: &StrengthTable,
) {
    let (grad, s) = (&st.grad_v, &st.s);
    st.dsdt
        .par_iter_mut()
        .zip(st.eps_dot.par_iter_mut())
        .enumerate()
        .with_min_len(PAR_MIN_LEN)
        .for_each(|(i, (ds, ed))| match &table[material[i] as usize] {
            Some(sp) => {
                let (rate, eps_dot) = stress_rate(&grad[i], &s[i], sp.shear_modulus);
                *ds = rate;
                *ed = eps_dot;
            }
            _ => {
                *ds = Matrix::<D>::zeros();
                *ed = 0.0;
            }
        });
}

/// Per-material damage constants (`None` without a damage model), indexed by material.
pub type DamageTable = [Option<Damage>];

/// What the radial return reads besides the stress fields.
pub struct ReturnCtx<'a> {
    /// Material index per particle.
    pub material: &'a [u32],
    /// Specific internal energy per particle, J/kg.
    pub e: &'a [f64],
    /// Density per particle, kg/m^D (the plastic work per unit mass).
    pub rho: &'a [f64],
    /// Pressure per particle, Pa (the triaxiality of the damage model).
    pub p: &'a [f64],
    /// Strength constants per material.
    pub strength: &'a StrengthTable,
    /// Damage constants per material (empty when no material has one).
    pub damage: &'a DamageTable,
}

/// Radial return to the von Mises surface: where √(3 J2) > Y, S ← S Y/√(3 J2). With
/// `accumulate`, the plastic strain grows by Δε_p = (√(3 J2) − Y)/(3G) (Wilkins 1964) and, with
/// a Johnson–Cook damage model, D by Δε_p/ε_f (module doc of `material::damage`), and the
/// plastic work per unit mass W_p by Y Δε_p/ρ. The temperature of the yield law is the one of
/// [`StrengthParams::thermal_energy`]: from e, or from β W_p with Taylor–Quinney heating.
pub fn plastic_return<const D: usize>(st: &mut StressFields<D>, ctx: &ReturnCtx, accumulate: bool) {
    let eps_dot = &st.eps_dot;
    let n = st.s.len();
    st.plastic_work.resize(n, 0.0);
    st.s.par_iter_mut()
        .zip(st.eps_p.par_iter_mut())
        .zip(st.damage.par_iter_mut())
        .zip(st.plastic_work.par_iter_mut())
        .enumerate()
        .with_min_len(PAR_MIN_LEN)
        .for_each(|(i, (((s, eps_p), dmg), wp))| {
            let mat = ctx.material[i] as usize;
            let Some(sp) = &ctx.strength[mat] else {
                return;
            };
            let heat = sp.thermal_energy(ctx.e[i], *wp);
            let y = sp.yield_stress(*eps_p, eps_dot[i], heat);
            let seq = (3.0 * j2(s)).sqrt();
            if seq > y {
                let f = if seq > 0.0 { y / seq } else { 0.0 };
                *s *= f;
                if accumulate {
                    let deps = (seq - y) / (3.0 * sp.shear_modulus);
                    *eps_p += deps;
                    *wp += y * deps / ctx.rho[i];
                    if let Some(Some(Damage::JohnsonCook(jc))) = ctx.damage.get(mat) {
                        let sigma_star = if seq > 0.0 { -ctx.p[i] / seq } else { 0.0 };
                        let t_star = sp.homologous_temperature(heat).unwrap_or(0.0);
                        let ef = jc.failure_strain(sigma_star, eps_dot[i], t_star);
                        *dmg = (*dmg + deps / ef).min(1.0);
                    }
                }
            }
        });
}

/// The damaged stress of a particle: (1 − D) S and, in tension, (1 − D) p.
#[inline]
pub fn effective_stress<const D: usize>(p: f64, s: &Matrix<D>, damage: f64) -> Matrix<D> {
    let keep = 1.0 - damage;
    let p_eff = if p < 0.0 { keep * p } else { p };
    s * keep - Matrix::<D>::identity() * p_eff
}

/// The longitudinal elastic wave speed √(c² + 4G/(3ρ)) replaces the bulk sound speed of
/// strength particles, for the time step and the viscosity.
pub fn add_shear_to_sound_speed(
    c: &mut [f64],
    rho: &[f64],
    material: &[u32],
    table: &StrengthTable,
) {
    c.par_iter_mut()
        .enumerate()
        .with_min_len(PAR_MIN_LEN)
        .for_each(|(i, c)| {
            if let Some(sp) = &table[material[i] as usize] {
                *c = (*c * *c + 4.0 * sp.shear_modulus / (3.0 * rho[i])).sqrt();
            }
        });
}

/// Σ (m/ρ) S:S/(4G) (J): the deviatoric elastic energy (a part of the internal energy).
pub fn elastic_energy<const D: usize>(
    st: &StressFields<D>,
    m: &[f64],
    rho: &[f64],
    material: &[u32],
    table: &StrengthTable,
) -> f64 {
    (0..m.len())
        .map(|i| match &table[material[i] as usize] {
            Some(sp) => m[i] / rho[i] * 2.0 * j2(&st.s[i]) / (4.0 * sp.shear_modulus),
            None => 0.0,
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::strength::YieldLaw;

    #[test]
    fn radial_return_adds_the_plastic_work_y_deps_over_rho() {
        // S = diag(2a, −a, −a): √(3 J2) = 3a = 300 MPa against Y = 100 MPa, G = 40 GPa:
        // Δε_p = 200 MPa/(3G) and W_p = Y Δε_p/ρ.
        let (y, g, rho) = (100e6, 40e9, 8000.0);
        let mut st = StressFields::<3>::new(vec![1e-3]);
        st.s[0] = Matrix::<3>::from_diagonal(&nalgebra::Vector3::new(200e6, -100e6, -100e6));
        let strength = [Some(StrengthParams {
            shear_modulus: g,
            law: YieldLaw::Plastic {
                y0: y,
                hardening: 0.0,
            },
            melt_temperature: None,
            specific_heat: None,
            taylor_quinney: Some(0.9),
        })];
        let ctx = ReturnCtx {
            material: &[0],
            e: &[0.0],
            rho: &[rho],
            p: &[0.0],
            strength: &strength,
            damage: &[],
        };
        plastic_return(&mut st, &ctx, false);
        assert_eq!(st.plastic_work[0], 0.0, "no accumulation asked");
        st.s[0] = Matrix::<3>::from_diagonal(&nalgebra::Vector3::new(200e6, -100e6, -100e6));
        plastic_return(&mut st, &ctx, true);
        let deps = 200e6 / (3.0 * g);
        assert!((st.eps_p[0] - deps).abs() < 1e-15);
        let wp = y * deps / rho;
        assert!(
            (st.plastic_work[0] - wp).abs() < 1e-12 * wp,
            "{}",
            st.plastic_work[0]
        );
        assert!(((3.0 * j2(&st.s[0])).sqrt() - y).abs() < 1e-6);
    }
}
