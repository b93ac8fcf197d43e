//! Rigid planar walls by mirror ghost particles (`[[walls]]`).
//!
//! A wall is a plane through a point p with a unit normal n pointing into the matter. Every
//! particle j within reach of a wall has a ghost j′, its mirror image, regenerated at every
//! force evaluation from j's current state (Libersky, Petschek, Carney, Hipp & Allahdadi 1993,
//! J. Comput. Phys. 109, 67, §3 "ghost particles"; Monaghan 1994, J. Comput. Phys. 110, 399,
//! §3; Randles & Libersky 1996, §4.1):
//!
//! - x_j′ = x_j − 2 d_j n, d_j = (x_j − p)·n;
//! - free slip: v_j′ = v_j − 2 (v_j·n) n (the normal velocity reversed, the tangential kept);
//!   no slip: v_j′ = −v_j (the wall at rest);
//! - m, ρ, p, c, e, h as j's; the deviatoric stress reflected, S_j′ = R S_j R with
//!   R = I − 2 n nᵀ.
//!
//! The ghost j′ enters particle i's sums like any neighbour (summation density, momentum,
//! energy, continuity, velocity gradient, the time-step vote) but receives nothing: it is not
//! integrated. For a free-slip wall the result is, up to the order of summation, the run of the
//! mirror-symmetric problem with a mirror body (twice the particles), which the validation
//! decks used before; the wall's force on the matter is the mirror body's. Total energy is
//! conserved by a free-slip wall as by the mirror body (every pair term of the mirror problem
//! has its image); a no-slip wall takes the work of the viscous shear at the wall.
//!
//! Which ghosts reach i: for i and j on the matter's side, |x_i − x_j′| ≥ |x_i − x_j|, so every
//! ghost within the support of i is the image of i itself or of one of i's neighbours, and the
//! ghost pass walks i's neighbour list. A particle that crosses a wall in a drift is reflected
//! back (position and normal velocity, [`reflect`]), so that this holds.
//!
//! Limits: each wall mirrors the matter alone, so at the corner of two walls the doubly
//! mirrored ghosts are missing (a 90° corner is then a little leaky); the solid loop's
//! kernel-gradient correction and Monaghan's artificial stress have no ghost terms, and the deck
//! refuses them with walls (the fluid loop's corrected gradient has them,
//! [`super::gradient`]).

use super::compatible::{PairShare, PairWork};
use super::equations::ForceOptions;
use super::gradient::Correction;
use super::kernel::KernelShape;
use super::neighbors::NeighborList;
use super::particles::{Particles, Vector};
use super::solid::{BodyContact, InterfaceForm, SolidOptions};
use super::stress::{effective_stress, Matrix, StressFields};
use super::switches::ViscosityScale;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The tangential condition of a wall (`walls[k].condition`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WallCondition {
    /// Free slip: the ghosts keep the tangential velocity (default).
    #[default]
    FreeSlip,
    /// No slip: the ghosts move opposite to their images.
    NoSlip,
}

/// One wall: a point, the unit normal into the matter (first D components used).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Wall {
    /// A point of the plane, m.
    pub point: [f64; 3],
    /// Unit normal pointing into the matter.
    pub normal: [f64; 3],
    /// Tangential condition.
    pub condition: WallCondition,
}

/// Largest number of walls of a deck (a box has six).
pub const MAX_WALLS: usize = 6;

/// The walls of a scene, at most [`MAX_WALLS`] (a copyable list, part of the solver options).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Walls {
    list: [Wall; MAX_WALLS],
    len: usize,
}

impl Walls {
    /// The walls of `walls`; `None` when there are more than [`MAX_WALLS`] or a normal is zero
    /// or not finite (the deck check refuses both first). Normals are scaled to unit length.
    pub fn new(walls: &[Wall]) -> Option<Self> {
        if walls.len() > MAX_WALLS {
            return None;
        }
        let mut out = Walls::default();
        for w in walls {
            let len = w.normal.iter().map(|c| c * c).sum::<f64>().sqrt();
            if !(len > 0.0 && len.is_finite()) {
                return None;
            }
            let mut unit = *w;
            unit.normal = w.normal.map(|c| c / len);
            out.list[out.len] = unit;
            out.len += 1;
        }
        Some(out)
    }

    /// The walls, in deck order.
    pub fn as_slice(&self) -> &[Wall] {
        &self.list[..self.len]
    }

    /// True when the scene has no wall.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// A wall in dimension D: point, unit normal, reflection R = I − 2 n nᵀ.
struct Plane<const D: usize> {
    point: Vector<D>,
    normal: Vector<D>,
    reflect: Matrix<D>,
    no_slip: bool,
}

impl<const D: usize> Plane<D> {
    fn of(w: &Wall) -> Self {
        let point = Vector::<D>::from_fn(|k, _| w.point[k]);
        let normal = Vector::<D>::from_fn(|k, _| w.normal[k]);
        Plane {
            point,
            normal,
            reflect: Matrix::<D>::identity() - normal * normal.transpose() * 2.0,
            no_slip: w.condition == WallCondition::NoSlip,
        }
    }
    /// Signed distance to the plane, positive on the matter's side.
    fn distance(&self, x: &Vector<D>) -> f64 {
        (x - self.point).dot(&self.normal)
    }
    fn image(&self, x: &Vector<D>) -> Vector<D> {
        x - self.normal * (2.0 * self.distance(x))
    }
    fn ghost_velocity(&self, v: &Vector<D>) -> Vector<D> {
        if self.no_slip {
            -v
        } else {
            v - self.normal * (2.0 * v.dot(&self.normal))
        }
    }
}

/// The map M of each wall from a particle's velocity to its ghost's: the reflection (free slip)
/// or −I (no slip).
pub fn ghost_velocity_maps<const D: usize>(walls: &Walls) -> Vec<Matrix<D>> {
    planes::<D>(walls)
        .iter()
        .map(|pl| {
            if pl.no_slip {
                -Matrix::<D>::identity()
            } else {
                pl.reflect
            }
        })
        .collect()
}

fn planes<const D: usize>(walls: &Walls) -> Vec<Plane<D>> {
    walls.as_slice().iter().map(Plane::of).collect()
}

/// The particles within `reach` of a plane (not fixed), and the largest h.
fn near<const D: usize>(p: &Particles<D>, plane: &Plane<D>) -> Vec<usize> {
    let reach = 2.0 * p.h.iter().copied().fold(0.0, f64::max);
    (0..p.len())
        .filter(|&i| !p.fixed[i] && plane.distance(&p.x[i]) < reach)
        .collect()
}

/// i itself, then i's neighbours: the particles whose ghosts may reach i.
fn sources<'a>(i: usize, nl: &'a NeighborList) -> impl Iterator<Item = usize> + 'a {
    std::iter::once(i).chain(nl.of(i).iter().map(|&j| j as usize))
}

/// Adds the ghosts' terms m_j W(|x_i − x_j′|, h_ij) to the summation density of every particle.
pub fn add_ghost_density<const D: usize, K: KernelShape>(
    p: &mut Particles<D>,
    nl: &NeighborList,
    walls: &Walls,
) {
    for plane in planes::<D>(walls) {
        let idx = near(p, &plane);
        let add: Vec<f64> = {
            let (x, m, h) = (&p.x, &p.m, &p.h);
            idx.par_iter()
                .map(|&i| {
                    sources(i, nl)
                        .map(|j| {
                            let r = (x[i] - plane.image(&x[j])).norm();
                            m[j] * K::w(r, 0.5 * (h[i] + h[j]), D)
                        })
                        .sum()
                })
                .collect()
        };
        for (&i, a) in idx.iter().zip(add) {
            p.rho[i] += a;
        }
    }
}

/// Adds the ghosts' terms −V_j ∇_i W_ij′ ⊗ x_ij′ to the moment matrices M_i of the corrected
/// gradient ([`super::gradient`]; `m` in slot order).
pub fn add_ghost_moments<const D: usize, K: KernelShape>(
    p: &Particles<D>,
    nl: &NeighborList,
    walls: &Walls,
    m: &mut [Matrix<D>],
) {
    for plane in planes::<D>(walls) {
        let idx = near(p, &plane);
        let add: Vec<Matrix<D>> = {
            let (x, mass, rho, h) = (&p.x, &p.m, &p.rho, &p.h);
            idx.par_iter()
                .map(|&i| {
                    let mut mi = Matrix::<D>::zeros();
                    for j in sources(i, nl) {
                        let dx = x[i] - plane.image(&x[j]);
                        let r2 = dx.norm_squared();
                        let hij = 0.5 * (h[i] + h[j]);
                        if r2 == 0.0 || r2 >= 4.0 * hij * hij {
                            continue;
                        }
                        let r = r2.sqrt();
                        let grad = dx * (K::dw_dr(r, hij, D) / r);
                        mi -= grad * dx.transpose() * (mass[j] / rho[j]);
                    }
                    mi
                })
                .collect()
        };
        for (&i, a) in idx.iter().zip(add) {
            m[i] += a;
        }
    }
}

/// One particle's ghost sums.
#[derive(Clone)]
struct GhostSums<const D: usize> {
    a: Vector<D>,
    de: f64,
    /// The conductivity part of `de` (compatible energy keeps it apart).
    de_other: f64,
    /// The ghost pairs' shares of the work, when recorded ([`super::compatible`]).
    row: Vec<PairShare<D>>,
    drho: f64,
    mu_max: f64,
    vrel_max: f64,
    grad_v: Matrix<D>,
}

/// Adds the ghosts' terms of momentum, energy, continuity (and dh/dt), the velocity gradient
/// (solids) and the time-step vote, with the pair forms of [`super::equations::forces`] and
/// [`super::solid::solid_forces`]: σ = −p I for fluids, σ = −p I + S with damage for solids.
pub fn add_ghost_forces<const D: usize, K: KernelShape>(
    p: &mut Particles<D>,
    st: Option<&mut StressFields<D>>,
    nl: &NeighborList,
    g: &GhostOptions<'_, D>,
    walls: &Walls,
    work: Option<&mut PairWork<D>>,
) {
    let mut st = st;
    let mut work = work;
    let opt = g.forces;
    let ctx = GhostCtx {
        opt,
        solid: g.solid,
        scale: g.scale,
        gradient: g.gradient,
        record: work.is_some(),
    };
    for (k, plane) in planes::<D>(walls).iter().enumerate() {
        let idx = near(p, plane);
        let kind = k as u8 + 1;
        let sums: Vec<GhostSums<D>> = idx
            .par_iter()
            .map(|&i| ghost_sums::<D, K>(p, st.as_deref(), nl, &ctx, plane, i, kind))
            .collect();
        for (&i, s) in idx.iter().zip(sums) {
            if let Some(w) = work.as_deref_mut() {
                w.rows[i].extend_from_slice(&s.row);
                w.other[i] += s.de_other;
            }
            p.dvdt[i] += s.a;
            p.dedt[i] += s.de;
            p.drhodt[i] += s.drho;
            p.mu_max[i] = p.mu_max[i].max(s.mu_max);
            p.vrel_max[i] = p.vrel_max[i].max(s.vrel_max);
            if opt.variable_h && opt.integrate_h {
                p.dhdt[i] = -p.h[i] / (D as f64 * p.rho[i]) * p.drhodt[i];
            }
            if let Some(st) = st.as_deref_mut() {
                st.grad_v[i] += s.grad_v;
            }
        }
    }
}

/// σ_k/ρ_k² of particle k (−p/ρ² I without strength).
fn sigma_over_rho2<const D: usize>(
    p: &Particles<D>,
    st: Option<&StressFields<D>>,
    k: usize,
) -> Matrix<D> {
    let sig = match st {
        Some(st) => effective_stress(p.p[k], &st.s[k], st.damage[k]),
        None => -Matrix::<D>::identity() * p.p[k],
    };
    sig / (p.rho[k] * p.rho[k])
}

/// The options of a ghost pass ([`add_ghost_forces`]): those of the pair loops.
pub struct GhostOptions<'a, const D: usize> {
    /// Viscosity, conductivity, variable h, interface form.
    pub forces: &'a ForceOptions,
    /// Body contact of solids.
    pub solid: &'a SolidOptions,
    /// The viscosity switches' factors of this evaluation.
    pub scale: &'a ViscosityScale,
    /// The fluid loop's gradient correction of this evaluation ([`super::gradient`]).
    pub gradient: &'a Correction<D>,
}

/// The options of a ghost pass, with whether it records the pairs' work.
struct GhostCtx<'a, const D: usize> {
    opt: &'a ForceOptions,
    solid: &'a SolidOptions,
    scale: &'a ViscosityScale,
    gradient: &'a Correction<D>,
    /// Record the pairs' shares of the work (compatible energy).
    record: bool,
}

/// The sums over the ghosts that reach particle i.
fn ghost_sums<const D: usize, K: KernelShape>(
    p: &Particles<D>,
    st: Option<&StressFields<D>>,
    nl: &NeighborList,
    ctx: &GhostCtx<'_, D>,
    plane: &Plane<D>,
    i: usize,
    kind: u8,
) -> GhostSums<D> {
    let GhostCtx {
        opt,
        solid,
        scale,
        gradient,
        record,
    } = *ctx;
    let mut s = GhostSums {
        a: Vector::<D>::zeros(),
        de: 0.0,
        de_other: 0.0,
        row: Vec::new(),
        drho: 0.0,
        mu_max: 0.0,
        vrel_max: 0.0,
        grad_v: Matrix::<D>::zeros(),
    };
    let visc = opt.viscosity;
    let visc_on = !visc.is_off();
    // Frictionless contact is a pair form of the solid loop only (the fluid loop has none).
    let frictionless = st.is_some() && solid.body_contact == BodyContact::Frictionless;
    let volume_form = opt.interface == InterfaceForm::Volume;
    let (xi, vi, hi, rhoi) = (p.x[i], p.v[i], p.h[i], p.rho[i]);
    let sig_i = sigma_over_rho2(p, st, i);
    let contact = |k: usize| -(p.p[k].max(0.0) / (p.rho[k] * p.rho[k]));
    for j in sources(i, nl) {
        let dx = xi - plane.image(&p.x[j]);
        let r2 = dx.norm_squared();
        let hij = 0.5 * (hi + p.h[j]);
        if r2 == 0.0 || r2 >= 4.0 * hij * hij {
            continue;
        }
        let r = r2.sqrt();
        let grad = gradient.ghost_pair(i, j, &plane.reflect, dx * (K::dw_dr(r, hij, D) / r));
        let dv = vi - plane.ghost_velocity(&p.v[j]);
        let across = frictionless && p.body[i] != p.body[j];
        let (mut sig_ii, mut sig_g) = if across {
            let id = Matrix::<D>::identity();
            (id * contact(i), id * contact(j))
        } else {
            let sj = sigma_over_rho2(p, st, j);
            (sig_i, plane.reflect * sj * plane.reflect)
        };
        let volume_pair = volume_form && p.material[i] != p.material[j];
        if volume_pair {
            let q = rhoi / p.rho[j];
            sig_ii *= q;
            sig_g /= q;
        }
        let mut pij = 0.0;
        if visc_on {
            let (pi, mu) = visc.pi(
                dv.dot(&dx),
                r2,
                hij,
                0.5 * (p.c[i] + p.c[j]),
                0.5 * (rhoi + p.rho[j]),
            );
            // The ghost of j carries j's switch factors.
            pij = pi * scale.pair(i, j);
            s.mu_max = s.mu_max.max(-mu);
        }
        let mj = p.m[j];
        if let (Some(k), None) = (&opt.conductivity, st) {
            let rho_mean = 0.5 * (rhoi + p.rho[j]);
            let cond = mj
                * k.de(
                    p.e[i] - p.e[j],
                    p.p[i] - p.p[j],
                    rho_mean,
                    K::dw_dr(r, hij, D),
                );
            s.de += cond;
            s.de_other += cond;
        }
        let ti = sig_ii * grad;
        let force = ti + sig_g * grad - grad * pij;
        s.a += force * mj;
        s.de -= mj * dv.dot(&(ti - grad * (0.5 * pij)));
        if record {
            s.row
                .push((j as u32, kind, (ti - grad * (0.5 * pij)) * (-mj)));
        }
        let dv_grad = dv.dot(&grad);
        s.drho += if volume_pair {
            rhoi * mj / p.rho[j] * dv_grad
        } else {
            mj * dv_grad
        };
        s.vrel_max = s.vrel_max.max(dv.norm());
        if st.is_some() && !across {
            s.grad_v -= dv * grad.transpose() * (mj / p.rho[j]);
        }
    }
    s
}

/// Reflects every moving particle that a drift took behind a wall back to the matter's side:
/// position mirrored, the normal component of its velocity (and of its half-step velocity
/// `v_half`, when kept) reversed, as a specular bounce.
pub fn reflect<const D: usize>(p: &mut Particles<D>, v_half: &mut [Vector<D>], walls: &Walls) {
    for plane in planes::<D>(walls) {
        for i in 0..p.len() {
            if p.fixed[i] {
                continue;
            }
            let d = plane.distance(&p.x[i]);
            if d >= 0.0 {
                continue;
            }
            p.x[i] -= plane.normal * (2.0 * d);
            let n = plane.normal;
            let vn = p.v[i].dot(&n);
            if vn < 0.0 {
                p.v[i] -= n * (2.0 * vn);
            }
            if let Some(vh) = v_half.get_mut(i) {
                let vn = vh.dot(&n);
                if vn < 0.0 {
                    *vh -= n * (2.0 * vn);
                }
            }
        }
    }
}
