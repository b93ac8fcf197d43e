//! The freeze rule's geometry and mechanics (SPH → rigid, `docs/architecture.md`): the
//! rigid motion that best fits a fragment's particles, its mass properties, and its collider.
//!
//! **Fit.** For particles of masses m_i at x_i with velocities v_i (D ≤ 3, padded to 3D):
//!
//! ```text
//! M = Σ m_i,  X = Σ m_i x_i / M,  V = Σ m_i v_i / M,  r_i = x_i − X,
//! L = Σ m_i r_i × v_i,  I = Σ m_i (|r_i|² 1 − r_i r_iᵀ),  ω = I⁻¹ L.
//! ```
//!
//! V and ω minimise Σ m_i |v_i − V − ω × r_i|² (the rigid least-squares fit), so the rigid body
//! carries M, M V and L of the particles exactly, and its kinetic energy ½MV² + ½ω·Iω is the
//! rigid part of theirs: the rest, Σ ½ m_i |δv_i|² with δv_i = v_i − V − ω × r_i, is what the
//! freeze turns into heat (added to each particle's internal energy, ½|δv_i|² per unit mass).
//!
//! **Degenerate clouds.** A single particle, or particles on a line (or, in 2D, the in-plane
//! axes of a thin sliver), give I with zero (or tiny) eigenvalues, which rapier cannot
//! integrate. Each eigenvalue of I is clamped below at the particles' own inertia
//! I_self = Σ m_i s_i²/6 (a cube of side s about its centre); for a cloud of more than a few
//! particles in general position no eigenvalue is that small and I is used as it is. L has no
//! component along a zero eigenvector of the orbital I (L ⟂ the line of collinear points), so
//! the clamp never changes ω there.
//!
//! **Collider.** The convex hull of the particles, grown by half a particle spacing (parry's
//! round convex hull); in 2D the points are doubled at z = ±s/2 (a prism of one spacing, which
//! only other 2D bodies in the plane meet). A fragment whose hull is much larger than its
//! matter ([`MAX_HULL_FILL`]) is split along its longest axis into pieces whose hulls make a
//! compound, so a bent plate or a ring does not become a solid slab.

use crate::sph::Vector;
use nalgebra::{Matrix3, Point3, SymmetricEigen, Vector3};
use rapier3d_f64::prelude::SharedShape;

/// `v` padded with zeros to 3D.
pub fn pad<const D: usize>(v: &Vector<D>) -> Vector3<f64> {
    Vector3::from_fn(|k, _| if k < D { v[k] } else { 0.0 })
}

/// The rigid motion and mass properties fitted to a set of particles (module doc).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidFit {
    /// M, kg (per unit length in 2D).
    pub mass: f64,
    /// X, m.
    pub com: Point3<f64>,
    /// V, m/s.
    pub velocity: Vector3<f64>,
    /// L about X, kg m²/s.
    pub angular_momentum: Vector3<f64>,
    /// Inertia tensor about X in world axes (clamped, module doc), kg m².
    pub inertia: Matrix3<f64>,
    /// ω = I⁻¹ L, rad/s.
    pub omega: Vector3<f64>,
    /// √(Σ m_i |δv_i|² / M), the root-mean-square of the non-rigid velocity, m/s.
    pub residual_rms: f64,
    /// Σ ½ m_i |v_i|², J.
    pub kinetic: f64,
    /// ½ M V² + ½ ω·Iω, J.
    pub rigid_kinetic: f64,
    /// Σ m_i s_i²/6, the particles' own inertia (the clamp), kg m².
    pub own_inertia: f64,
    /// True when the clamp raised an eigenvalue (a point, a line: module doc).
    pub degenerate: bool,
}

/// Fits the rigid motion of particles at `x` (m) with velocities `v` (m/s), masses `m` and
/// spacings `s` (m). `None` for an empty set or a non-positive total mass.
pub fn fit_rigid(x: &[Vector3<f64>], v: &[Vector3<f64>], m: &[f64], s: &[f64]) -> Option<RigidFit> {
    let mass: f64 = m.iter().sum();
    if x.is_empty() || !(mass > 0.0) {
        return None;
    }
    let (mut first, mut mom) = (Vector3::zeros(), Vector3::zeros());
    for i in 0..x.len() {
        first += x[i] * m[i];
        mom += v[i] * m[i];
    }
    let com = first / mass;
    let vel = mom / mass;
    let (mut l, mut inertia, mut own, mut kinetic) = (Vector3::zeros(), Matrix3::zeros(), 0.0, 0.0);
    for i in 0..x.len() {
        let r = x[i] - com;
        l += r.cross(&v[i]) * m[i];
        inertia += (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * m[i];
        own += m[i] * s[i] * s[i] / 6.0;
        kinetic += 0.5 * m[i] * v[i].norm_squared();
    }
    let (inertia, degenerate) = clamp_inertia(inertia, own);
    let omega = inertia
        .try_inverse()
        .map_or_else(Vector3::zeros, |inv| inv * l);
    let mut residual = 0.0;
    for i in 0..x.len() {
        let dv = v[i] - vel - omega.cross(&(x[i] - com));
        residual += m[i] * dv.norm_squared();
    }
    Some(RigidFit {
        mass,
        com: Point3::from(com),
        velocity: vel,
        angular_momentum: l,
        inertia,
        omega,
        residual_rms: (residual / mass).sqrt(),
        kinetic,
        rigid_kinetic: 0.5 * mass * vel.norm_squared() + 0.5 * omega.dot(&(inertia * omega)),
        own_inertia: own,
        degenerate,
    })
}

/// `i` with every eigenvalue raised to at least `floor` (unchanged when none is below it),
/// and whether one was.
fn clamp_inertia(i: Matrix3<f64>, floor: f64) -> (Matrix3<f64>, bool) {
    let eig = SymmetricEigen::new(i);
    if eig.eigenvalues.iter().all(|&e| e >= floor) {
        return (i, false);
    }
    let d = eig.eigenvalues.map(|e| e.max(floor));
    (
        eig.eigenvectors * Matrix3::from_diagonal(&d) * eig.eigenvectors.transpose(),
        true,
    )
}

/// A hull whose volume exceeds this multiple of its matter's volume is split (module doc).
pub const MAX_HULL_FILL: f64 = 2.0;
/// Smallest number of particles in a piece of a split collider.
const MIN_PIECE: usize = 8;
/// Deepest splitting (at most 2^depth pieces).
const MAX_DEPTH: usize = 4;

/// The collider of a fragment whose particles sit at `local` (body frame, m) with spacings
/// `s` and volumes `vol` (m³ in 3D; m² in 2D, for a prism of unit length): round convex
/// hull(s) grown by half the largest spacing (module doc).
pub fn fragment_collider(
    local: &[Point3<f64>],
    s: &[f64],
    vol: &[f64],
    two_d: bool,
) -> SharedShape {
    let border = 0.5 * s.iter().copied().fold(0.0, f64::max);
    let idx: Vec<usize> = (0..local.len()).collect();
    let mut pieces = Vec::new();
    split_pieces(local, vol, &idx, two_d, border, 0, &mut pieces);
    if pieces.len() == 1 {
        let (c, sh) = pieces.remove(0);
        if c == rapier3d_f64::math::Vector::ZERO {
            return sh;
        }
        pieces.push((c, sh));
    }
    SharedShape::compound(
        pieces
            .into_iter()
            .map(|(c, sh)| (rapier3d_f64::math::Pose::from_translation(c), sh))
            .collect(),
    )
}

/// The round hull of `idx` about its own centre, or its split halves (module doc).
fn split_pieces(
    pts: &[Point3<f64>],
    vol: &[f64],
    idx: &[usize],
    two_d: bool,
    border: f64,
    depth: usize,
    out: &mut Vec<(rapier3d_f64::math::Vector, SharedShape)>,
) {
    // A piece of a compound sits about its own centre; an unsplit hull stays in the body frame.
    let n = idx.len() as f64;
    let centre = if depth == 0 {
        Vector3::zeros()
    } else {
        idx.iter().fold(Vector3::zeros(), |a, &i| a + pts[i].coords) / n
    };
    let mut hull_pts = Vec::with_capacity(idx.len() * if two_d { 2 } else { 1 });
    for &i in idx {
        let r = pts[i].coords - centre;
        if two_d {
            hull_pts.push(rapier3d_f64::math::Vector::new(r.x, r.y, -border));
            hull_pts.push(rapier3d_f64::math::Vector::new(r.x, r.y, border));
        } else {
            hull_pts.push(rapier3d_f64::math::Vector::new(r.x, r.y, r.z));
        }
    }
    let hull = SharedShape::round_convex_hull(&hull_pts, border);
    let c = rapier3d_f64::math::Vector::new(centre.x, centre.y, centre.z);
    let Some(hull) = hull else {
        // Too few or degenerate points (one particle, a line, a plane in 3D): the rounded box
        // of their extent.
        let (mut lo, mut hi) = (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        );
        for &i in idx {
            let r = pts[i].coords - centre;
            lo = lo.inf(&r);
            hi = hi.sup(&r);
        }
        let half = (hi - lo) * 0.5;
        let mid = (hi + lo) * 0.5;
        let hz = if two_d { border } else { half.z };
        let c = c + rapier3d_f64::math::Vector::new(mid.x, mid.y, mid.z);
        out.push((c, SharedShape::round_cuboid(half.x, half.y, hz, border)));
        return;
    };
    let matter: f64 =
        idx.iter().map(|&i| vol[i]).sum::<f64>() * if two_d { 2.0 * border } else { 1.0 };
    let hull_volume = hull.mass_properties(1.0).mass();
    if depth >= MAX_DEPTH || idx.len() < 2 * MIN_PIECE || hull_volume <= MAX_HULL_FILL * matter {
        out.push((c, hull));
        return;
    }
    // Split at the median along the longest axis of the extent.
    let (mut lo, mut hi) = (
        Vector3::repeat(f64::INFINITY),
        Vector3::repeat(f64::NEG_INFINITY),
    );
    for &i in idx {
        lo = lo.inf(&pts[i].coords);
        hi = hi.sup(&pts[i].coords);
    }
    let axis = (hi - lo).imax();
    let mut sorted = idx.to_vec();
    sorted.sort_by(|&a, &b| pts[a][axis].total_cmp(&pts[b][axis]).then(a.cmp(&b)));
    let (a, b) = sorted.split_at(sorted.len() / 2);
    split_pieces(pts, vol, a, two_d, border, depth + 1, out);
    split_pieces(pts, vol, b, two_d, border, depth + 1, out);
}

#[cfg(test)]
mod tests {
    use super::*;

    type Cloud = (Vec<Vector3<f64>>, Vec<Vector3<f64>>, Vec<f64>, Vec<f64>);

    fn cloud() -> Cloud {
        let (mut x, mut v, mut m) = (Vec::new(), Vec::new(), Vec::new());
        let w = Vector3::new(30.0, -20.0, 50.0);
        let vc = Vector3::new(1000.0, 200.0, -300.0);
        for i in 0..4 {
            for j in 0..3 {
                for k in 0..5 {
                    let p = Vector3::new(i as f64 * 1e-3, j as f64 * 1.1e-3, k as f64 * 0.9e-3);
                    x.push(p);
                    v.push(vc + w.cross(&p));
                    m.push(1e-6 * (1.0 + 0.1 * ((i + j + k) % 3) as f64));
                }
            }
        }
        let s = vec![1e-3; x.len()];
        (x, v, m, s)
    }

    #[test]
    fn rigid_motion_is_recovered_exactly() {
        let (x, v, m, s) = cloud();
        let f = fit_rigid(&x, &v, &m, &s).unwrap();
        assert!((f.omega - Vector3::new(30.0, -20.0, 50.0)).norm() < 1e-9);
        assert!(f.residual_rms < 1e-9);
        assert!((f.kinetic - f.rigid_kinetic).abs() < 1e-12 * f.kinetic);
    }

    #[test]
    fn fit_keeps_momenta_and_splits_energy() {
        let (x, mut v, m, s) = cloud();
        for (i, vi) in v.iter_mut().enumerate() {
            vi.x += 50.0 * ((i * 7 % 5) as f64 - 2.0);
        }
        let f = fit_rigid(&x, &v, &m, &s).unwrap();
        let p: Vector3<f64> = (0..x.len()).map(|i| v[i] * m[i]).sum();
        assert!((f.velocity * f.mass - p).norm() < 1e-14 * p.norm());
        assert!(
            (f.inertia * f.omega - f.angular_momentum).norm() < 1e-12 * f.angular_momentum.norm()
        );
        let heat: f64 = (0..x.len())
            .map(|i| {
                let dv = v[i] - f.velocity - f.omega.cross(&(x[i] - f.com.coords));
                0.5 * m[i] * dv.norm_squared()
            })
            .sum();
        assert!((f.kinetic - f.rigid_kinetic - heat).abs() < 1e-10 * f.kinetic);
        assert!(f.residual_rms > 10.0);
    }

    #[test]
    fn single_particle_gets_its_own_inertia() {
        let f = fit_rigid(&[Vector3::zeros()], &[Vector3::x()], &[2.0], &[0.1]).unwrap();
        let own = 2.0 * 0.01 / 6.0;
        assert!((f.inertia - Matrix3::identity() * own).norm() < 1e-15);
        assert_eq!(f.omega, Vector3::zeros());
        assert_eq!(f.residual_rms, 0.0);
    }

    #[test]
    fn colliders_cover_their_particles() {
        let (x, _, _, s) = cloud();
        let pts: Vec<Point3<f64>> = x.iter().map(|p| Point3::from(*p)).collect();
        let vol = vec![1e-9; pts.len()];
        let sh = fragment_collider(&pts, &s, &vol, false);
        let id = rapier3d_f64::math::Pose::IDENTITY;
        for p in &pts {
            let q = rapier3d_f64::math::Vector::new(p.x, p.y, p.z);
            assert!(sh.contains_point(&id, q));
        }
        // A single particle and an L-shaped 2D cloud (split into a compound).
        let one = fragment_collider(&[Point3::origin()], &[1e-3], &[1e-9], false);
        assert!(one.contains_point(&id, rapier3d_f64::math::Vector::new(4e-4, 0.0, 0.0)));
        let mut l = Vec::new();
        for i in 0..40 {
            l.push(Point3::new(i as f64 * 1e-3, 0.0, 0.0));
            l.push(Point3::new(0.0, (i + 1) as f64 * 1e-3, 0.0));
        }
        let sl = vec![1e-3; l.len()];
        let vl = vec![1e-6; l.len()];
        let sh = fragment_collider(&l, &sl, &vl, true);
        assert!(sh.as_compound().is_some());
        for p in &l {
            assert!(sh.contains_point(&id, rapier3d_f64::math::Vector::new(p.x, p.y, 0.0)));
        }
        assert!(!sh.contains_point(&id, rapier3d_f64::math::Vector::new(0.02, 0.02, 0.0)));
    }
}
