//! `[[walls]]`: a free-slip wall of mirror ghosts gives the run of the mirror-symmetric problem
//! with a mirror body (to round-off of the summation order), conserves energy like it, and
//! reflects; a no-slip wall holds the tangential velocity at the wall.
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
    for (density, varh) in [("continuity", "false"), ("summation", "true")] {
        let head = NOH_HEAD.replace("DENSITY", density).replace("VARH", varh);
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
