//! `[[walls]]`: a free-slip wall of mirror ghosts gives the run of the mirror-symmetric problem
//! with a mirror body (to round-off of the summation order), conserves energy like it, and
//! reflects; a no-slip wall holds the tangential velocity at the wall. The fluid loop's
//! corrected gradient has the ghosts' terms (the wall is still the mirror body with it). The
//! heat datasets of a solid with strength (`temperature`, `plastic_work`) are written to the
//! snapshots and named in the XDMF.
use breakup::deck;
use breakup::sim::Simulation;
use std::path::Path;

fn scene(text: &str) -> deck::Scene {
    let path = Path::new("walls_test.toml");
    let value = deck::parse_value(path, text).unwrap_or_else(|e| panic!("{e}"));
    let d = deck::from_value(path, value).unwrap_or_else(|e| panic!("{e}"));
    deck::build_scene(path, d).unwrap_or_else(|e| panic!("{e}"))
}

fn run<const D: usize>(text: &str, steps: usize) -> Simulation<D> {
    let sc = scene(text);
    let mut sim = Simulation::<D>::new(
        sc.particles::<D>().unwrap(),
        sc.materials.clone(),
        sc.sph_options(),
    )
    .unwrap();
    for _ in 0..steps {
        sim.step(f64::INFINITY).unwrap();
    }
    sim
}

/// (position, velocity, density) rows of the particles of body 0 (the matter both runs share),
/// in id order.
fn upper<const D: usize>(sim: &Simulation<D>) -> Vec<(Vec<f64>, Vec<f64>, f64)> {
    let p = &sim.particles;
    let mut idx: Vec<usize> = (0..p.len()).filter(|&i| p.body[i] == 0).collect();
    idx.sort_by_key(|&i| p.id[i]);
    idx.iter()
        .map(|&i| {
            (
                p.x[i].as_slice().to_vec(),
                p.v[i].as_slice().to_vec(),
                p.rho[i],
            )
        })
        .collect()
}

fn compare<const D: usize>(
    mirror: &Simulation<D>,
    wall: &Simulation<D>,
    scale_x: f64,
    scale_v: f64,
) {
    let (a, b) = (upper(mirror), upper(wall));
    assert_eq!(a.len(), b.len());
    let (mut dx, mut dv, mut drho) = (0.0f64, 0.0f64, 0.0f64);
    for (ra, rb) in a.iter().zip(&b) {
        for k in 0..D {
            dx = dx.max((ra.0[k] - rb.0[k]).abs());
            dv = dv.max((ra.1[k] - rb.1[k]).abs());
        }
        drho = drho.max((ra.2 - rb.2).abs() / ra.2);
    }
    println!("max |Δx| = {dx:.3e} m, |Δv| = {dv:.3e} m/s, |Δρ|/ρ = {drho:.3e}");
    assert!(dx <= 1e-9 * scale_x, "positions differ by {dx}");
    assert!(dv <= 1e-9 * scale_v, "velocities differ by {dv}");
    assert!(drho <= 1e-9, "densities differ by {drho}");
}

const NOH_HEAD: &str = r#"
[simulation]
dimension = 1
end_time = 1.0
[sph]
density = "DENSITY"
variable_h = VARH
fluid_gradient = "GRADIENT"
[materials.gas]
base = "ideal_gas"
eos = { gamma = 1.6666666666666667 }
[[bodies]]
material = "gas"
spacing = 0.01
shape = { type = "segment", min = [0.0], max = [0.5] }
density = 1.0
velocity = { vector = [-1.0] }
"#;

const NOH_MIRROR: &str = r#"
[[bodies]]
material = "gas"
spacing = 0.01
shape = { type = "segment", min = [-0.5], max = [0.0] }
density = 1.0
velocity = { vector = [1.0] }
"#;

const NOH_WALL: &str = r#"
[[walls]]
point = [0.0]
normal = [1.0]
"#;

#[test]
fn free_slip_wall_is_the_mirror_body_in_1d_gas() {
    for (density, varh, gradient) in [
        ("continuity", "false", "kernel"),
        ("summation", "true", "kernel"),
        ("summation", "false", "corrected"),
    ] {
        let head = NOH_HEAD
            .replace("DENSITY", density)
            .replace("VARH", varh)
            .replace("GRADIENT", gradient);
        let mirror = run::<1>(&format!("{head}{NOH_MIRROR}"), 200);
        let wall = run::<1>(&format!("{head}{NOH_WALL}"), 200);
        println!("{density}: t = {:.4}", wall.time);
        assert!((mirror.time - wall.time).abs() <= 1e-12 * mirror.time);
        compare(&mirror, &wall, 1.0, 1.0);
        // The wall conserves energy as the mirror pair does: e and ½v² of the half.
        let e0 = 0.5 * 0.5 * 1.0; // ½ m v² of the half at rest density 1, |v| = 1
        let e = wall.energy();
        println!("{density}: E = {:.12} (start {e0})", e.total);
        assert!(
            (e.total - e0).abs() < 2e-3 * e0,
            "energy {} vs {e0}",
            e.total
        );
    }
}

const BAR_2D: &str = r#"
[simulation]
dimension = 2
end_time = "10 us"
[sph]
h_over_dx = 1.3
viscosity = { alpha = 0.5, beta = 0.5 }
[materials.steel]
base = "steel_4340"
shear_modulus = "80 GPa"
yield_stress = "0.6 GPa"
strength = { model = "elastic_plastic" }
[[bodies]]
name = "rod"
material = "steel"
spacing = "1 mm"
shape = { type = "rectangle", min = ["-4 mm", 0.0], max = ["4 mm", "12 mm"] }
velocity = { vector = [0.0, "-200 m/s"] }
"#;

#[test]
fn free_slip_wall_is_the_mirror_body_for_a_2d_solid() {
    let mirror_body = r#"
[[bodies]]
name = "mirror"
material = "steel"
spacing = "1 mm"
shape = { type = "rectangle", min = ["-4 mm", "-12 mm"], max = ["4 mm", 0.0] }
velocity = { vector = [0.0, "200 m/s"] }
"#;
    let wall = "\n[[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n";
    let m = run::<2>(&format!("{BAR_2D}{mirror_body}"), 150);
    let w = run::<2>(&format!("{BAR_2D}{wall}"), 150);
    println!("t = {:.3e} s", w.time);
    compare(&m, &w, 1e-3, 200.0);
    // Every particle stays on the matter's side.
    assert!(w.particles.x.iter().all(|x| x[1] > 0.0));
}

#[test]
fn no_slip_wall_holds_the_tangential_velocity() {
    // A bar sliding along the wall at 100 m/s while it presses on it at 50 m/s: the no-slip
    // wall's viscous shear slows the bottom row, the free-slip wall does not.
    let deck = BAR_2D
        .replace("[0.0, \"-200 m/s\"]", "[\"100 m/s\", \"-50 m/s\"]")
        .replace("min = [\"-4 mm\", 0.0]", "min = [\"-4 mm\", \"0.0 mm\"]");
    let tangential = |cond: &str| {
        let text = format!(
            "{deck}\n[[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\ncondition = \"{cond}\"\n"
        );
        let sim = run::<2>(&text, 150);
        let p = &sim.particles;
        let bottom: Vec<usize> = (0..p.len()).filter(|&i| p.x[i][1] < 1e-3).collect();
        bottom.iter().map(|&i| p.v[i][0]).sum::<f64>() / bottom.len() as f64
    };
    let (free, stick) = (tangential("free_slip"), tangential("no_slip"));
    println!("bottom-row tangential speed: free slip {free:.2} m/s, no slip {stick:.2} m/s");
    assert!((free - 100.0).abs() < 5.0, "free slip: {free}");
    assert!(stick < 0.8 * free, "no slip: {stick} vs free {free}");
}

/// The 2D copper Taylor bar (Johnson–Cook, Taylor–Quinney heating) at a coarse spacing for
/// 10 µs: every snapshot holds `plastic_work` and `temperature`, the XDMF names them, and the
/// temperature is T_room + β W_p/c_p (the material's heat source) where the foot has yielded.
#[test]
fn snapshots_hold_temperature_and_plastic_work() {
    let path = Path::new("validation/taylor_bar/copper_jc_2d.toml");
    let text = include_str!("../../validation/taylor_bar/copper_jc_2d.toml");
    let mut value = deck::parse_value(path, text).unwrap_or_else(|e| panic!("{e}"));
    for (key, v) in [
        ("bodies[0].spacing", "0.8 mm"),
        ("simulation.end_time", "10 us"),
    ] {
        deck::set_key(&mut value, key, toml::Value::from(v)).unwrap();
    }
    let dir = std::env::temp_dir().join(format!("breakup_heat_fields_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("heat.toml");
    std::fs::write(&file, toml::to_string(&value).unwrap()).unwrap();
    let opts = breakup::driver::RunOptions {
        out_dir: Some(dir.join("run")),
        write_outputs: true,
        progress: false,
        ..Default::default()
    };
    breakup::driver::run_deck(&file, &opts).unwrap_or_else(|e| panic!("{e}"));
    let snaps = breakup::io::snapshot::read_snapshots(&dir.join("run/snapshots.h5")).unwrap();
    let xdmf = std::fs::read_to_string(dir.join("run/snapshots.xdmf")).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    assert!(xdmf.contains("temperature") && xdmf.contains("plastic_work"));
    let last = snaps.frames.last().expect("a snapshot");
    let get = |name: &str| match last.field(name) {
        Some(breakup::io::snapshot::FieldData::F64 { data, .. }) => data.clone(),
        other => panic!("{name}: {other:?}"),
    };
    let (t, wp) = (get("temperature"), get("plastic_work"));
    let wp_max = wp.iter().copied().fold(0.0, f64::max);
    let t_max = t.iter().copied().fold(0.0, f64::max);
    // copper_ofhc: c_p = 385 J/(kg K); the deck's β = 0.9.
    let want = 293.0 + 0.9 * wp_max / 385.0;
    println!("peak W_p {wp_max:.4e} J/kg, peak T {t_max:.2} K (β W_p/c_p: {want:.2} K)");
    assert!(wp.iter().all(|w| w.is_finite() && *w >= 0.0));
    assert!(wp_max > 0.0);
    assert!(t.iter().all(|x| x.is_finite() && *x >= 293.0));
    assert!((t_max - want).abs() < 1.0, "{t_max} vs {want}");
}
