//! The conservation ledger of a run with rigid matter (`ledger.csv`, one row per output): mass,
//! linear momentum, angular momentum and energy over every representation of the matter —
//! active SPH particles, rigid bodies (satellite components and frozen fragments) and the
//! particles stored in frozen fragments — so that freeze and wake can be checked to conserve
//! them ([`super::handover`]).
//!
//! Totals, with the double count of woken satellite patches removed (a patch's body keeps its
//! full mass while its particles are SPH, [`super::components`]):
//!
//! ```text
//! M = Σ_sph m + Σ_bodies M_b − M_woken
//! P = Σ_sph m v + Σ_bodies M_b V_b − P_woken
//! L = Σ_sph m (x − X₀) × v + Σ_bodies [M_b (X_b − X₀) × V_b + I_b ω_b] − (L_woken − X₀ × P_woken)
//! E = K_sph + U + K_rigid,trans + K_rigid,rot + W_boundary
//! ```
//!
//! with X₀ the centre of mass of the scene at the ledger's start (angular momentum about a
//! fixed point is conserved as well as about the moving centre of mass, and needs no moving
//! reference), U the internal energy of SPH and frozen particles (which holds the heat moved
//! at freeze), and W the work done on fixed particles. Boundary (fixed) particles are not
//! matter of their own: they are the surface of their body.

use serde::{Deserialize, Serialize};

/// One row of `ledger.csv`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LedgerRow {
    /// Simulated time, s.
    pub time_s: f64,
    /// Active (integrated) SPH particles.
    pub sph_particles: usize,
    /// Particles stored in frozen fragments.
    pub frozen_particles: usize,
    /// Rigid bodies in the world (not retired).
    pub rigid_bodies: usize,
    /// M, kg (per unit length in 2D).
    pub mass_kg: f64,
    /// P, kg m/s (3 components).
    pub momentum: [f64; 3],
    /// L about X₀, kg m²/s (3 components).
    pub angular_momentum: [f64; 3],
    /// Σ ½ m v² of active SPH particles, J.
    pub kinetic_sph_j: f64,
    /// Σ m e of SPH and frozen particles, J.
    pub internal_j: f64,
    /// Deviatoric elastic energy of SPH and frozen particles (a part of `internal_j`), J.
    pub elastic_j: f64,
    /// Σ ½ M V² of the rigid bodies, J.
    pub rigid_translational_j: f64,
    /// Σ ½ ω·Iω of the rigid bodies, J.
    pub rigid_rotational_j: f64,
    /// Kinetic energy turned into heat at freezes so far (in `internal_j`), J.
    pub moved_at_freeze_j: f64,
    /// Kinetic energy the woken particles carried beyond their bodies' so far, J.
    pub moved_at_wake_j: f64,
    /// Work done on fixed particles so far, J.
    pub boundary_work_j: f64,
    /// E = K_sph + U + K_rigid + W_boundary, J.
    pub total_j: f64,
}

impl LedgerRow {
    /// The CSV header.
    pub fn header() -> &'static str {
        "time_s,sph_particles,frozen_particles,rigid_bodies,mass_kg,momentum_x,momentum_y,momentum_z,\
angular_momentum_x,angular_momentum_y,angular_momentum_z,kinetic_sph_j,internal_j,elastic_j,\
rigid_translational_j,rigid_rotational_j,moved_at_freeze_j,moved_at_wake_j,boundary_work_j,total_j"
    }

    /// The row as CSV (shortest round-trip decimal of every float).
    pub fn csv(&self) -> String {
        let mut f: Vec<String> = vec![
            format!("{:e}", self.time_s),
            self.sph_particles.to_string(),
            self.frozen_particles.to_string(),
            self.rigid_bodies.to_string(),
            format!("{:e}", self.mass_kg),
        ];
        f.extend(self.momentum.iter().map(|x| format!("{x:e}")));
        f.extend(self.angular_momentum.iter().map(|x| format!("{x:e}")));
        for x in [
            self.kinetic_sph_j,
            self.internal_j,
            self.elastic_j,
            self.rigid_translational_j,
            self.rigid_rotational_j,
            self.moved_at_freeze_j,
            self.moved_at_wake_j,
            self.boundary_work_j,
            self.total_j,
        ] {
            f.push(format!("{x:e}"));
        }
        f.join(",")
    }
}

/// The whole ledger as CSV text.
pub fn ledger_csv(rows: &[LedgerRow]) -> String {
    let mut s = String::from(LedgerRow::header());
    s.push('\n');
    for r in rows {
        s.push_str(&r.csv());
        s.push('\n');
    }
    s
}

/// The largest relative drift of each conserved total over a ledger (`summary.json`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LedgerDrift {
    /// max |M − M₀| / M₀.
    pub mass: f64,
    /// max |P − P₀| / scale, scale = max(|P₀|, Σ m |v| at the start).
    pub momentum: f64,
    /// max |L − L₀| / scale, scale = max(|L₀|, Σ m |x − X₀| |v| at the start).
    pub angular_momentum: f64,
    /// max |E − E₀| / |E₀|.
    pub energy: f64,
}

fn norm(v: &[f64; 3]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn diff(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    norm(&[a[0] - b[0], a[1] - b[1], a[2] - b[2]])
}

/// Drifts of `rows` against the first, with the momentum scales of the start (`p_scale` =
/// Σ m |v|, `l_scale` = Σ m |x − X₀| |v|, so that a scene at rest in its centre-of-mass frame
/// still has a meaningful scale).
pub fn drift(rows: &[LedgerRow], p_scale: f64, l_scale: f64) -> LedgerDrift {
    let Some(first) = rows.first() else {
        return LedgerDrift::default();
    };
    let rel = |d: f64, s: f64| if s > 0.0 { d / s } else { d };
    let ps = norm(&first.momentum).max(p_scale);
    let ls = norm(&first.angular_momentum).max(l_scale);
    let mut out = LedgerDrift::default();
    for r in rows {
        out.mass = out
            .mass
            .max(rel((r.mass_kg - first.mass_kg).abs(), first.mass_kg));
        out.momentum = out
            .momentum
            .max(rel(diff(&r.momentum, &first.momentum), ps));
        out.angular_momentum = out
            .angular_momentum
            .max(rel(diff(&r.angular_momentum, &first.angular_momentum), ls));
        out.energy = out
            .energy
            .max(rel((r.total_j - first.total_j).abs(), first.total_j.abs()));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_has_one_field_per_header_column() {
        let r = LedgerRow {
            time_s: 1e-6,
            mass_kg: 2.0,
            ..Default::default()
        };
        assert_eq!(
            r.csv().split(',').count(),
            LedgerRow::header().split(',').count()
        );
        let text = ledger_csv(&[r.clone(), r]);
        assert_eq!(text.lines().count(), 3);
    }

    #[test]
    fn drift_is_relative_to_the_start() {
        let a = LedgerRow {
            mass_kg: 2.0,
            momentum: [1.0, 0.0, 0.0],
            total_j: 10.0,
            ..Default::default()
        };
        let mut b = a.clone();
        b.mass_kg = 2.002;
        b.momentum = [1.0, 0.01, 0.0];
        b.total_j = 9.0;
        let d = drift(&[a, b], 0.5, 0.0);
        assert!((d.mass - 1e-3).abs() < 1e-12);
        assert!((d.momentum - 0.01).abs() < 1e-12);
        assert!((d.energy - 0.1).abs() < 1e-12);
    }
}
