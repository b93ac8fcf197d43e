//! The deck's scalar sections checked before anything is built: `[simulation]`, `[sph]`,
//! `[[sources]]` and the combinations of keys that the solver refuses.

use super::err;
use crate::deck::schema::{SimulationSection as Simulation, Source, SphSection as Sph};
use crate::deck::DeckError;
use crate::material::Material;
use std::path::Path;

/// `Ok` when `ok`, else the error naming `key`, what was expected and what was found.
fn require(file: &Path, ok: bool, key: &str, expected: &str, found: f64) -> Result<(), DeckError> {
    if ok {
        Ok(())
    } else {
        Err(err(file, key, expected, found))
    }
}

/// `[simulation]`: the dimension and the time-step factors.
pub(super) fn check_simulation(file: &Path, sim: &Simulation) -> Result<(), DeckError> {
    if !(1..=3).contains(&sim.dimension) {
        return Err(err(
            file,
            "simulation.dimension",
            "1, 2 or 3",
            sim.dimension,
        ));
    }
    let checks = [
        (
            sim.end_time > 0.0,
            "simulation.end_time",
            "a positive time",
            sim.end_time,
        ),
        (
            sim.cfl > 0.0 && sim.cfl <= 1.0,
            "simulation.cfl",
            "a number in (0, 1]",
            sim.cfl,
        ),
        (
            sim.acceleration_factor > 0.0 && sim.acceleration_factor <= 1.0,
            "simulation.acceleration_factor",
            "a number in (0, 1]",
            sim.acceleration_factor,
        ),
        (
            sim.viscosity_dt_coefficient > 0.0 && sim.viscosity_dt_coefficient <= 10.0,
            "simulation.viscosity_dt_coefficient",
            "a number in (0, 10]",
            sim.viscosity_dt_coefficient,
        ),
        (
            sim.max_dt_growth >= 1.0,
            "simulation.max_dt_growth",
            "a number ≥ 1",
            sim.max_dt_growth,
        ),
    ];
    for (ok, key, expected, found) in checks {
        require(file, ok, key, expected, found)?;
    }
    Ok(())
}

/// `[sph]`: the smoothing length, the viscosity and its switches, the conductivity.
pub(super) fn check_sph(file: &Path, sph: &Sph) -> Result<(), DeckError> {
    if let Some(h) = sph.h {
        require(file, h > 0.0, "sph.h", "a positive length", h)?;
    }
    require(
        file,
        sph.h_over_dx > 0.5 && sph.h_over_dx <= 4.0,
        "sph.h_over_dx",
        "a ratio in (0.5, 4]",
        sph.h_over_dx,
    )?;
    let v = &sph.viscosity;
    if !(v.alpha >= 0.0 && v.beta >= 0.0 && v.eta2 > 0.0) {
        return Err(err(
            file,
            "sph.viscosity",
            "alpha ≥ 0, beta ≥ 0, eta2 > 0",
            format!("alpha = {}, beta = {}, eta2 = {}", v.alpha, v.beta, v.eta2),
        ));
    }
    if let Some(td) = &v.time_dependent {
        require(
            file,
            td.alpha_min >= 0.0 && td.alpha_min <= v.alpha,
            "sph.viscosity.time_dependent.alpha_min",
            "a number in [0, sph.viscosity.alpha]",
            td.alpha_min,
        )?;
        require(
            file,
            td.decay > 0.0 && td.decay.is_finite(),
            "sph.viscosity.time_dependent.decay",
            "a number > 0",
            td.decay,
        )?;
    }
    if let Some(k) = &sph.conductivity {
        require(
            file,
            k.alpha >= 0.0 && k.alpha.is_finite(),
            "sph.conductivity.alpha",
            "a number ≥ 0",
            k.alpha,
        )?;
    }
    Ok(())
}

/// `[sph.artificial_stress]` (Monaghan 2000): 0 < ε < 1 and n > 0.
pub(super) fn check_artificial_stress(file: &Path, sph: &Sph) -> Result<(), DeckError> {
    if let Some(a) = &sph.artificial_stress {
        if !(a.epsilon > 0.0 && a.epsilon < 1.0 && a.n > 0.0) {
            return Err(err(
                file,
                "sph.artificial_stress",
                "0 < epsilon < 1 and n > 0",
                format!("epsilon = {}, n = {}", a.epsilon, a.n),
            ));
        }
    }
    Ok(())
}

/// `[[sources]]`: a point energy source has D coordinates, a non-negative energy and, if
/// given, a positive radius.
pub(super) fn check_sources(file: &Path, sources: &[Source], dim: usize) -> Result<(), DeckError> {
    for (s, source) in sources.iter().enumerate() {
        let Source::PointEnergy {
            position,
            energy,
            radius,
        } = source;
        if position.len() != dim {
            return Err(err(
                file,
                format!("sources[{s}].position"),
                &format!("{dim} coordinates"),
                position.len(),
            ));
        }
        require(
            file,
            *energy >= 0.0,
            &format!("sources[{s}].energy"),
            "a non-negative energy",
            *energy,
        )?;
        if let Some(r) = radius {
            require(
                file,
                *r > 0.0,
                &format!("sources[{s}].radius"),
                "a positive length",
                *r,
            )?;
        }
    }
    Ok(())
}

/// `sph.compatible_energy` is built for fluids only (Owen 2014's pairwise work of the pressure
/// and viscous forces): a material with strength refuses it.
pub(super) fn check_compatible_energy(
    file: &Path,
    sph: &Sph,
    materials: &[Material],
) -> Result<(), DeckError> {
    if sph.compatible_energy {
        if let Some(m) = materials.iter().find(|m| m.strength.is_some()) {
            return Err(err(
                file,
                "sph.compatible_energy",
                "false in a scene with strength (compatible energy is built for fluids only)",
                format!("true, with material {:?} that has strength", m.name),
            ));
        }
    }
    Ok(())
}

/// `sph.fluid_gradient = "corrected"` is the fluid loop's (`sph::gradient`): a material with
/// strength refuses it (solids have `sph.corrected_gradient`).
pub(super) fn check_fluid_gradient(
    file: &Path,
    sph: &Sph,
    materials: &[Material],
) -> Result<(), DeckError> {
    if sph.fluid_gradient == crate::sph::gradient::FluidGradient::Corrected {
        if let Some(m) = materials.iter().find(|m| m.strength.is_some()) {
            return Err(err(
                file,
                "sph.fluid_gradient",
                "\"kernel\" in a scene with strength (the corrected gradient is the fluid \
                 loop's; solids have sph.corrected_gradient)",
                format!(
                    "\"corrected\", with material {:?} that has strength",
                    m.name
                ),
            ));
        }
    }
    Ok(())
}
