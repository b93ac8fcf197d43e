//! The time-step vote: every particle proposes a step under each criterion, the smallest wins,
//! and the winner (criterion, particle, material) is carried as a `Copy` value and formatted once.
//!
//! Criteria (Monaghan 1992 §10; Monaghan 1989):
//! - `cfl`: C h_i / (c_i + max_j |v_i − v_j|), the sound crossing of one smoothing length plus the
//!   fastest relative approach of a neighbour (Galilean invariant, so a body in uniform flight is
//!   not penalised for its speed);
//! - `viscosity`: C h_i / (c_i + K (α c_i + β max_j |μ_ij|)), K = 1.2 by default, the form of
//!   Hernquist & Katz (1989, TREESPH). Monaghan's (1992, §10) δt_cv, as usually quoted, has
//!   K = 0.6 (with C = 0.4), which lengthens the step by 1.4 (C = 0.3) to 1.8 (C = 0.4) wherever
//!   α c dominates, i.e. in every solid at rest; a deck sets it with
//!   `[simulation] viscosity_dt_coefficient`. The default stays 1.2: with 0.6 and the mass form
//!   at material interfaces the liquid of MAGI Figure 5 ran away (a CCl4 particle in tension at
//!   ρ → 0), and Figure 6 takes fewer steps at a larger energy error. The Figure 5 decks, with
//!   the volume form, set 0.6 (steps and energy errors of both: `validation/magi/README.md`,
//!   "Speed, third pass");
//! - `acceleration`: C_a √(h_i / |a_i|);
//!
//! and two that are not particle votes: `growth` (dt may grow by at most a factor per step) and
//! `output` (the step is shortened to land exactly on an output or end time).

use super::particles::Particles;
use super::viscosity::Viscosity;
use rayon::prelude::*;
use serde::Serialize;

/// What limited a time step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Criterion {
    /// Sound and relative-speed crossing of h.
    Cfl,
    /// Artificial viscosity signal speed.
    Viscosity,
    /// Acceleration limit √(h/|a|).
    Acceleration,
    /// Growth limit relative to the previous step.
    Growth,
    /// Shortened to land on an output or the end time.
    Output,
}

impl Criterion {
    /// Every criterion.
    pub const ALL: [Criterion; 5] = [
        Criterion::Cfl,
        Criterion::Viscosity,
        Criterion::Acceleration,
        Criterion::Growth,
        Criterion::Output,
    ];

    /// The criterion of a [`Criterion::name`].
    pub fn from_name(name: &str) -> Option<Criterion> {
        Criterion::ALL.into_iter().find(|c| c.name() == name)
    }

    /// Lower-case name, as in `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            Criterion::Cfl => "cfl",
            Criterion::Viscosity => "viscosity",
            Criterion::Acceleration => "acceleration",
            Criterion::Growth => "growth",
            Criterion::Output => "output",
        }
    }
}

/// A proposed time step and its reason.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DtVote {
    /// Proposed step, s.
    pub dt: f64,
    /// The criterion that set it.
    pub criterion: Criterion,
    /// Id of the particle that set it (`u64::MAX` when no particle did).
    pub particle: u64,
    /// Material index of that particle.
    pub material: u32,
}

impl DtVote {
    /// A vote that no particle casts (e.g. an empty scene).
    pub fn unlimited(criterion: Criterion) -> Self {
        DtVote {
            dt: f64::INFINITY,
            criterion,
            particle: u64::MAX,
            material: u32::MAX,
        }
    }
}

/// Time-step coefficients (`[simulation]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimestepOptions {
    /// Courant number C of the `cfl` and `viscosity` criteria.
    pub cfl: f64,
    /// Coefficient C_a of the acceleration criterion.
    pub acceleration_factor: f64,
    /// Largest ratio of a step to the previous one.
    pub max_growth: f64,
    /// K of the `viscosity` criterion C h/(c + K(α c + β max μ)): 1.2 (Hernquist & Katz 1989,
    /// the default) or Monaghan's (1992, §10) 0.6.
    pub viscous_coefficient: f64,
}

/// Particle i's proposed step and the criterion that set it (module doc); a NaN maps to zero,
/// so that the run stops on it instead of the NaN losing every comparison.
#[inline(always)]
fn particle_vote<const D: usize>(
    p: &Particles<D>,
    i: usize,
    opt: &TimestepOptions,
    visc: &Viscosity,
) -> (f64, Criterion) {
    let (h, c) = (p.h[i], p.c[i]);
    let mut best = (opt.cfl * h / (c + p.vrel_max[i]), Criterion::Cfl);
    let visc_dt =
        opt.cfl * h / (c + opt.viscous_coefficient * (visc.alpha * c + visc.beta * p.mu_max[i]));
    if visc_dt < best.0 {
        best = (visc_dt, Criterion::Viscosity);
    }
    let a = p.dvdt[i].norm();
    if a > 0.0 {
        let acc = opt.acceleration_factor * (h / a).sqrt();
        if acc < best.0 {
            best = (acc, Criterion::Acceleration);
        }
    }
    if best.0.is_nan() {
        best.0 = 0.0;
    }
    best
}

/// The smallest step proposed by any non-fixed particle. Deterministic: ties go to the lower id.
/// The scan carries (dt, id, slot) only; the winner's vote is formed once at the end.
pub fn vote<const D: usize>(p: &Particles<D>, opt: &TimestepOptions, visc: &Viscosity) -> DtVote {
    let none = (f64::INFINITY, u64::MAX, usize::MAX);
    let (_, _, slot) = (0..p.len())
        .into_par_iter()
        .with_min_len(super::PAR_MIN_LEN)
        .filter(|&i| !p.fixed[i])
        .map(|i| (particle_vote(p, i, opt, visc).0, p.id[i], i))
        .reduce(|| none, |a, b| if (b.0, b.1) < (a.0, a.1) { b } else { a });
    if slot == usize::MAX {
        return DtVote::unlimited(Criterion::Cfl);
    }
    let (dt, criterion) = particle_vote(p, slot, opt, visc);
    DtVote {
        dt,
        criterion,
        particle: p.id[slot],
        material: p.material[slot],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sph::particles::{NewParticle, Vector};

    fn particles(n: usize) -> Particles<2> {
        let mut p = Particles::<2>::default();
        for k in 0..n {
            p.push(NewParticle {
                material: k as u32 % 2,
                body: 0,
                fixed: false,
                x: Vector::<2>::new(k as f64, 0.0),
                v: Vector::<2>::zeros(),
                m: 1.0,
                rho: 1.0,
                e: 0.0,
                h: 1.0,
            });
            p.c[k] = 10.0;
        }
        p
    }

    const OPT: TimestepOptions = TimestepOptions {
        cfl: 0.3,
        acceleration_factor: 0.25,
        max_growth: 1.25,
        viscous_coefficient: 1.2,
    };

    #[test]
    fn the_smallest_step_wins_with_its_criterion_particle_and_material() {
        let visc = Viscosity::default();
        let mut p = particles(5);
        // At rest, every particle's viscosity step (α c) is the smallest; all tie: lowest id.
        let v = vote(&p, &OPT, &visc);
        assert_eq!((v.criterion, v.particle), (Criterion::Viscosity, 0));
        assert_eq!(v.dt, 0.3 / (10.0 + 1.2 * 10.0));
        // Particle 3 approached fast: its cfl step wins; particle 1's acceleration beats it.
        p.vrel_max[3] = 1000.0;
        let v = vote(&p, &OPT, &visc);
        assert_eq!(
            (v.criterion, v.particle, v.material),
            (Criterion::Cfl, 3, 1)
        );
        p.dvdt[1] = Vector::<2>::new(0.0, 1e8);
        let v = vote(&p, &OPT, &visc);
        assert_eq!((v.criterion, v.particle), (Criterion::Acceleration, 1));
        assert_eq!(v.dt, 0.25 * (1.0f64 / 1e8).sqrt());
        // Fixed particles do not vote; a NaN sound speed votes zero (the run then stops).
        p.fixed[1] = true;
        assert_eq!(vote(&p, &OPT, &visc).particle, 3);
        p.c[4] = f64::NAN;
        let v = vote(&p, &OPT, &visc);
        assert_eq!((v.dt, v.particle), (0.0, 4));
        // Nobody votes: unlimited.
        p.fixed.iter_mut().for_each(|f| *f = true);
        assert_eq!(vote(&p, &OPT, &visc).dt, f64::INFINITY);
    }
}
