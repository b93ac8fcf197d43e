//! Artificial conductivity (Price 2008, J. Comput. Phys. 227, 10040, eq. 28; the signal speed
//! of his eq. 29 for problems without gravity).
//!
//! de_i/dt ∋ Σ_j m_j α_u v_sig,ij (e_i − e_j) / ρ̄_ij · x̂_ij·∇_i W_ij, with
//! v_sig,ij = √(|p_i − p_j| / ρ̄_ij) and ρ̄_ij = (ρ_i + ρ_j)/2. Since x̂_ij·∇_i W_ij ≤ 0 the term
//! carries heat from the hotter to the colder particle; it is antisymmetric in i ↔ j after the
//! weights m_i, m_j, so it conserves total energy exactly. The signal speed vanishes where the
//! pressure is smooth, so it acts at contact discontinuities and at the spike of excess heat
//! that a shock leaves at a wall ("wall heating", Noh 1987), and not in a pressure equilibrium.
//! Fluid loop only ([`super::equations::forces`] and the wall ghosts of fluids).

use serde::{Deserialize, Serialize};

/// `[sph.conductivity]`: present = on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Conductivity {
    /// α_u; default 1.0 (Price 2008).
    #[serde(default = "default_alpha")]
    pub alpha: f64,
}

fn default_alpha() -> f64 {
    1.0
}

impl Default for Conductivity {
    fn default() -> Self {
        Conductivity {
            alpha: default_alpha(),
        }
    }
}

impl Conductivity {
    /// The pair's de_i/dt per unit m_j: α_u v_sig (e_i − e_j)/ρ̄ · dW/dr (dW/dr = x̂_ij·∇_i W_ij).
    #[inline(always)]
    pub fn de(&self, de: f64, dp: f64, rho_mean: f64, dw_dr: f64) -> f64 {
        let v_sig = (dp.abs() / rho_mean).sqrt();
        self.alpha * v_sig * de / rho_mean * dw_dr
    }
}
