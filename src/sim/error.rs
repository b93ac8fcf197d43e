//! Why a run cannot go on ([`SimError`]), and the check of the state after every step.

use super::Simulation;

/// A run that cannot go on.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SimError {
    /// A material's strength constants are unusable.
    #[error("material `{material}`: {message}")]
    Material {
        /// Material name.
        material: String,
        /// What is wrong.
        message: String,
    },
    /// A field became non-finite or a density non-positive.
    #[error("non-physical state at step {step} (t = {time:.6e} s): particle {particle} of material `{material}` has {field} = {value}")]
    NonPhysical {
        /// Step number.
        step: u64,
        /// Simulated time, s.
        time: f64,
        /// Particle id.
        particle: u64,
        /// Material name.
        material: String,
        /// Field name.
        field: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The time step fell below the allowed fraction of its first value.
    #[error("time step collapsed at step {step} (t = {time:.6e} s): dt = {dt:.3e} s < {floor:.3e} s, limited by {criterion} at particle {particle} of material `{material}`")]
    TimestepCollapse {
        /// Step number.
        step: u64,
        /// Simulated time, s.
        time: f64,
        /// The step, s.
        dt: f64,
        /// The floor it fell below, s.
        floor: f64,
        /// Limiting criterion.
        criterion: &'static str,
        /// Limiting particle id.
        particle: u64,
        /// Its material.
        material: String,
    },
}

impl<const D: usize> Simulation<D> {
    pub(super) fn material_name(&self, m: u32) -> String {
        self.materials
            .get(m as usize)
            .map(|m| m.name.clone())
            .unwrap_or_else(|| "-".into())
    }

    /// Stops on the first (lowest slot) particle with a non-finite field or ρ ≤ 0.
    pub(super) fn check_physical(&self) -> Result<(), SimError> {
        let p = &self.particles;
        let bad = (0..p.len()).find_map(|i| {
            let fields: [(&'static str, f64); 4] = [
                ("density", p.rho[i]),
                ("internal_energy", p.e[i]),
                ("pressure", p.p[i]),
                ("smoothing_length", p.h[i]),
            ];
            for (name, v) in fields {
                if !v.is_finite() || (name == "density" && v <= 0.0) {
                    return Some((i, name, v));
                }
            }
            for k in 0..D {
                if !p.x[i][k].is_finite() {
                    return Some((i, "position", p.x[i][k]));
                }
                if !p.v[i][k].is_finite() {
                    return Some((i, "velocity", p.v[i][k]));
                }
            }
            None
        });
        match bad {
            None => Ok(()),
            Some((i, field, value)) => Err(SimError::NonPhysical {
                step: self.step,
                time: self.time,
                particle: p.id[i],
                material: self.material_name(p.material[i]),
                field,
                value,
            }),
        }
    }
}
