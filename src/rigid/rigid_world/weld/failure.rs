//! Joint failure under impact loads: a joint breaks on the load its fasteners feel over their
//! response time, not on the instantaneous force of a µs pulse.
//!
//! **Why.** A weld is exactly rigid, so the step load of a joint (Newton–Euler on the parts
//! beyond it, [`super`]) is the force that would give those parts their whole Δv within one
//! SPH step: a 1 µs pulse of 10⁻² N s reads 10⁴ N and broke 5 kN mounts in the generic
//! satellite run, though a real bracket deflects, rings and passes such an impulse on with a
//! peak force of order I/τ, τ its structural response time. The fasteners see the force
//! low-pass filtered over τ.
//!
//! **Criterion.** Each joint carries the force and torque of every step (joint axes, so that a
//! steady load on a spinning body is steady), filtered with a first-order low pass of time
//! constant τ (the joint's `response_time`):
//!
//!   F̄(t) = (1/τ) ∫ F(t') e^{−(t−t')/τ} dt',
//!
//! advanced exactly for a force constant over each step: F̄ ← a F̄ + (1 − a) F, a = e^{−dt/τ}.
//! The joint breaks when |F̄| exceeds its force threshold F_max (or the filtered torque its
//! torque threshold). So
//! - a quasi-static load (varying slowly on τ) has F̄ = F: it breaks at the threshold (a ramp
//!   of rate k at F_max + k τ, a lag of τ);
//! - a pulse much shorter than τ with impulse I gives F̄ = I/τ: it breaks when I exceeds the
//!   breaking impulse F_max τ, whatever its peak force;
//! - τ = 0 is the instantaneous criterion (F̄ = the step's force).
//!
//! This is the impulsive limit of the shock response of a single-degree-of-freedom mount of
//! natural period T (peak spring force I ω for a pulse short on T; Harris' Shock and Vibration
//! Handbook, ch. 8), with τ = T/(2π). The default τ ([`DEFAULT_RESPONSE_TIME`]) is that of a
//! 160 Hz mount (T ≈ 6 ms), within the 100–1000 Hz of satellite component modes: an
//! engineering estimate, to be set per joint where a mount's frequency is known.

use super::super::RigidWorld;
use crate::rigid::{JointId, JointKind, RigidError};
use nalgebra::Vector3;

/// Default response time τ of a satellite joint, s: a 160 Hz mount, τ = T/(2π) (module doc).
pub const DEFAULT_RESPONSE_TIME: f64 = 1.0e-3;

/// A joint's filtered load (joint axes): force N, torque N m.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub(in crate::rigid) struct Filtered {
    force: Vector3<f64>,
    torque: Vector3<f64>,
}

impl Filtered {
    /// Advances over a step of length `dt` that carried the mean force `f` and torque `t`,
    /// with time constant `tau` (0: the step's own load).
    pub(in crate::rigid) fn advance(
        &mut self,
        f: Vector3<f64>,
        t: Vector3<f64>,
        dt: f64,
        tau: f64,
    ) {
        let a = if tau > 0.0 { (-dt / tau).exp() } else { 0.0 };
        self.force = self.force * a + f * (1.0 - a);
        self.torque = self.torque * a + t * (1.0 - a);
    }

    /// |F̄| N and |T̄| N m.
    pub(in crate::rigid) fn magnitudes(&self) -> (f64, f64) {
        (self.force.norm(), self.torque.norm())
    }
}

impl RigidWorld {
    /// Sets a joint's response time τ, s (≥ 0; 0 breaks on the step's force): the time
    /// constant of the low pass its break thresholds apply to (module doc).
    pub fn set_joint_response_time(&mut self, id: JointId, tau: f64) -> Result<(), RigidError> {
        let Some(j) = self.joints.get_mut(id.0) else {
            return Err(RigidError::InvalidJoint {
                name: format!("joint #{}", id.0),
                why: "no such joint".into(),
            });
        };
        if !(tau >= 0.0 && tau.is_finite()) {
            return Err(RigidError::InvalidJoint {
                name: j.name.clone(),
                why: format!("response time {tau} s is not a finite time >= 0"),
            });
        }
        j.response_time = tau;
        Ok(())
    }

    /// A joint's response time τ, s (`None`: no such joint).
    pub fn joint_response_time(&self, id: JointId) -> Option<f64> {
        self.joints.get(id.0).map(|j| j.response_time)
    }

    /// The filtered load (force N, torque N m) a joint's thresholds apply to: its step loads
    /// low-pass filtered over its response time (module doc). `None` once broken.
    pub fn joint_effective_load(&self, id: JointId) -> Option<(f64, f64)> {
        let j = self.joints.get(id.0)?;
        j.intact.then(|| j.effective.magnitudes())
    }

    /// Feeds the step loads of the revolute joints (rapier's last-substep impulses, joint
    /// axes) to their filters; the fixed joints' are fed where their loads are computed.
    pub(in crate::rigid) fn filter_revolute_loads(&mut self, dt: f64) {
        let substep = dt / self.params.num_solver_iterations as f64;
        for j in &mut self.joints {
            if !j.intact || j.kind == JointKind::Fixed {
                continue;
            }
            let Some(imp) = j.handle.and_then(|h| self.impulse_joints.get(h)) else {
                continue;
            };
            let i = imp.impulses;
            let f = Vector3::new(i[0], i[1], i[2]) / substep;
            let t = Vector3::new(i[3], i[4], i[5]) / substep;
            j.effective.advance(f, t, dt, j.response_time);
        }
    }
}

#[cfg(test)]
mod tests;
