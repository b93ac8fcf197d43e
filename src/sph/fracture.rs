//! Tensile fracture of solids by the Grady–Kipp / Benz–Asphaug model (physics and references
//! in `material::damage::grady_kipp`): the particle side, seeding flaws once and growing
//! damage each step from the largest principal tensile strain.

use super::solid::symmetric_eigen;
use super::stress::{s_zz, DamageTable, Matrix, StrengthTable, StressFields};
use super::PAR_MIN_LEN;
use crate::material::damage::{Damage, FlawSet};
use rayon::prelude::*;

/// True when some material of `table` has a Grady–Kipp model.
pub fn needs_flaws(table: &DamageTable) -> bool {
    table
        .iter()
        .any(|d| matches!(d, Some(Damage::GradyKipp(_))))
}

/// Flaws for every particle of a Grady–Kipp material, dealt per material in particle-id order
/// over the particles' volumes m/ρ; particles of other materials hold none. `stream` separates
/// independent draws of one deck (0 for the particles of the deck; matter added later, such as
/// a woken patch, draws its own).
pub fn seed_flaws(
    ids: &[u64],
    material: &[u32],
    volume: &[f64],
    table: &DamageTable,
    stream: u64,
) -> FlawSet {
    let n = ids.len();
    let mut set = FlawSet {
        count: vec![0; n],
        eps_min: vec![f64::INFINITY; n],
        eps_max: vec![f64::INFINITY; n],
    };
    for (mat, d) in table.iter().enumerate() {
        let Some(Damage::GradyKipp(gk)) = d else {
            continue;
        };
        let mut members: Vec<usize> = (0..n).filter(|&i| material[i] as usize == mat).collect();
        members.sort_by_key(|&i| ids[i]);
        let vols: Vec<f64> = members.iter().map(|&i| volume[i]).collect();
        let local = gk.seed_flaws(&vols, stream.wrapping_mul(1 << 16).wrapping_add(mat as u64));
        for (k, &i) in members.iter().enumerate() {
            set.count[i] = local.count[k];
            set.eps_min[i] = local.eps_min[k];
            set.eps_max[i] = local.eps_max[k];
        }
    }
    set
}

/// Largest principal value of the Cauchy stress −p I + S, including the out-of-plane normal
/// stress of plane strain (2D) and uniaxial strain (1D).
pub fn max_principal_stress<const D: usize>(p: f64, s: &Matrix<D>) -> f64 {
    let sigma = s - Matrix::<D>::identity() * p;
    let in_plane = match D {
        1 => sigma[(0, 0)],
        2 => {
            let (a, b, c) = (sigma[(0, 0)], sigma[(1, 1)], sigma[(0, 1)]);
            0.5 * (a + b) + (0.25 * (a - b) * (a - b) + c * c).sqrt()
        }
        _ => symmetric_eigen(sigma).0.max(),
    };
    if D < 3 {
        in_plane.max(s_zz(s) - p)
    } else {
        in_plane
    }
}

/// What damage growth reads besides the stress fields.
pub struct FractureCtx<'a> {
    /// Material index per particle.
    pub material: &'a [u32],
    /// Pressure, Pa.
    pub p: &'a [f64],
    /// Longitudinal sound speed (bulk and shear), m/s.
    pub c: &'a [f64],
    /// Density, kg/m³.
    pub rho: &'a [f64],
    /// Smoothing length, m (the crack-growth length R_s).
    pub h: &'a [f64],
    /// Strength constants per material (the shear modulus for Young's modulus).
    pub strength: &'a StrengthTable,
    /// Damage models per material.
    pub damage: &'a DamageTable,
}

/// Grows the Grady–Kipp damage of every particle over a step `dt`: tensile strain
/// ε = σ₁ / E with E = 9 K G / (3 K + G), K = ρ c_l² − 4G/3, against the particle's flaws.
pub fn grow_damage<const D: usize>(st: &mut StressFields<D>, ctx: &FractureCtx, dt: f64) {
    let Some(flaws) = st.flaws.as_ref() else {
        return;
    };
    let s = &st.s;
    st.damage
        .par_iter_mut()
        .enumerate()
        .with_min_len(PAR_MIN_LEN)
        .for_each(|(i, dmg)| {
            let mat = ctx.material[i] as usize;
            let (Some(Some(Damage::GradyKipp(gk))), Some(Some(sp))) =
                (ctx.damage.get(mat), ctx.strength.get(mat))
            else {
                return;
            };
            let sigma1 = max_principal_stress(ctx.p[i], &s[i]);
            if !(sigma1 > 0.0) {
                return;
            }
            let g = sp.shear_modulus;
            let k = (ctx.rho[i] * ctx.c[i] * ctx.c[i] - 4.0 * g / 3.0).max(g);
            let young = 9.0 * k * g / (3.0 * k + g);
            let eps = sigma1 / young;
            let n = flaws.count[i];
            let active = gk.active_flaws(eps, n, flaws.eps_min[i], flaws.eps_max[i]);
            *dmg = gk.grow(*dmg, active, n, ctx.c[i], ctx.h[i], dt);
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn principal_stress_includes_the_out_of_plane_component() {
        // 2D: S = diag(−2, −2) → S_zz = 4; p = 1 → σ = diag(−3, −3, 3).
        let s = Matrix::<2>::from_diagonal(&nalgebra::Vector2::new(-2.0, -2.0));
        assert_eq!(max_principal_stress::<2>(1.0, &s), 3.0);
        // Shear only: σ₁ = |τ| − p.
        let s = Matrix::<2>::new(0.0, 5.0, 5.0, 0.0);
        assert!((max_principal_stress::<2>(1.0, &s) - 4.0).abs() < 1e-12);
        let s = Matrix::<3>::new(0.0, 2.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        assert!((max_principal_stress::<3>(-1.0, &s) - 3.0).abs() < 1e-9);
    }
}
