//! Pair forces are antisymmetric: total momentum is conserved to round-off; and a run gives the
//! same particles bit for bit on 1 and 2 threads.
use super::neighbors::{cloud, Rng};
use breakup::material::MaterialLibrary;
use breakup::sph::equations::{forces, update_eos, ForceOptions};
use breakup::sph::kernel::{CubicSpline, WendlandC2};
use breakup::sph::neighbors::{find_neighbors, sort_by_cell};
use breakup::sph::viscosity::Viscosity;
use breakup::sph::Vector;

fn momentum_rate<const D: usize, K: breakup::sph::kernel::KernelShape>() -> (f64, f64) {
    let mut p = cloud::<D>(600, 7, 0.5);
    let mut rng = Rng(99);
    for i in 0..p.len() {
        for k in 0..D {
            p.v[i][k] = 100.0 * (rng.next_f64() - 0.5);
        }
        p.rho[i] = 2700.0 * (1.0 + 0.1 * rng.next_f64());
        p.m[i] = 1e-3 * (1.0 + rng.next_f64());
        p.e[i] = 1e5 * rng.next_f64();
    }
    let lib = MaterialLibrary::builtin().unwrap();
    let mats = vec![lib.get("al2024").unwrap().clone()];
    let (grid, _) = sort_by_cell(&mut p);
    let nl = find_neighbors(&p, &grid);
    update_eos(&mut p, &mats);
    let opt = ForceOptions {
        viscosity: Viscosity::default(),
        variable_h: false,
        integrate_h: false,
        interface: Default::default(),
        conductivity: None,
        gradient: Default::default(),
    };
    forces::<D, K>(&mut p, &nl, &opt);
    let mut total = Vector::<D>::zeros();
    let mut scale = 0.0;
    for i in 0..p.len() {
        total += p.dvdt[i] * p.m[i];
        scale += (p.dvdt[i] * p.m[i]).norm();
    }
    (total.norm(), scale)
}

#[test]
fn total_momentum_is_conserved_to_round_off() {
    for (d, (err, scale)) in [
        (1, momentum_rate::<1, CubicSpline>()),
        (2, momentum_rate::<2, CubicSpline>()),
        (3, momentum_rate::<3, CubicSpline>()),
        (2, momentum_rate::<2, WendlandC2>()),
    ] {
        println!(
            "{d}D: |Σ m a| = {err:.3e}, Σ |m a| = {scale:.3e}, ratio {:.3e}",
            err / scale
        );
        assert!(scale > 0.0);
        assert!(err <= 1e-12 * scale, "{d}D: {err} vs {scale}");
    }
}

fn run_on(threads: usize) -> breakup::sph::Particles<2> {
    let text = include_str!("../../decks/impact_2d.toml");
    let path = std::path::Path::new("decks/impact_2d.toml");
    let mut value = breakup::deck::parse_value(path, text).unwrap();
    breakup::deck::set_key(&mut value, "bodies[0].spacing", toml::Value::from(5e-4)).unwrap();
    breakup::deck::set_key(&mut value, "bodies[1].spacing", toml::Value::from(5e-4)).unwrap();
    let deck = breakup::deck::from_value(path, value).unwrap();
    let scene = breakup::deck::build_scene(path, deck).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut sim = breakup::validate::simulation::<2>(&scene).unwrap();
        for _ in 0..40 {
            sim.step(f64::INFINITY).unwrap();
        }
        sim.particles
    })
}

#[test]
fn one_thread_equals_two_threads_bit_for_bit() {
    let a = run_on(1);
    let b = run_on(2);
    assert!(a.len() > 500);
    assert_eq!(a.id, b.id);
    for i in 0..a.len() {
        for k in 0..2 {
            assert_eq!(a.x[i][k].to_bits(), b.x[i][k].to_bits(), "x of slot {i}");
            assert_eq!(a.v[i][k].to_bits(), b.v[i][k].to_bits(), "v of slot {i}");
        }
        assert_eq!(a.rho[i].to_bits(), b.rho[i].to_bits());
        assert_eq!(a.e[i].to_bits(), b.e[i].to_bits());
    }
}

/// Σ m a and Σ m (de/dt + v · a) of the solid pair loop on a random cloud of two bodies with
/// random deviatoric stress, for each combination of gradient correction, body contact and
/// interface form (two materials, aluminium and steel, mixed at random so that most particles
/// have neighbours of the other).
#[test]
fn solid_forces_conserve_momentum_and_energy_with_correction_and_contact() {
    use breakup::sph::solid::{solid_forces, BodyContact, InterfaceForm, SolidOptions};
    use breakup::sph::stress::{Matrix, StressFields};
    let lib = MaterialLibrary::builtin().unwrap();
    let mats = vec![
        lib.get("al2024").unwrap().clone(),
        lib.get("steel_4340").unwrap().clone(),
    ];
    let forms = [InterfaceForm::Mass, InterfaceForm::Volume];
    for (corrected, contact, interface) in [false, true].into_iter().flat_map(|c| {
        [BodyContact::Continuum, BodyContact::Frictionless]
            .into_iter()
            .flat_map(move |b| forms.into_iter().map(move |f| (c, b, f)))
    }) {
        {
            let mut p = cloud::<2>(500, 11, 0.5);
            let mut rng = Rng(5);
            for i in 0..p.len() {
                for k in 0..2 {
                    p.v[i][k] = 100.0 * (rng.next_f64() - 0.5);
                }
                p.material[i] = u32::from(rng.next_f64() < 0.5);
                p.rho[i] = mats[p.material[i] as usize].rho0 * (0.9 + 0.2 * rng.next_f64());
                p.m[i] = 1e-3 * (1.0 + rng.next_f64());
                p.e[i] = 1e5 * rng.next_f64();
                p.body[i] = u32::from(p.x[i][0] > 0.5);
            }
            let (grid, _) = sort_by_cell(&mut p);
            let nl = find_neighbors(&p, &grid);
            update_eos(&mut p, &mats);
            let mut st = StressFields::<2>::new(vec![0.01; p.len()]);
            for s in st.s.iter_mut() {
                let (a, b) = (rng.next_f64() - 0.5, rng.next_f64() - 0.5);
                *s = Matrix::<2>::new(a, b, b, -0.3 * a) * 1e8;
            }
            let opt = ForceOptions {
                viscosity: Viscosity::default(),
                variable_h: false,
                integrate_h: false,
                interface,
                conductivity: None,
                gradient: Default::default(),
            };
            let solid = SolidOptions {
                corrected_gradient: corrected,
                artificial_stress: Some(Default::default()),
                body_contact: contact,
            };
            solid_forces::<2, CubicSpline>(&mut p, &mut st, &nl, &opt, &solid);
            let (mut mom, mut mom_scale, mut pow, mut pow_scale) =
                (Vector::<2>::zeros(), 0.0, 0.0, 0.0);
            for i in 0..p.len() {
                mom += p.dvdt[i] * p.m[i];
                mom_scale += (p.dvdt[i] * p.m[i]).norm();
                let kin = p.m[i] * p.v[i].dot(&p.dvdt[i]);
                pow += kin + p.m[i] * p.dedt[i];
                pow_scale += kin.abs() + (p.m[i] * p.dedt[i]).abs();
            }
            assert!(
                mom.norm() <= 1e-12 * mom_scale,
                "{corrected} {contact:?} {interface:?}: momentum"
            );
            assert!(
                pow.abs() <= 1e-12 * pow_scale,
                "{corrected} {contact:?} {interface:?}: energy"
            );
        }
    }
}

/// With σ = −p I and no viscosity, the solid pair loop's energy rate is p dV work:
/// de_i/dt = (p_i/ρ_i²) dρ_i/dt for every particle, in both interface forms (the volume form
/// changes σ/ρ_i² to σ/(ρ_i ρ_j) and m_j to ρ_i V_j together across materials).
#[test]
fn solid_energy_rate_is_p_dv_work_in_both_interface_forms() {
    use breakup::sph::solid::{solid_forces, BodyContact, InterfaceForm, SolidOptions};
    use breakup::sph::stress::StressFields;
    let lib = MaterialLibrary::builtin().unwrap();
    let mats = vec![
        lib.get("ccl4").unwrap().clone(),
        lib.get("steel_4340").unwrap().clone(),
    ];
    for interface in [InterfaceForm::Mass, InterfaceForm::Volume] {
        let mut p = cloud::<2>(400, 13, 0.5);
        let mut rng = Rng(9);
        for i in 0..p.len() {
            for k in 0..2 {
                p.v[i][k] = 100.0 * (rng.next_f64() - 0.5);
            }
            p.material[i] = u32::from(p.x[i][0] > 0.5);
            p.rho[i] = mats[p.material[i] as usize].rho0 * (0.9 + 0.2 * rng.next_f64());
            p.m[i] = 1e-3 * (1.0 + rng.next_f64());
            p.e[i] = 1e5 * rng.next_f64();
        }
        let (grid, _) = sort_by_cell(&mut p);
        let nl = find_neighbors(&p, &grid);
        update_eos(&mut p, &mats);
        let mut st = StressFields::<2>::new(vec![0.01; p.len()]);
        let opt = ForceOptions {
            viscosity: Viscosity {
                alpha: 0.0,
                beta: 0.0,
                ..Viscosity::default()
            },
            variable_h: false,
            integrate_h: false,
            interface,
            conductivity: None,
            gradient: Default::default(),
        };
        let solid = SolidOptions {
            corrected_gradient: false,
            artificial_stress: None,
            body_contact: BodyContact::Continuum,
        };
        solid_forces::<2, CubicSpline>(&mut p, &mut st, &nl, &opt, &solid);
        for i in 0..p.len() {
            let want = p.p[i] / (p.rho[i] * p.rho[i]) * p.drhodt[i];
            assert!(
                (p.dedt[i] - want).abs() <= 1e-9 * want.abs().max(1e-30),
                "{interface:?} particle {i}: de/dt {} vs p/rho^2 drho/dt {want}",
                p.dedt[i]
            );
        }
    }
}
