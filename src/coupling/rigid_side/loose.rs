//! Rule 5′ of [`super`]: loose debris passing a held patch (module doc). A patch held by rings
//! freezes only when every particle moves rigidly with it; a loose particle of other matter
//! inside its isolation margin — a fully damaged or unlinked particle sliding past at
//! 100–400 m/s — is no part of it, and kept a quiet patch of 1,435 particles of the 6 mm
//! microsat run in SPH for milliseconds. Here such particles are told apart, the patch is
//! judged without them, and when it freezes the particles of it within one kernel support of
//! them stay in the solver as a ring of its body, so that the loose particles keep meeting
//! matter there, and their forces reach the body as the impulses of [`super::super::boundary`].

use super::*;
use crate::coupling::fragments::DEFAULT_LINK_FACTOR;

/// The rigid-motion test of a held group (rule 5, with 5′): its loose particles (empty when
/// none, or when a departing particle is still linked to the patch, which then waits whole),
/// and the largest deviation from the rigid fit of the rest (rings included) with its speed.
pub(super) struct HeldFit {
    /// Loose particles (indices into the solver's particles).
    pub loose: Vec<usize>,
    /// Largest |v − (V + ω × r)| over the rest of the group, m/s, and |V|, m/s.
    pub deviation: Option<(f64, f64)>,
}

impl<const D: usize> RigidSide<D> {
    /// Rule 5′ (module doc): the loose particles of held group `idx` (rings included) and the
    /// rigidity of the rest. A free particle is loose when its velocity departs from the
    /// group's rigid fit by more than rule 4's tolerance and it is linked to no particle that
    /// does not depart — linked as friends-of-friends fragments are ([`super::super::fragments`]:
    /// r < b ½(s_i + s_j), both intact, b = [`DEFAULT_LINK_FACTOR`]): matter passing the patch,
    /// not a struck part of it (a struck particle of the patch keeps its links and holds the
    /// patch in SPH, as rule 5 wants).
    pub(super) fn held_fit(&self, p: &Particles<D>, o: &HandoverOptions, idx: &[usize]) -> HeldFit {
        let none = HeldFit {
            loose: Vec::new(),
            deviation: None,
        };
        let Some(fit) = self.fit(p, idx) else {
            return none;
        };
        let tol = o.rigid_tolerance * fit.velocity.norm() + o.rigid_floor;
        let whole = HeldFit {
            loose: Vec::new(),
            deviation: Some((max_deviation(p, idx, &fit), fit.velocity.norm())),
        };
        let departs: Vec<bool> = idx
            .iter()
            .map(|&i| !p.fixed[i] && deviation(p, i, &fit) > tol)
            .collect();
        if !departs.iter().any(|&d| d) {
            return whole;
        }
        let damage = p.stress.as_ref().map(|s| &s.damage);
        let spacing = |i: usize| (p.m[i] / p.rho[i]).powf(1.0 / D as f64);
        let intact = |i: usize| damage.is_none_or(|d| d[i] < 1.0);
        let linked = |i: usize, j: usize| {
            intact(i)
                && intact(j)
                && (p.x[i] - p.x[j]).norm() < DEFAULT_LINK_FACTOR * 0.5 * (spacing(i) + spacing(j))
        };
        let (loose, rest): (Vec<usize>, Vec<usize>) = {
            let (a, b): (Vec<_>, Vec<_>) = idx.iter().zip(&departs).partition(|(_, &d)| d);
            (
                a.into_iter().map(|(&i, _)| i).collect(),
                b.into_iter().map(|(&i, _)| i).collect(),
            )
        };
        if loose.iter().any(|&i| rest.iter().any(|&j| linked(i, j))) {
            return whole;
        }
        let Some(rest_fit) = self.fit(p, &rest) else {
            return whole;
        };
        HeldFit {
            deviation: Some((max_deviation(p, &rest, &rest_fit), rest_fit.velocity.norm())),
            loose,
        }
    }

    /// True when a loose particle would wake the patch's body at once: the wake rule's own
    /// prediction ([`predict`]: within two kernel supports of its collider within `horizon`,
    /// closing at `wake_speed` or faster). Such a patch waits in SPH (freezing it would be a
    /// freeze and a wake in one step, the churn of splitting regardless).
    pub(super) fn loose_would_wake(
        &self,
        p: &Particles<D>,
        loose: &[usize],
        shape: &dyn rapier3d_f64::parry::shape::Shape,
        fit: &RigidFit,
        wake_speed: f64,
        horizon: f64,
    ) -> bool {
        if loose.is_empty() {
            return false;
        }
        let set = super::waking::CandidateSet::of(p, loose);
        let cand = set.view();
        let pose = Isometry3::from_parts(
            Translation3::from(fit.com.coords),
            UnitQuaternion::identity(),
        );
        let motion = RigidMotion {
            com: fit.com,
            v: fit.velocity,
            w: fit.omega,
        };
        predict(
            &[(shape, pose)],
            &motion,
            &cand,
            u32::MAX,
            horizon,
            ArrivalRule {
                min_closing: wake_speed,
                ..ArrivalRule::ANY
            },
        )
        .is_some()
    }

    /// The ring a patch frozen past loose particles keeps (module doc): copies of its
    /// particles `idx` within one kernel support 2h of a loose one, `fixed`, with fresh ids,
    /// registered as boundary particles of `body` (body frame: the centre of mass of `fit` at
    /// the origin, world axes), moving with it. Their dv/dt is zero: the pending half impulse
    /// of the patch goes through its holders' rings ([`pending_on_holders`]).
    pub(super) fn loose_ring(
        &mut self,
        p: &Particles<D>,
        idx: &[usize],
        loose: &[usize],
        body: BodyId,
        fit: &RigidFit,
    ) -> Option<Particles<D>> {
        let near: Vec<usize> = idx
            .iter()
            .copied()
            .filter(|&j| {
                loose
                    .iter()
                    .any(|&i| (p.x[i] - p.x[j]).norm() < 2.0 * p.h[i].max(p.h[j]))
            })
            .collect();
        if near.is_empty() {
            return None;
        }
        let take: Vec<bool> = {
            let mut t = vec![false; p.len()];
            for &j in &near {
                t[j] = true;
            }
            t
        };
        let mut copy = p.clone().split_off(&take);
        let c = self.bodies.as_mut()?;
        let first = c
            .next_id
            .max(p.id.iter().copied().max().map_or(0, |m| m + 1));
        for k in 0..copy.len() {
            copy.id[k] = first + k as u64;
            copy.fixed[k] = true;
            copy.dvdt[k] = Vector::<D>::zeros();
            let r = pad(&copy.x[k]) - fit.com.coords;
            let v = fit.velocity + fit.omega.cross(&r);
            copy.v[k] = Vector::<D>::from_fn(|d, _| v[d]);
            c.boundary.push(copy.id[k], body, Point3::from(r));
        }
        c.next_id = first + copy.len() as u64;
        Some(copy)
    }
}

/// Sets the pending half impulse of a freezing held patch (module doc of [`super`], rule 5):
/// the forces of the last step on the patch `idx` and on its holders' rings `rings` had, as
/// partners, each other and the loose particles that stay in SPH. Their sum, Σ m dv/dt, is
/// the loose particles' reaction (zero without them, to round-off); it is put on the rings,
/// spread by mass, so that the holders (welded to the patch) take it in the next step's
/// impulse ½dt(F(t) + F(t + dt)) and momentum stays to round-off.
pub(super) fn pending_on_holders<const D: usize>(
    p: &mut Particles<D>,
    idx: &[usize],
    rings: &[usize],
) {
    let mut force = Vector::<D>::zeros();
    for &i in idx.iter().chain(rings) {
        force += p.dvdt[i] * p.m[i];
    }
    let ring_mass: f64 = rings.iter().map(|&i| p.m[i]).sum();
    let a = if ring_mass > 0.0 {
        force / ring_mass
    } else {
        Vector::<D>::zeros()
    };
    for &i in rings {
        p.dvdt[i] = a;
    }
}

/// |v_i − (V + ω × r_i)| of particle `i` under `fit`, m/s.
fn deviation<const D: usize>(p: &Particles<D>, i: usize, fit: &RigidFit) -> f64 {
    let r = pad(&p.x[i]) - fit.com.coords;
    (pad(&p.v[i]) - fit.velocity - fit.omega.cross(&r)).norm()
}

/// The largest [`deviation`] over `idx`, m/s.
fn max_deviation<const D: usize>(p: &Particles<D>, idx: &[usize], fit: &RigidFit) -> f64 {
    idx.iter()
        .map(|&i| deviation(p, i, fit))
        .fold(0.0, f64::max)
}
