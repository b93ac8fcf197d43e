//! The lane loops of [`super`] against the pair-by-pair formulas of [`crate::sph::solid`]'s
//! module doc (a gather oracle: every particle over its whole list, nalgebra matrices), on
//! random clouds in 2D and 3D with two bodies and two materials, for every combination of
//! gradient correction, body contact, interface form, artificial stress and viscosity
//! switches; and the variants of every instruction set give the same bits.

use super::*;
use crate::sph::equations::ForceOptions;
use crate::sph::kernel::{CubicSpline, WendlandC2};
use crate::sph::neighbors::{find_neighbors, sort_by_cell, NeighborList};
use crate::sph::particles::{NewParticle, Particles};
use crate::sph::solid::{
    solid_forces_in, symmetric_eigen, ArtificialStress, BodyContact, InterfaceForm, SolidOptions,
};
use crate::sph::stress::{effective_stress, StressFields};
use crate::sph::switches::ViscosityScale;

struct Rng(u64);
impl Rng {
    fn f(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn cloud<const D: usize>(n: usize, seed: u64) -> (Particles<D>, StressFields<D>) {
    let mut rng = Rng(seed);
    let mut p = Particles::<D>::default();
    let side = (n as f64).powf(1.0 / D as f64).ceil() as usize;
    for k in 0..n {
        let mut x = Vector::<D>::zeros();
        let mut c = k;
        for a in 0..D {
            x[a] = (c % side) as f64 + 0.3 * (rng.f() - 0.5);
            c /= side;
        }
        let mut v = Vector::<D>::zeros();
        for a in 0..D {
            v[a] = 2.0 * (rng.f() - 0.5);
        }
        p.push(NewParticle {
            material: u32::from(rng.f() < 0.4),
            body: u32::from(x[0] > side as f64 / 2.0),
            fixed: false,
            x,
            v,
            m: 1.0 + 0.5 * rng.f(),
            rho: 1.0 + 0.3 * rng.f(),
            e: 0.0,
            h: 0.8 + 0.1 * rng.f(),
        });
    }
    for i in 0..p.len() {
        p.p[i] = rng.f() - 0.3;
        p.c[i] = 1.0 + rng.f();
    }
    let mut st = StressFields::<D>::new((0..p.len()).map(|_| 0.9 + 0.2 * rng.f()).collect());
    for i in 0..p.len() {
        let mut s = Matrix::<D>::zeros();
        for a in 0..D {
            for b in a..D {
                let v = rng.f() - 0.5;
                s[(a, b)] = v;
                s[(b, a)] = v;
            }
        }
        st.s[i] = s;
        st.damage[i] = if rng.f() < 0.2 { rng.f() } else { 0.0 };
    }
    (p, st)
}

/// The module doc of `solid`, pair by pair, from each side (the oracle).
#[allow(clippy::too_many_arguments)]
fn oracle<const D: usize, K: KernelShape>(
    p: &Particles<D>,
    st: &StressFields<D>,
    nl: &NeighborList,
    opt: &ForceOptions,
    solid: &SolidOptions,
    scale: &ViscosityScale,
) -> Vec<PairSums<D>> {
    let n = p.len();
    let sig: Vec<Matrix<D>> = (0..n)
        .map(|i| effective_stress(p.p[i], &st.s[i], st.damage[i]) / (p.rho[i] * p.rho[i]))
        .collect();
    let rt: Vec<Matrix<D>> = (0..n)
        .map(|i| {
            let mut r = Matrix::<D>::zeros();
            if let Some(a) = solid.artificial_stress {
                let (lam, q) = symmetric_eigen(effective_stress(p.p[i], &st.s[i], st.damage[i]));
                for k in 0..D {
                    if lam[k] > 0.0 {
                        let qa = q.column(k);
                        r -= qa * qa.transpose() * (a.epsilon * lam[k] / (p.rho[i] * p.rho[i]));
                    }
                }
            }
            r
        })
        .collect();
    let binv: Vec<Matrix<D>> = (0..n)
        .map(|i| {
            if !solid.corrected_gradient {
                return Matrix::<D>::identity();
            }
            let mut b = Matrix::<D>::zeros();
            for &j in nl.of(i) {
                let j = j as usize;
                if solid.body_contact == BodyContact::Frictionless && p.body[i] != p.body[j] {
                    continue;
                }
                let dx = p.x[i] - p.x[j];
                let r = dx.norm();
                let g = dx * (K::dw_dr(r, 0.5 * (p.h[i] + p.h[j]), D) / r);
                b -= dx * g.transpose() * (p.m[j] / p.rho[j]);
            }
            b.try_inverse().unwrap().transpose()
        })
        .collect();
    (0..n)
        .map(|i| {
            let mut s = PairSums::<D>::zero();
            for &j in nl.of(i) {
                let j = j as usize;
                let dx = p.x[i] - p.x[j];
                let dv = p.v[i] - p.v[j];
                let r = dx.norm();
                let hij = 0.5 * (p.h[i] + p.h[j]);
                let g = dx * (K::dw_dr(r, hij, D) / r);
                let (gi, gj) = (binv[i] * g, binv[j] * g);
                let across =
                    solid.body_contact == BodyContact::Frictionless && p.body[i] != p.body[j];
                let contact = |k: usize| -(p.p[k].max(0.0) / (p.rho[k] * p.rho[k]));
                let (mut si, mut sj) = if across {
                    (
                        Matrix::<D>::identity() * contact(i),
                        Matrix::<D>::identity() * contact(j),
                    )
                } else {
                    (sig[i], sig[j])
                };
                let volume =
                    opt.interface == InterfaceForm::Volume && p.material[i] != p.material[j];
                if volume {
                    si *= p.rho[i] / p.rho[j];
                    sj *= p.rho[j] / p.rho[i];
                }
                let (pij, mu) = opt.viscosity.pi(
                    dv.dot(&dx),
                    r * r,
                    hij,
                    0.5 * (p.c[i] + p.c[j]),
                    0.5 * (p.rho[i] + p.rho[j]),
                );
                let mut sym = -Matrix::<D>::identity() * (pij * scale.pair(i, j));
                if let (Some(a), false) = (solid.artificial_stress, across) {
                    let dp = 0.5 * (st.spacing[i] + st.spacing[j]);
                    let f = K::w(r, hij, D) / K::w(dp, hij, D);
                    sym += (rt[i] + rt[j]) * f.powf(a.n);
                }
                let force = si * gi + sj * gj + sym * g;
                let work = si * gi + sym * g * 0.5;
                s.a += force * p.m[j];
                s.de -= p.m[j] * dv.dot(&work);
                s.drho += if volume {
                    p.rho[i] * p.m[j] / p.rho[j] * dv.dot(&g)
                } else {
                    p.m[j] * dv.dot(&g)
                };
                s.mu_max = s.mu_max.max(-mu);
                s.vrel2_max = s.vrel2_max.max(dv.norm_squared());
                if !across {
                    s.grad_v -= dv * gi.transpose() * (p.m[j] / p.rho[j]);
                }
            }
            s
        })
        .collect()
}

fn close(a: f64, b: f64, scale: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-11 * scale,
        "{what}: {a} vs {b} (scale {scale})"
    );
}

fn check<const D: usize, K: KernelShape>(n: usize, seed: u64) {
    for corrected in [false, true] {
        for contact in [BodyContact::Continuum, BodyContact::Frictionless] {
            for interface in [InterfaceForm::Mass, InterfaceForm::Volume] {
                for art_n in [None, Some(4.0), Some(3.0)] {
                    let (mut p, mut st) = cloud::<D>(n, seed);
                    let (grid, perm) = sort_by_cell(&mut p);
                    if let Some(perm) = &perm {
                        st.permute(perm);
                    }
                    let nl = find_neighbors(&p, &grid);
                    let opt = ForceOptions {
                        viscosity: Default::default(),
                        variable_h: false,
                        integrate_h: false,
                        interface,
                        conductivity: None,
                        gradient: Default::default(),
                    };
                    let solid = SolidOptions {
                        corrected_gradient: corrected,
                        artificial_stress: art_n.map(|n| ArtificialStress { epsilon: 0.3, n }),
                        body_contact: contact,
                    };
                    let scale = ViscosityScale {
                        alpha: (0..p.len())
                            .map(|i| 0.5 + 0.5 * ((i * 7) % 5) as f64 / 4.0)
                            .collect(),
                        balsara: if art_n.is_some() {
                            (0..p.len()).map(|i| ((i * 3) % 4) as f64 / 3.0).collect()
                        } else {
                            Vec::new()
                        },
                    };
                    let want = oracle::<D, K>(&p, &st, &nl, &opt, &solid, &scale);
                    let mut work = SolidWork::default();
                    solid_forces_in::<D, K>(&mut p, &mut st, &nl, &opt, &solid, &scale, &mut work);
                    let tag = format!("D={D} {corrected} {contact:?} {interface:?} {art_n:?}");
                    let sa = want.iter().map(|s| s.a.norm()).fold(0.0, f64::max);
                    let se = want.iter().map(|s| s.de.abs()).fold(0.0, f64::max);
                    let sr = want.iter().map(|s| s.drho.abs()).fold(0.0, f64::max);
                    let sg = want.iter().map(|s| s.grad_v.norm()).fold(0.0, f64::max);
                    for (i, w) in want.iter().enumerate() {
                        for a in 0..D {
                            close(p.dvdt[i][a], w.a[a], sa, &format!("{tag} a {i}"));
                        }
                        close(p.dedt[i], w.de, se, &format!("{tag} de {i}"));
                        close(p.drhodt[i], w.drho, sr, &format!("{tag} drho {i}"));
                        close(p.mu_max[i], w.mu_max, 1.0, &format!("{tag} mu {i}"));
                        close(
                            p.vrel_max[i],
                            w.vrel2_max.sqrt(),
                            1.0,
                            &format!("{tag} vrel {i}"),
                        );
                        for (x, y) in st.grad_v[i].iter().zip(w.grad_v.iter()) {
                            close(*x, *y, sg, &format!("{tag} L {i}"));
                        }
                    }
                    // Every instruction-set variant gives the same bits.
                    let pk = &work.packed;
                    for isa in [Isa::Baseline, Isa::Avx2, Isa::Avx512] {
                        if isa != Isa::Baseline && Isa::detect() == Isa::Baseline {
                            continue;
                        }
                        if isa == Isa::Avx512 && Isa::detect() != Isa::Avx512 {
                            continue;
                        }
                        let prm = PairParams {
                            visc: opt.viscosity,
                            visc_on: true,
                            art_n,
                            frictionless: contact == BodyContact::Frictionless,
                            volume_form: interface == InterfaceForm::Volume,
                            switches: true,
                        };
                        let mut out = Vec::new();
                        crate::sph::pairs::accumulate_into(
                            p.len(),
                            &nl,
                            &mut out,
                            |i, up, sums: &mut StripSums<'_, PairSums<D>>, sc: &mut PairScratch| {
                                visit_with::<D, K>(isa, i, up, sums, sc, pk, &work.xh, &[], &prm);
                            },
                        );
                        if !corrected {
                            for (i, s) in out.iter().enumerate() {
                                assert_eq!(s.a, work.sums[i].a, "{tag} {isa:?}");
                                assert_eq!(s.grad_v, work.sums[i].grad_v, "{tag} {isa:?}");
                                assert_eq!(
                                    s.de.to_bits(),
                                    work.sums[i].de.to_bits(),
                                    "{tag} {isa:?}"
                                );
                            }
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn lane_loops_match_the_pair_formulas_in_2d() {
    check::<2, CubicSpline>(700, 3);
}

#[test]
fn lane_loops_match_the_pair_formulas_in_3d() {
    check::<3, WendlandC2>(600, 4);
}

#[test]
fn the_upper_lists_are_the_tails_of_the_lists() {
    let (mut p, _) = cloud::<3>(800, 9);
    let (grid, _) = sort_by_cell(&mut p);
    let mut nl = find_neighbors(&p, &grid);
    let stored: Vec<Vec<u32>> = (0..p.len()).map(|i| nl.upper_of(i).to_vec()).collect();
    nl.upper.clear();
    for (i, s) in stored.iter().enumerate() {
        assert_eq!(nl.upper_of(i), &s[..], "slot {i}");
        assert!(s.iter().all(|&j| j as usize > i));
        assert_eq!(
            nl.of(i).iter().filter(|&&j| j as usize > i).count(),
            s.len()
        );
    }
}
