//! The physics of the SPH step beyond hydrodynamics, as packages with hooks at the step's
//! stages ([`Physics`]): **strength** ([`Strength`]: the shear modulus in the signal speed
//! before the pair forces, the deviatoric stress rates (Jaumann) after them, the radial return
//! after the drift and after the second kick; [`crate::sph::stress`]) and **damage**
//! ([`Damage`]: Grady–Kipp tensile damage grown over the particles' flaws after the second
//! kick; [`crate::sph::fracture`]). The pair loops themselves are the hydrodynamics'
//! (the solid loop when the particles carry stress fields, [`crate::sph::solid`]). A simulation
//! holds the packages its materials need ([`packages`]): a fluid scene holds none and runs none
//! of their stages.

use super::SimError;
use crate::material::damage::Damage as DamageModel;
use crate::material::strength::StrengthParams;
use crate::material::Material;
use crate::sph::fracture::{self, FractureCtx};
use crate::sph::stress::{self, ReturnCtx, StressFields};
use crate::sph::Particles;

/// The material constants the packages read, per material.
#[derive(Clone, Debug, Default)]
pub struct Models {
    /// Strength constants (`None` for a fluid); empty when no material has strength.
    pub strength: Vec<Option<StrengthParams>>,
    /// Damage constants; empty when no material has a damage model.
    pub damage: Vec<Option<DamageModel>>,
}

/// A package of the SPH step (module doc): hooks at its stages, each a no-op by default.
pub trait Physics<const D: usize>: std::fmt::Debug + Sync {
    /// The package's name (`strength`, `damage`).
    fn name(&self) -> &'static str;

    /// After the drift (the predicted state).
    fn after_drift(&self, _p: &mut Particles<D>, _m: &Models) {}

    /// After the equation of state, before the pair forces.
    fn before_forces(&self, _p: &mut Particles<D>, _m: &Models) {}

    /// After the pair forces.
    fn after_forces(&self, _p: &mut Particles<D>, _m: &Models) {}

    /// After the second kick of a step of `dt`.
    fn after_kick(&self, _p: &mut Particles<D>, _m: &Models, _dt: f64) {}
}

/// Strength (module doc).
#[derive(Clone, Copy, Debug)]
pub struct Strength;

/// Tensile damage (module doc).
#[derive(Clone, Copy, Debug)]
pub struct Damage;

impl<const D: usize> Physics<D> for Strength {
    fn name(&self) -> &'static str {
        "strength"
    }

    fn after_drift(&self, p: &mut Particles<D>, m: &Models) {
        radial_return(p, m, false);
    }

    fn before_forces(&self, p: &mut Particles<D>, m: &Models) {
        stress::add_shear_to_sound_speed(&mut p.c, &p.rho, &p.material, &m.strength);
    }

    fn after_forces(&self, p: &mut Particles<D>, m: &Models) {
        if let Some(st) = p.stress.as_mut() {
            stress::update_stress_rates(st, &p.material, &m.strength);
        }
    }

    fn after_kick(&self, p: &mut Particles<D>, m: &Models, _dt: f64) {
        radial_return(p, m, true);
    }
}

impl<const D: usize> Physics<D> for Damage {
    fn name(&self) -> &'static str {
        "damage"
    }

    /// Grady–Kipp tensile damage over the step just taken (no-op without flaws).
    fn after_kick(&self, p: &mut Particles<D>, m: &Models, dt: f64) {
        if let Some(st) = p.stress.as_mut() {
            let ctx = FractureCtx {
                material: &p.material,
                p: &p.p,
                c: &p.c,
                rho: &p.rho,
                h: &p.h,
                strength: &m.strength,
                damage: &m.damage,
            };
            fracture::grow_damage(st, &ctx, dt);
        }
    }
}

/// Radial return of the deviatoric stress; `accumulate` after the second kick (plastic strain
/// and ductile damage grow then).
fn radial_return<const D: usize>(p: &mut Particles<D>, m: &Models, accumulate: bool) {
    if let Some(st) = p.stress.as_mut() {
        let ctx = ReturnCtx {
            material: &p.material,
            e: &p.e,
            rho: &p.rho,
            p: &p.p,
            strength: &m.strength,
            damage: &m.damage,
        };
        stress::plastic_return(st, &ctx, accumulate);
    }
}

/// The packages a simulation with these models runs, in hook order: strength when a material
/// has it, then damage when a material has a damage model too (damage acts on the stress).
pub fn packages<const D: usize>(m: &Models) -> Vec<&'static dyn Physics<D>> {
    let mut list: Vec<&'static dyn Physics<D>> = Vec::new();
    if !m.strength.is_empty() {
        list.push(&Strength);
        if !m.damage.is_empty() {
            list.push(&Damage);
        }
    }
    list
}

impl Models {
    /// Resolves the strength and damage constants of `materials` and gives `particles` the
    /// fields they need: stress fields when a material has strength (none otherwise), with
    /// their flaws seeded when a damage model needs them and the particles have none yet.
    pub fn resolve<const D: usize>(
        materials: &[Material],
        particles: &mut Particles<D>,
    ) -> Result<Models, SimError> {
        let bad = |m: &Material, e: String| SimError::Material {
            material: m.name.clone(),
            message: e,
        };
        let mut strength = Vec::new();
        for m in materials {
            strength.push(match &m.strength {
                Some(s) => Some(s.resolve(m).map_err(|e| bad(m, e.to_string()))?),
                None => None,
            });
        }
        let mut damage = Vec::new();
        for m in materials {
            damage.push(match &m.damage {
                Some(d) => Some(d.resolve(m).map_err(|e| bad(m, e.to_string()))?),
                None => None,
            });
        }
        if damage.iter().all(Option::is_none) {
            damage.clear();
        }
        if strength.iter().all(Option::is_none) {
            strength.clear();
            particles.stress = None;
            return Ok(Models { strength, damage });
        }
        if particles.stress.is_none() {
            let spacing = (0..particles.len())
                .map(|i| {
                    let rho0 = materials[particles.material[i] as usize].rho0;
                    (particles.m[i] / rho0).powf(1.0 / D as f64)
                })
                .collect();
            particles.stress = Some(StressFields::new(spacing));
        }
        let unseeded = particles
            .stress
            .as_ref()
            .is_some_and(|st| st.flaws.is_none());
        if unseeded && fracture::needs_flaws(&damage) {
            let p = &*particles;
            let volume: Vec<f64> = (0..p.len()).map(|i| p.m[i] / p.rho[i]).collect();
            let flaws = fracture::seed_flaws(&p.id, &p.material, &volume, &damage, 0);
            if let Some(st) = particles.stress.as_mut() {
                st.flaws = Some(flaws);
            }
        }
        Ok(Models { strength, damage })
    }
}
