//! [`Components`]: a satellite's dormant components and their wake ([`super::wake`]): a
//! component predicted to be hit above its wake speed becomes SPH, a patch about the contact
//! held by a ring of boundary particles ([`super::boundary`]) or, when smaller than the wake
//! radius, whole.
//!
//! **Mass accounting.** A body keeps its full URDF mass and inertia while a patch of it is
//! awake and attached: the patch particles (mass ρ0 Δx³ each) are counted twice, once in the
//! body and once as SPH. The double count is recorded ([`Components::woken_mass`],
//! [`Components::woken_momentum`]) so that P_rigid + P_SPH − P_woken is the conserved
//! total. A component woken whole is retired from the rigid world instead (its joints
//! removed), so its mass lives only in its particles (ρ0 Δx³ each: a homogenised link's URDF
//! mass differs from its lattice's, reported in the [`WakeEvent`]).
//!
//! **Several patches per component.** A component with patches and no fill (a filled
//! tank keeps one: its woken fill flows into the dormant fill, where another patch's lattice
//! would overlap it) is still checked: an arrival
//! whose contact point lies at least 2 (wake radius + ring) from every patch centre (so that
//! the lattices and rings of two patches never share a site) wakes another patch — the
//! projectile's debris striking the bus's opposite wall. Only arrivals from outside the
//! component's colliders count for it: the component's own matter never does (a tank's woken
//! fill flowing into its dormant part), nor matter inside a solid collider (debris that came in
//! through a patch: a new lattice there would overlap it), nor matter within
//! (wake radius + ring + 2h) of a patch centre (it meets the patch's SPH matter). An arrival nearer an
//! existing patch than 2 (wake radius + ring) wakes nothing (the patch does not grow;
//! counted in [`Components::near_patch_arrivals`]). Slow contacts of SPH matter
//! with a dormant component (below `wake_speed`) are not resolved: rapier sees only rigid
//! bodies, so it handles rigid–rigid contacts and SPH matter below the wake speed passes.

use super::boundary::BoundarySet;
use super::wake::{
    patch_points, predict, ArrivalRule, Candidates, LatticeShape, RigidMotion, WakeOptions,
    WokenPoint,
};
use crate::rigid::{BodyId, RigidWorld};
use crate::sim::{SimError, Simulation};
use crate::sph::particles::NewParticle;
use crate::sph::Vector;
use nalgebra::{Point3, Vector3};

/// Whether a component is still rigid.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum LinkWake {
    /// Rigid, nothing has reached it.
    Dormant,
    /// A patch of it is SPH, attached through boundary particles.
    Patch,
    /// Wholly SPH; the body is retired.
    Whole,
    /// No lattice rule for its shapes (capsule, mesh): stays rigid.
    NoLattice,
}

/// A satellite component: its body, lattice and state.
#[derive(Clone, Debug)]
pub struct CouplingLink {
    /// URDF link name.
    pub name: String,
    /// Its body.
    pub body: BodyId,
    /// Its lattice shapes.
    pub lattice: Vec<LatticeShape>,
    /// Wake speed of this component, m/s.
    pub wake_speed: f64,
    /// State.
    pub state: LinkWake,
    /// Centres of its patches in the body frame, m.
    pub patches: Vec<Point3<f64>>,
}

/// One wake.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WakeEvent {
    /// The component.
    pub link: String,
    /// Simulated time, s.
    pub time: f64,
    /// SPH step.
    pub step: u64,
    /// Normal closing speed of the predicted contact, m/s.
    pub closing_speed: f64,
    /// Contact point, m.
    pub point: [f64; 3],
    /// Active particles woken.
    pub active: usize,
    /// Boundary particles added.
    pub boundary: usize,
    /// The whole component woke (body retired).
    pub whole: bool,
    /// Mass of the active particles, kg.
    pub mass: f64,
}

/// A satellite's components (none in a scene without a satellite) and what their wakes did.
#[derive(Clone, Debug)]
pub struct Components {
    /// Components in URDF order.
    pub links: Vec<CouplingLink>,
    /// Wake settings (the smoothing length `h` is that of the matter the bodies meet).
    pub options: WakeOptions,
    /// `Particles::body` of the particles of link k is `body_tag0 + k`.
    pub body_tag0: u32,
    /// Wakes so far.
    pub events: Vec<WakeEvent>,
    /// Σ m of active woken particles of patches (also still in their body), kg.
    pub woken_mass: f64,
    /// Σ m v of those particles at the moment they woke, kg m/s.
    pub woken_momentum: Vector3<f64>,
    /// Σ m x × v (about the origin) of those particles at the moment they woke, kg m²/s.
    pub woken_angular: Vector3<f64>,
    /// Arrivals above the wake speed on a patched component too near its patches for another
    /// (coupled steps at which one was predicted).
    pub near_patch_arrivals: u64,
}

impl Components {
    /// A satellite's components, `links` in URDF order, woken with `options`; the particles of
    /// link k carry the body tag `body_tag0 + k`.
    pub fn new(links: Vec<CouplingLink>, options: WakeOptions, body_tag0: u32) -> Self {
        Components {
            links,
            options,
            body_tag0,
            events: Vec::new(),
            woken_mass: 0.0,
            woken_momentum: Vector3::zeros(),
            woken_angular: Vector3::zeros(),
            near_patch_arrivals: 0,
        }
    }

    /// No component (a scene without a satellite): nothing wakes; `h` is the smoothing length
    /// of the matter the bodies meet (the debris frozen into them).
    pub fn none(h: f64) -> Self {
        let options = WakeOptions {
            wake_speed: f64::INFINITY,
            wake_radius: 0.0,
            spacing: h,
            h,
            lookahead_steps: 5.0,
            ring: 0.0,
        };
        Self::new(Vec::new(), options, u32::MAX)
    }

    /// Particles a whole-satellite lattice would need at the wake spacing (volume / Δx³ of
    /// every component's walls and fills).
    pub fn whole_satellite_particles(&self) -> f64 {
        let dx3 = self.options.spacing.powi(3);
        self.links
            .iter()
            .flat_map(|l| &l.lattice)
            .map(|s| {
                let (solid, fill) = s.volumes();
                (solid + fill) / dx3
            })
            .sum()
    }

    /// Number of active particles woken from components so far.
    pub fn woken_particles(&self) -> usize {
        self.events.iter().map(|e| e.active).sum()
    }

    /// Checks every dormant or patched component for a predicted contact above its wake speed
    /// and wakes it (a patch, another patch far from its others, or whole when it is smaller
    /// than the wake radius).
    pub fn wake<const D: usize>(
        &mut self,
        world: &mut RigidWorld,
        rings: &mut BoundarySet,
        next_id: &mut u64,
        sim: &mut Simulation<D>,
    ) -> Result<(), SimError> {
        if self.links.iter().all(|l| !self.checked(l)) {
            return Ok(());
        }
        let horizon = self.options.lookahead_steps * sim.propose_dt(f64::INFINITY).dt;
        let p = &sim.particles;
        let pick: Vec<usize> = (0..p.len()).filter(|&i| !p.fixed[i]).collect();
        let x: Vec<Point3<f64>> = pick.iter().map(|&i| pad(&p.x[i]).into()).collect();
        let v: Vec<Vector3<f64>> = pick.iter().map(|&i| pad(&p.v[i])).collect();
        let h: Vec<f64> = pick.iter().map(|&i| p.h[i]).collect();
        let id: Vec<u64> = pick.iter().map(|&i| p.id[i]).collect();
        let tags: Vec<u32> = pick.iter().map(|&i| p.body[i]).collect();
        let mut wakes = Vec::new();
        let o = self.options;
        let apart = 2.0 * (o.wake_radius + o.ring);
        for k in 0..self.links.len() {
            if !self.checked(&self.links[k]) {
                continue;
            }
            let tag = self.body_tag0 + k as u32;
            let body = self.links[k].body;
            let (Some(motion), Some(pose)) = (motion(world, body), world.pose(body)) else {
                continue;
            };
            let centres: Vec<Point3<f64>> =
                self.links[k].patches.iter().map(|c| pose * c).collect();
            // Matter near a patch meets the patch's SPH matter: only what is farther away
            // counts (module doc).
            let filtered;
            let c = if centres.is_empty() {
                Candidates {
                    x: &x,
                    v: &v,
                    h: &h,
                    id: &id,
                    tag: &tags,
                }
            } else {
                let far = |i: &usize| {
                    centres
                        .iter()
                        .all(|c| (x[*i] - c).norm() >= o.wake_radius + o.ring + 2.0 * h[*i])
                };
                let keep: Vec<usize> = (0..x.len()).filter(far).collect();
                filtered = (
                    select(&x, &keep),
                    select(&v, &keep),
                    select(&h, &keep),
                    select(&id, &keep),
                    select(&tags, &keep),
                );
                Candidates {
                    x: &filtered.0,
                    v: &filtered.1,
                    h: &filtered.2,
                    id: &filtered.3,
                    tag: &filtered.4,
                }
            };
            let shapes = world.shapes(body);
            let arrival = predict(
                &shapes,
                &motion,
                &c,
                tag,
                horizon,
                ArrivalRule {
                    cluster: o.wake_radius,
                    inside: centres.is_empty(),
                    ..ArrivalRule::ANY
                },
            );
            let Some(contact) = arrival else {
                continue;
            };
            if contact.closing_speed < self.links[k].wake_speed {
                continue;
            }
            if centres.iter().any(|c| (contact.point - c).norm() < apart) {
                self.near_patch_arrivals += 1;
                continue;
            }
            wakes.push((k, contact));
        }
        for (k, contact) in wakes {
            self.wake_link(
                world,
                rings,
                next_id,
                sim,
                k,
                &contact.point,
                contact.closing_speed,
            )?;
        }
        Ok(())
    }

    /// Whether a component is still watched for arrivals: dormant, or patched (with its patch
    /// centres known).
    fn checked(&self, l: &CouplingLink) -> bool {
        match l.state {
            LinkWake::Dormant => true,
            // A filled component keeps one patch: its woken fill flows into the dormant
            // fill, where a second patch's lattice would overlap it.
            LinkWake::Patch => !l.patches.is_empty() && l.lattice.iter().all(|s| s.fill.is_none()),
            _ => false,
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn wake_link<const D: usize>(
        &mut self,
        world: &mut RigidWorld,
        rings: &mut BoundarySet,
        next_id: &mut u64,
        sim: &mut Simulation<D>,
        k: usize,
        point: &Point3<f64>,
        closing_speed: f64,
    ) -> Result<(), SimError> {
        let o = self.options;
        let link = &self.links[k];
        let body = link.body;
        let (Some(pose), Some(motion)) = (world.pose(body), motion(world, body)) else {
            return Ok(());
        };
        let size = link
            .lattice
            .iter()
            .map(|s| s.bounding_radius() + s.pose.translation.vector.norm())
            .fold(0.0, f64::max);
        let whole = size <= o.wake_radius && link.state == LinkWake::Dormant;
        let (radius, ring) = if whole {
            (f64::INFINITY, 0.0)
        } else {
            (o.wake_radius, o.ring)
        };
        // Each point carries its shape's volume over its lattice's points (solid and fill
        // apart), so that a shape thinner than Δx (a 1 mm panel on a 2 mm lattice is one
        // layer of points) wakes with its own mass, not ρ Δx³ a point.
        let mut points = Vec::new();
        let mut volumes = Vec::new();
        for s in &link.lattice {
            let patch = patch_points(s, &pose, point, radius, ring, o.spacing);
            let (solid, fill) = s.point_volumes(o.spacing);
            volumes.extend(patch.iter().map(|q| match s.fill {
                Some(f) if q.material == f && f != s.material => fill,
                _ => solid,
            }));
            points.extend(patch);
        }
        if whole && points.is_empty() {
            // A component whose lattice has no point in its solid (a 1 mm hollow box on a 6 mm
            // lattice) wakes as one particle at its centre of mass, with its mass: dropping it
            // lost its mass from the run.
            if let Some(s) = link.lattice.first() {
                points.push(WokenPoint {
                    x: motion.com,
                    local: pose.inverse() * motion.com,
                    material: s.material,
                    boundary: false,
                });
                volumes.push(o.spacing.powi(3));
            }
        }
        let tag = self.body_tag0 + k as u32;
        let first_id = sim
            .particles
            .id
            .iter()
            .copied()
            .max()
            .map_or(0, |m| m + 1)
            .max(*next_id);
        *next_id = first_id + points.len() as u64;
        let mut new = Vec::with_capacity(points.len());
        let (mut active, mut mass, mut mom, mut ang) = (0, 0.0, Vector3::zeros(), Vector3::zeros());
        for (n, (q, &vol)) in points.iter().zip(&volumes).enumerate() {
            let rho = sim.materials[q.material as usize].rho0;
            let u = motion.velocity_at(&q.x);
            new.push(NewParticle {
                material: q.material,
                body: tag,
                fixed: q.boundary,
                x: Vector::<D>::from_fn(|d, _| q.x[d]),
                v: Vector::<D>::from_fn(|d, _| u[d]),
                m: rho * vol,
                rho,
                e: 0.0,
                h: o.h,
            });
            if q.boundary {
                rings.push(first_id + n as u64, body, q.local);
            } else {
                active += 1;
                mass += rho * vol;
                mom += u * (rho * vol);
                ang += q.x.coords.cross(&u) * (rho * vol);
            }
        }
        if whole {
            // The points' masses are the shapes' to round-off, the link's URDF mass to its
            // estimate (and the lattice centroid is its centre of mass only to the lattice's
            // offsets): the woken matter takes the body's mass and momentum exactly, so that
            // mass and momentum pass to round-off.
            if let Some(m_body) = world.mass(body) {
                mass = carry_body(&mut new, m_body, &motion.v);
            }
            world.retire(body);
            self.links[k].state = LinkWake::Whole;
        } else {
            self.links[k].state = LinkWake::Patch;
            self.links[k].patches.push(pose.inverse() * point);
            self.woken_mass += mass;
            self.woken_momentum += mom;
            self.woken_angular += ang;
        }
        self.events.push(WakeEvent {
            link: self.links[k].name.clone(),
            time: sim.time,
            step: sim.step,
            closing_speed,
            point: [point.x, point.y, point.z],
            active,
            boundary: points.len() - active,
            whole,
            mass,
        });
        sim.add_particles(&new, first_id)
    }
}

/// Scales the masses of `new` (a component woken whole, no boundary particle) to `mass` and
/// shifts their velocities by one vector so that their momentum is `mass · v_com`; returns
/// their mass. The velocity field v + ω × r of the lattice points already has that momentum to
/// within ω × (lattice centroid − centre of mass) · mass.
fn carry_body<const D: usize>(new: &mut [NewParticle<D>], mass: f64, v_com: &Vector3<f64>) -> f64 {
    let laid: f64 = new.iter().map(|q| q.m).sum();
    if !(laid > 0.0 && mass > 0.0) {
        return laid;
    }
    let scale = mass / laid;
    for q in new.iter_mut() {
        q.m *= scale;
    }
    let p: Vector3<f64> = new.iter().map(|q| pad(&q.v) * q.m).sum();
    let dv = (v_com * mass - p) / mass;
    for q in new.iter_mut() {
        for d in 0..D {
            q.v[d] += dv[d];
        }
    }
    mass
}

/// The entries of `a` at `keep`.
fn select<T: Copy>(a: &[T], keep: &[usize]) -> Vec<T> {
    keep.iter().map(|&i| a[i]).collect()
}

fn pad<const D: usize>(v: &Vector<D>) -> Vector3<f64> {
    Vector3::from_fn(|k, _| if k < D { v[k] } else { 0.0 })
}

fn motion(world: &RigidWorld, b: BodyId) -> Option<RigidMotion> {
    let com = world.com(b)?;
    let (v, w) = world.velocity(b)?;
    Some(RigidMotion { com, v, w })
}
