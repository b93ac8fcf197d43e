//! The stepper: one step of a scene's packages ([`super::package`]). It lets every package
//! prepare (wakes), asks every package for its vote and takes the smallest, calls the hooks
//! before the step, takes the step (the SPH integrator's [`Simulation::step`] for an SPH vote,
//! the clock alone for a rigid-only one, whose bodies the rigid side moved in its hook) and
//! calls the hooks after it. The step returned carries its typed limiter
//! ([`Vote::limiter`]): the simulation counts the SPH steps by criterion
//! ([`Simulation::dt_counts`]), the run the rigid-only ones.

use super::package::{Hydro, Package, Taken, Vote};
use super::{SimError, Simulation};

/// One step that does not pass `t_limit` (module doc). With no vote at all (no active particle
/// and no rigid world to advance) the SPH integrator keeps the clock: its vote is the growth
/// limit or the output.
pub fn step<const D: usize>(
    sim: &mut Simulation<D>,
    packages: &mut [&mut dyn Package<D>],
    t_limit: f64,
) -> Result<Taken, SimError> {
    for p in packages.iter_mut() {
        if p.prepare(sim, t_limit)? {
            return Ok(Taken::Woke);
        }
    }
    let vote = smallest(packages.iter().filter_map(|p| p.vote(sim, t_limit)))
        .unwrap_or_else(|| Vote::Sph(sim.propose_dt(t_limit)));
    for p in packages.iter_mut() {
        p.before_step(sim, &vote)?;
    }
    let taken = match vote {
        Vote::Sph(_) => Vote::Sph(sim.step(t_limit)?),
        Vote::Rigid { dt, .. } => {
            sim.advance_idle(dt, t_limit);
            vote
        }
    };
    for p in packages.iter_mut() {
        p.after_step(sim, &taken)?;
    }
    Ok(Taken::Step(taken))
}

/// One step (module doc) of the SPH matter ([`Hydro`]) with one more package (the rigid side
/// of a scripted scene or a test).
pub fn step_with<const D: usize>(
    sim: &mut Simulation<D>,
    package: &mut dyn Package<D>,
    t_limit: f64,
) -> Result<Taken, SimError> {
    let mut hydro = Hydro;
    step(sim, &mut [&mut hydro, package], t_limit)
}

/// The smallest vote (the first of equal ones).
fn smallest(votes: impl Iterator<Item = Vote>) -> Option<Vote> {
    votes.fold(None, |best, v| match best {
        Some(b) if b.dt() <= v.dt() => Some(b),
        _ => Some(v),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::RigidCriterion;
    use crate::sph::timestep::{Criterion, DtVote};

    #[test]
    fn the_smallest_vote_wins_and_ties_keep_the_first() {
        let sph = Vote::Sph(DtVote {
            dt: 2e-9,
            criterion: Criterion::Cfl,
            particle: 7,
            material: 0,
        });
        let rigid = |dt| Vote::Rigid {
            dt,
            criterion: RigidCriterion::Swing,
        };
        assert_eq!(smallest([sph, rigid(1e-9)].into_iter()), Some(rigid(1e-9)));
        assert_eq!(smallest([sph, rigid(3e-9)].into_iter()), Some(sph));
        assert_eq!(smallest([sph, rigid(2e-9)].into_iter()), Some(sph));
        assert_eq!(smallest(std::iter::empty()), None);
    }
}
