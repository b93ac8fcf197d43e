//! [`RigidSide`]: the rigid-side package of a step ([`crate::sim::Package`]). It owns the
//! rapier world with the satellite's dormant components and the boundary rings
//! ([`super::Bodies`]; a scene without a satellite makes its world at the first freeze) and the
//! frozen store, and hands debris between SPH and rigid bodies both ways (`docs/architecture.md`
//! § Freeze and wake, Time).
//!
//! **Freeze** (SPH → rigid), checked every `check_every` SPH steps on groups of particles:
//! the connected components of `r_ij < h_i + h_j + margin + (|v_i − v̄| + |v_j − v̄|)·T`
//! ([`super::fragments::groups_within`]; v̄ the mean velocity, T = (check_every +
//! lookahead_steps) SPH steps), so that no particle of other matter lies within 2h + margin
//! of a group nor can reach that distance within the look-ahead. (A group is a fragment of
//! [`super::fragments`] with what is too close to tell apart from it: two pieces drifting
//! side by side freeze together or not at all.) A group freezes when, for `dwell` seconds in
//! a row (same smallest particle id, same particle count),
//! 1. it holds no fixed particle and at least `min_particles`;
//! 2. it is isolated, as above;
//! 3. no rigid body is predicted within two kernel supports of its collider within T
//!    ([`super::toi`]) at a closing speed at or above its wake speed (a slower meeting is a
//!    rapier contact, as in the wake rule);
//! 4. its velocity field is rigid: rms|v − (V + ω × r)| ≤ rigid_tolerance·|V| + rigid_floor;
//!    or 4′, it is bound: its rms radius has not grown by a mean spacing Δ̄ over a window
//!    max(dwell, Δ̄ / (rigid_tolerance·|V|)), the time a spread at the relative tolerance
//!    would take to grow it by one spacing (two particles of a tensile-instability pair
//!    orbiting each other at 1 km/s are never rigid, but they do not spread).
//!
//! 4″. A group in exact equilibrium (every particle at the same velocity, bit for bit, with no
//!    acceleration, work, compression or stress rate: a target standing at rest in its initial
//!    state) freezes at its first check, without the dwell: it has no transient to wait out,
//!    and rules 2 and 3 still guard its surroundings.
//!
//! 5. A group holding fixed particles freezes only when they are all boundary rings of live
//!    bodies (a woken satellite patch, or the patch of a frozen fragment) and the group, rings
//!    included, moves rigidly for the dwell time — every particle, not the rms, within rule
//!    4's tolerance (a few particles struck in a large patch barely move an rms): its active
//!    particles freeze into a
//!    body welded by fixed joints to the rings' bodies (`attached_freeze`; the weld's
//!    inelastic merge, within the tolerance, is heat), the rings stay in the solver, and the
//!    pending half impulse of the last step of the patch and the rings goes to the holders
//!    through the rings. A quiet holed wall is rigid again, so the debris flight behind it
//!    takes rigid-only steps; the patch wakes whole when matter comes back at it.
//!
//! 5′. Loose debris passing a held patch is no part of it: a free particle that departs from
//!    the group's rigid fit beyond the tolerance and is linked (as fragments link,
//!    [`super::fragments`]) to no particle that does not depart is left out of rule 5's test
//!    and stays in SPH when the patch freezes; the patch's particles within one kernel support
//!    of it stay in the solver as a ring of the patch's body, so it keeps meeting matter there
//!    and its forces reach the body as impulses (`loose.rs`). Not while a loose particle would
//!    wake the patch at once by the wake rule below (within two kernel supports of its
//!    collider within the look-ahead, closing at its wake speed): the patch waits.
//!
//! Its mass properties and momenta come from its particles ([`super::freeze`]), given to
//! rapier explicitly; its particles leave the solver with every field
//! ([`super::frozen::FrozenFragment`]); the non-rigid kinetic energy becomes their heat.
//!
//! **Wake** (rigid → SPH), checked every step: a frozen fragment wakes when active SPH matter
//! is predicted to touch it ([`super::wake::predict`], horizon `lookahead_steps` SPH steps) or
//! another body is predicted within two kernel supports within the look-ahead of either, at a
//! normal closing speed of at least its wake speed (deck `wake_speed`, default the smallest
//! Y/(ρ0 c0) of its materials, 0 for a fluid). A frozen partner wakes with it; a dormant
//! satellite component then wakes by its own rule when the woken debris reaches it. Slower
//! contacts stay rigid (rapier), so slow debris bouncing about costs no SPH step.
//!
//! **Patches.** With `wake_radius`, a frozen fragment that wakes with a contact point (a
//! large target: a plate the debris reaches) brings back only its particles within that radius
//! of the point, when they are fewer than half of it (`RigidSide::wake_patch`). The rest
//! freezes again at once, each connected piece its own body (mass properties from its
//! particles, velocities from the woken field: mass, momentum and angular momentum pass to
//! round-off), and the stored particles within one kernel support 2h of active matter are
//! copied into the solver as `fixed` boundary particles moving with their piece
//! ([`super::boundary`]): the patch stays attached, and the forces it exerts on the rings are
//! the pieces' impulses. A piece wakes again (its rings are dropped first) when matter closes
//! on it faster than its wake speed, a patch about that contact in turn: the SPH region grows
//! where the plate is struck or its patch pushes. Ring copies are counted once, in the store
//! ([`RigidSide::ring_copies`]); a quiet patch freezes onto its pieces again by rule 5.
//!
//! **Event-driven time.** With no active SPH particle, the rigid world alone advances, in steps
//! bounded by the next output, the earliest predicted wake (less its guard, the look-ahead
//! at the step the woken particles will take), slow contacts, and rotation: in 3D
//! `max_rotation` per step (a tumbling body's attitude update is accurate to O((ω dt)²)); in
//! 2D and 3D a swing of each body's extremities (ω R dt, R its extent from its centre of mass)
//! of at most its particles' h, since the predictions cast shapes without their rotation. In
//! 2D rotation about z is exact, so a small spinning fragment no longer sets the pace: debris
//! crossing a metre of void costs a few rigid steps.

use super::bodies::{Bodies, CouplingState};
use super::components::Components;
use super::error::CouplingError;
use super::fragments::groups_within;
use super::freeze::{fit_rigid, fragment_collider, pad, RigidFit};
use super::frozen::FrozenFragment;
use super::handover::{EventKind, HandoverEvent, HandoverOptions, HandoverState, HandoverStats};
use super::toi::nearest_hit;
use super::wake::{predict, ArrivalRule, Candidates, RigidMotion};
use crate::rigid::{BodyDesc, BodyId, BodyKind, ColliderDesc, RigidOptions, RigidWorld};
use crate::sim::{RigidCriterion, SimError, Simulation};
use crate::sph::{Particles, Vector};
pub use final_field::NotFinal;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

mod accounting;
mod final_field;
mod freezing;
mod loose;
mod package;
mod rigid_time;
mod waking;

/// The rigid side of a scene (module doc).
pub struct RigidSide<const D: usize> {
    /// The handover's settings; `None` when the scene only has a satellite (no freezing).
    pub options: Option<HandoverOptions>,
    /// The rigid world with its rings and the satellite's components, if any (made at the
    /// first freeze otherwise).
    pub bodies: Option<Bodies>,
    /// The frozen store and everything else of the handover that a checkpoint carries.
    pub state: HandoverState<D>,
    /// Default wake speed per material (Y/(ρ0 c0), 0 without yield).
    material_wake: Vec<f64>,
    /// The pair of bodies that kept the field from being final at the last
    /// [`final_field`](Self::final_field) (tried first; a cache, not state: no checkpoint
    /// carries it).
    last_meeting: Option<(usize, usize)>,
    /// Particles in the solver when the step under way began, before any wake (counted in
    /// `HandoverStats::sph_particle_steps`).
    stepped: u64,
}

impl<const D: usize> RigidSide<D> {
    /// The rigid side of a scene: `options` from its `[handover]` (None: satellite only),
    /// `bodies` from its `[satellite]`; the ledger starts from `sim` now.
    pub fn new(
        options: Option<HandoverOptions>,
        bodies: Option<Bodies>,
        sim: &Simulation<D>,
    ) -> Self {
        let material_wake = sim
            .materials
            .iter()
            .map(|m| super::wake::yield_wake_speed(m).unwrap_or(0.0))
            .collect();
        let mut bodies = bodies;
        if let (Some(c), Some(_)) = (bodies.as_mut(), options) {
            c.world.set_prediction_distance(prediction_distance(sim));
        }
        let mut h = RigidSide {
            options,
            bodies,
            state: HandoverState {
                frozen: Vec::new(),
                events: Vec::new(),
                stats: HandoverStats::default(),
                ledger: Vec::new(),
                origin: [0.0; 3],
                scales: (0.0, 0.0),
                dwell: BTreeMap::new(),
                bound: BTreeMap::new(),
                since_check: 0,
                frozen_count: 0,
            },
            material_wake,
            last_meeting: None,
            stepped: 0,
        };
        h.start_ledger(sim);
        h
    }

    /// Freezing is on (the deck has a `[handover]`).
    pub fn freezes(&self) -> bool {
        self.options.is_some()
    }

    /// Runs the freeze check now (whatever `check_every`): every fragment that meets the
    /// criteria for the dwell time freezes. For scripted cycles and tests.
    pub fn check_freeze(&mut self, sim: &mut Simulation<D>) -> Result<(), SimError> {
        match self.options {
            Some(o) => self.freeze_check(sim, &o),
            None => Ok(()),
        }
    }

    /// Wakes every frozen fragment now, whatever its predictions. For scripted cycles and
    /// tests.
    pub fn wake_all(&mut self, sim: &mut Simulation<D>) -> Result<(), SimError> {
        while let Some(f) = self.state.frozen.pop() {
            self.wake_one(sim, f, 0.0, None)?;
        }
        Ok(())
    }

    /// The wake speed of a fragment of these materials.
    fn wake_speed_of(&self, o: &HandoverOptions, materials: &[u32]) -> f64 {
        o.wake_speed.unwrap_or_else(|| {
            materials
                .iter()
                .map(|&k| self.material_wake.get(k as usize).copied().unwrap_or(0.0))
                .fold(f64::INFINITY, f64::min)
        })
    }

    /// The rigid world, made empty (2D prisms in 2D) when the scene has none yet: no
    /// component, the matter its bodies meet of the largest smoothing length now.
    fn world_mut(&mut self, sim: &Simulation<D>) -> &mut Bodies {
        self.bodies.get_or_insert_with(|| {
            let mut world = RigidWorld::new(RigidOptions {
                two_d: D == 2,
                ..Default::default()
            });
            world.set_prediction_distance(prediction_distance(sim));
            let h = sim.particles.h.iter().copied().fold(0.0, f64::max);
            let mut c = Bodies::new(world, Components::none(h));
            c.next_id = sim.particles.id.iter().copied().max().map_or(0, |m| m + 1);
            c
        })
    }

    /// The rigid side's state with its bodies' and the rigid world, as bytes for a checkpoint
    /// (postcard: every f64 bit for bit, infinities included).
    pub fn save(&self) -> Result<Vec<u8>, CouplingError> {
        let rigid = match &self.bodies {
            Some(c) => Some(c.world.save()?),
            None => None,
        };
        let ck = Saved {
            state: self.state.clone(),
            coupling: self.bodies.as_ref().map(Bodies::state),
            rigid,
        };
        postcard::to_allocvec(&ck).map_err(CouplingError::Encode)
    }

    /// The rigid side of a checkpoint's `bytes` ([`save`](Self::save)); `bodies` are the
    /// deck's satellite rebuilt (their state and world are replaced by the checkpoint's).
    pub fn load(
        options: Option<HandoverOptions>,
        bodies: Option<Bodies>,
        sim: &Simulation<D>,
        bytes: &[u8],
    ) -> Result<Self, CouplingError> {
        let ck: Saved<D> = postcard::from_bytes(bytes).map_err(CouplingError::Decode)?;
        let bodies = match (bodies, ck.coupling, ck.rigid) {
            (c, None, None) => c,
            (c, Some(state), Some(bytes)) => {
                let world = RigidWorld::restore(&bytes)?;
                let mut c = c.unwrap_or_else(|| {
                    Bodies::new(
                        RigidWorld::new(RigidOptions::default()),
                        Components::none(state.options.h),
                    )
                });
                c.restore_state(state, world)?;
                Some(c)
            }
            _ => return Err(CouplingError::Mismatch),
        };
        let mut h = Self::new(options, None, sim);
        h.bodies = bodies;
        h.state = ck.state;
        Ok(h)
    }

    /// Particles in frozen fragments.
    pub fn frozen_particles(&self) -> usize {
        self.state.frozen.iter().map(FrozenFragment::len).sum()
    }

    /// Every particle, SPH and frozen (at its body's pose, moving with it), and for each the
    /// body it is frozen in plus one (0 for SPH particles), in the order of the particles.
    pub fn all_particles(&self, sim: &Simulation<D>) -> (Particles<D>, Vec<u32>) {
        let mut all = sim.particles.clone();
        // The rings that hold patches to frozen pieces are copies of stored particles.
        let copies = self.ring_copies();
        if !copies.is_empty() {
            let take: Vec<bool> = all.id.iter().map(|id| copies.contains(id)).collect();
            all.split_off(&take);
        }
        let mut tag = vec![0u32; all.len()];
        if let Some(c) = &self.bodies {
            for f in &self.state.frozen {
                let b = BodyId(f.body);
                let (Some(pose), Some((v, w))) = (c.world.pose(b), c.world.velocity(b)) else {
                    continue;
                };
                let p = f.world_particles(&pose, &v, &w);
                tag.extend(std::iter::repeat_n(f.body as u32 + 1, p.len()));
                all.append(p);
            }
        }
        (all, tag)
    }

    /// Ids of the boundary particles that hold patches to frozen fragments (copies of stored
    /// particles: counted once, in the store).
    pub fn ring_copies(&self) -> std::collections::BTreeSet<u64> {
        let Some(c) = &self.bodies else {
            return Default::default();
        };
        if c.boundary.is_empty() || self.state.frozen.is_empty() {
            return Default::default();
        }
        let bodies: std::collections::BTreeSet<usize> =
            self.state.frozen.iter().map(|f| f.body).collect();
        (0..c.boundary.len())
            .filter(|&k| bodies.contains(&c.boundary.body[k].0))
            .map(|k| c.boundary.id[k])
            .collect()
    }
}

/// What a checkpoint holds of a handover.
#[derive(Serialize, Deserialize)]
struct Saved<const D: usize> {
    state: HandoverState<D>,
    coupling: Option<CouplingState>,
    rigid: Option<Vec<u8>>,
}

/// rapier's speculative-contact distance in a world with frozen debris: half the smallest
/// smoothing length of the scene (a slow contact is stepped onto in steps of a tenth of h, so
/// rapier sees it coming; a fast one is woken into SPH two kernel supports before it).
fn prediction_distance<const D: usize>(sim: &Simulation<D>) -> f64 {
    let h = sim
        .particles
        .h
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    if h.is_finite() {
        0.5 * h
    } else {
        1e-4
    }
}
