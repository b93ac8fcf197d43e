//! Compatible energy (`sph::compatible`): total energy conserved to round-off with the
//! integrator on the Noh problem (a wall, shocks, viscosity, conductivity), also with the fluid
//! loop's corrected gradient (`sph::gradient`), which keeps linear momentum to round-off in 2D
//! (Sedov), and a run that continues bit for bit from a checkpoint.
use breakup::io::checkpoint::{read_checkpoint, write_checkpoint};
use breakup::sim::Simulation;
use breakup::validate::{scene_with, simulation};

const NOH: &str = include_str!("../../validation/noh/deck.toml");
const FILE: &str = "validation/noh/deck.toml";
const SEDOV: &str = include_str!("../../validation/sedov/deck.toml");
const SEDOV_FILE: &str = "validation/sedov/deck.toml";

/// The corrected gradient of the fluid loop, with summation density.
fn corrected() -> Vec<(&'static str, toml::Value)> {
    vec![
        ("sph.density", toml::Value::String("summation".into())),
        (
            "sph.fluid_gradient",
            toml::Value::String("corrected".into()),
        ),
    ]
}

fn compatible(extra: bool) -> Vec<(&'static str, toml::Value)> {
    let mut e = vec![("sph.compatible_energy", toml::Value::Boolean(true))];
    if extra {
        let mut k = toml::Table::new();
        k.insert("alpha".into(), toml::Value::Float(1.0));
        e.push(("sph.conductivity", toml::Value::Table(k)));
        e.push(("sph.viscosity.balsara", toml::Value::Boolean(true)));
        e.push((
            "sph.viscosity.time_dependent",
            toml::Value::Table(toml::Table::new()),
        ));
    }
    e
}

fn drift(edits: &[(&str, toml::Value)]) -> f64 {
    let scene = scene_with(FILE, NOH, 4.0, edits).unwrap_or_else(|e| panic!("{e}"));
    let mut sim = simulation::<1>(&scene).unwrap_or_else(|e| panic!("{e}"));
    let e0 = sim.energy().total;
    sim.advance_to(0.6).unwrap();
    (sim.energy().total - e0).abs() / e0
}

#[test]
fn noh_conserves_energy_to_round_off() {
    let standard = drift(&[]);
    let plain = drift(&compatible(false));
    let all = drift(&compatible(true));
    println!("Noh n = 100 energy drift: standard {standard:.3e}, compatible {plain:.3e}, with conductivity and both switches {all:.3e}");
    assert!(standard > 1e-6, "{standard}");
    assert!(plain < 1e-12, "{plain}");
    assert!(all < 1e-12, "{all}");
}

#[test]
fn corrected_gradient_conserves_energy_to_round_off() {
    let mut e = corrected();
    e.extend(compatible(true));
    let d = drift(&e);
    println!("Noh n = 100, corrected gradient, compatible energy: drift {d:.3e}");
    assert!(d < 1e-12, "{d}");
}

/// 2D Sedov blast with variable h and the corrected gradient: the pair gradient is
/// antisymmetric, so the total momentum stays at round-off of Σ m|v| (the blast has none), and
/// compatible energy conserves the total.
#[test]
fn corrected_gradient_conserves_momentum_in_2d() {
    let mut e = corrected();
    e.push(("sph.compatible_energy", toml::Value::Boolean(true)));
    let scene = scene_with(SEDOV_FILE, SEDOV, 4.0, &e).unwrap_or_else(|e| panic!("{e}"));
    let mut sim = simulation::<2>(&scene).unwrap_or_else(|e| panic!("{e}"));
    let e0 = sim.energy().total;
    sim.advance_to(0.02).unwrap();
    let p = &sim.particles;
    let scale: f64 = (0..p.len()).map(|i| p.m[i] * p.v[i].norm()).sum();
    let mom = p.momentum().norm() / scale;
    let de = (sim.energy().total - e0).abs() / e0;
    println!("Sedov 2D, corrected gradient: |P|/Σm|v| {mom:.3e}, energy drift {de:.3e}");
    assert!(scale > 0.0);
    assert!(mom < 1e-12, "{mom}");
    assert!(de < 1e-12, "{de}");
}

#[test]
fn compatible_energy_restarts_bit_for_bit() {
    let scene = scene_with(FILE, NOH, 4.0, &compatible(true)).unwrap_or_else(|e| panic!("{e}"));
    let mut a = simulation::<1>(&scene).unwrap_or_else(|e| panic!("{e}"));
    for _ in 0..80 {
        a.step(f64::INFINITY).unwrap();
    }
    let dir = std::env::temp_dir().join(format!("breakup_compatible_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("checkpoint.h5");
    write_checkpoint(&path, NOH, 0, &a.particles, &a.state(), "{}", None).unwrap();
    let ck = read_checkpoint::<1>(&path).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let mut b = Simulation::restore(
        ck.particles,
        scene.materials.clone(),
        scene.sph_options(),
        ck.state,
    )
    .unwrap();
    for _ in 0..80 {
        a.step(f64::INFINITY).unwrap();
        b.step(f64::INFINITY).unwrap();
    }
    assert_eq!(a.particles.x, b.particles.x);
    assert_eq!(a.particles.v, b.particles.v);
    assert_eq!(a.particles.e, b.particles.e);
}
