//! Packages: what takes part in a step. Each package may change the matter before the step is
//! chosen (a wake), votes a step with a typed reason, and has hooks before and after the step
//! the [stepper](super::stepper) takes. A scene's packages are those it has: the SPH matter
//! ([`Hydro`]) always, the rigid side ([`crate::coupling::RigidSide`]) with a `[satellite]` or
//! a `[handover]`; an absent package is not in the list and costs nothing.

use super::limiter::{Limiter, RigidCriterion};
use super::{SimError, Simulation};
use crate::sph::timestep::{Criterion, DtVote};

/// A package's vote for the next step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Vote {
    /// A step of the SPH integrator (the rigid world, if any, along with it), set by the
    /// particles' vote ([`crate::sph::timestep`], growth limit, output).
    Sph(DtVote),
    /// A rigid-only step (no active SPH particle): the rigid world alone advances.
    Rigid {
        /// The step, s.
        dt: f64,
        /// What set it.
        criterion: RigidCriterion,
    },
}

impl Vote {
    /// The step, s.
    pub fn dt(&self) -> f64 {
        match self {
            Vote::Sph(v) => v.dt,
            Vote::Rigid { dt, .. } => *dt,
        }
    }

    /// What set it.
    pub fn limiter(&self) -> Limiter {
        match self {
            Vote::Sph(v) => Limiter::Sph(v.criterion),
            Vote::Rigid { criterion, .. } => Limiter::Rigid(*criterion),
        }
    }

    /// True when the step was shortened to land on an output or the end time.
    pub fn is_output(&self) -> bool {
        matches!(
            self.limiter(),
            Limiter::Sph(Criterion::Output) | Limiter::Rigid(RigidCriterion::Output)
        )
    }
}

/// What one call to [`stepper::step`](super::stepper::step) did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Taken {
    /// A step, with the vote that set it.
    Step(Vote),
    /// A package changed the matter before the step (frozen fragments woke): no time passed.
    Woke,
}

impl Taken {
    /// True for a rigid-only step.
    pub fn is_rigid(&self) -> bool {
        matches!(self, Taken::Step(Vote::Rigid { .. }))
    }
}

/// What takes part in a step (module doc). The stepper calls, in order: [`prepare`] of every
/// package (a package that changed the matter so that the step must be chosen again returns
/// true and the step ends there), [`vote`] of every package (the smallest vote wins),
/// [`before_step`] of every package, the step itself, [`after_step`] of every package.
///
/// [`prepare`]: Package::prepare
/// [`vote`]: Package::vote
/// [`before_step`]: Package::before_step
/// [`after_step`]: Package::after_step
pub trait Package<const D: usize> {
    /// The package's name (`hydro`, `rigid`).
    fn name(&self) -> &'static str;

    /// Before the votes: changes of the matter that are due (wakes). True when the step must
    /// end here, no time passed.
    fn prepare(&mut self, _sim: &mut Simulation<D>, _t_limit: f64) -> Result<bool, SimError> {
        Ok(false)
    }

    /// The package's vote for a step that does not pass `t_limit`, or `None` when it has no
    /// say in this one.
    fn vote(&self, sim: &Simulation<D>, t_limit: f64) -> Option<Vote>;

    /// Before the step the stepper took (`vote`).
    fn before_step(&mut self, _sim: &mut Simulation<D>, _vote: &Vote) -> Result<(), SimError> {
        Ok(())
    }

    /// After the step the stepper took (`vote`).
    fn after_step(&mut self, _sim: &mut Simulation<D>, _vote: &Vote) -> Result<(), SimError> {
        Ok(())
    }
}

/// The SPH matter: the particles' hydrodynamics, with strength and damage where the materials
/// have them (the stages of [`Simulation::step`]). It votes while it has an active particle.
#[derive(Clone, Copy, Debug, Default)]
pub struct Hydro;

impl<const D: usize> Package<D> for Hydro {
    fn name(&self) -> &'static str {
        "hydro"
    }

    fn vote(&self, sim: &Simulation<D>, t_limit: f64) -> Option<Vote> {
        (sim.active_particles() > 0).then(|| Vote::Sph(sim.propose_dt(t_limit)))
    }
}
