//! Stability sweep of the integrator with strength: an aluminium plate struck by a steel disk in
//! 2D over 0.5–10 km/s and three resolutions, for a short time. Every run must end without a
//! non-physical state (NaN, ρ ≤ 0: the solver stops with `SimError::NonPhysical`) and without a
//! time-step collapse (dt below 1e-4 of its first value: `SimError::TimestepCollapse`), and
//! with its total energy conserved to [`ENERGY_BOUND`]. The default test runs a reduced sweep;
//! the full one is ignored (`cargo test --release -- --ignored stability`).
use breakup::driver::{run_scene, RunOptions};
use std::path::Path;

fn deck(speed_kms: f64, spacing_mm: f64) -> String {
    format!(
        r#"
[simulation]
dimension = 2
end_time = "1.5 us"

[sph]
h_over_dx = 1.3
density = "continuity"
artificial_stress = {{ epsilon = 0.3, n = 4 }}

[materials.al]
base = "al6061_t6"
strength = {{ model = "elastic_plastic" }}

[materials.steel]
base = "steel_4340"
strength = {{ model = "elastic_plastic" }}

[[bodies]]
material = "steel"
spacing = "{spacing_mm} mm"
shape = {{ type = "disk", center = [0, "1.6 mm"], radius = "1.5 mm" }}
velocity = {{ speed = "{speed_kms} km/s", direction = "-90 deg" }}

[[bodies]]
material = "al"
spacing = "{spacing_mm} mm"
shape = {{ type = "box", min = ["-1 cm", "-2 mm"], max = ["1 cm", 0] }}
"#
    )
}

/// Largest relative error of the total energy (kinetic + internal) at the end of a run. The
/// pair forms of momentum and energy (with viscosity, artificial stress and the deviatoric
/// stress power) conserve total energy exactly in the semi-discrete equations, so what remains
/// is the KDK integrator's second-order error over a few hundred steps, an order of magnitude
/// under this bound at 10 km/s (`validation/stability/README.md`). A missing heating term would
/// turn a share of the impact's kinetic energy into an error of order 1e-2 at these speeds.
const ENERGY_BOUND: f64 = 1e-4;

fn sweep(speeds: &[f64], spacings: &[f64]) {
    let mut failures = Vec::new();
    for &dx in spacings {
        for &v in speeds {
            let path = Path::new("stability.toml");
            let value = breakup::deck::parse_value(path, &deck(v, dx)).unwrap();
            let d = breakup::deck::from_value(path, value).unwrap();
            let scene = breakup::deck::build_scene(path, d).unwrap();
            match run_scene::<2>(&scene, &RunOptions::default()) {
                Ok((s, _)) => {
                    println!(
                        "v = {v:>4} km/s, dx = {dx} mm: {} particles, {} steps, energy error {:+.3e}, dt_min {:.3e} s",
                        s.particles,
                        s.steps,
                        s.energy_rel_error,
                        s.dt_min.map_or(f64::NAN, |m| m.dt_s)
                    );
                    let conserved = s.energy_rel_error.abs() <= ENERGY_BOUND;
                    if !conserved {
                        failures.push(format!(
                            "{v} km/s, {dx} mm: energy error {:e} beyond {ENERGY_BOUND:e}",
                            s.energy_rel_error
                        ));
                    }
                }
                Err(e) => {
                    println!("v = {v} km/s, dx = {dx} mm: FAILED: {e}");
                    failures.push(format!("{v} km/s, {dx} mm: {e}"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// An output a hair after another cuts one step to 1e-16 s. That step is no measure of the stable
/// step: were it the base of the growth limit (1.25 × the last step), the next steps could not
/// climb back above the collapse floor and the run would stop with a time-step collapse.
#[test]
fn two_outputs_a_hair_apart_do_not_collapse_the_time_step() {
    let text = deck(1.0, 0.5) + "[output]\ntimes = [\"0.5 us\", \"0.5000000001 us\"]\n";
    let path = Path::new("outputs_a_hair_apart.toml");
    let value = breakup::deck::parse_value(path, &text).unwrap();
    let d = breakup::deck::from_value(path, value).unwrap();
    let scene = breakup::deck::build_scene(path, d).unwrap();
    let times = &scene.output_times;
    assert!(times.len() == 3 && times[1] - times[0] < 1e-15, "{times:?}");
    let (s, _) = run_scene::<2>(&scene, &RunOptions::default()).expect("no time-step collapse");
    // The cut step leaves the step sizes around it alone: the run takes no more steps than
    // the same run with one output at 0.5 µs, plus the cut one.
    let one = deck(1.0, 0.5) + "[output]\ntimes = [\"0.5 us\"]\n";
    let value = breakup::deck::parse_value(path, &one).unwrap();
    let scene =
        breakup::deck::build_scene(path, breakup::deck::from_value(path, value).unwrap()).unwrap();
    let (r, _) = run_scene::<2>(&scene, &RunOptions::default()).unwrap();
    assert!(
        s.steps <= r.steps + 1,
        "{} steps against {} with one output",
        s.steps,
        r.steps
    );
}

#[test]
fn stability_sweep_reduced() {
    sweep(&[0.5, 3.0, 10.0], &[0.25]);
}

#[test]
#[ignore]
fn stability_sweep_full() {
    sweep(&[0.5, 1.0, 2.0, 3.0, 5.0, 7.0, 10.0], &[0.25, 0.18, 0.125]);
}

#[test]
fn johnson_cook_damage_grows_where_the_steel_yields_and_stays_bounded() {
    let text = deck(3.0, 0.25)
        .replace(
            "[materials.steel]\nbase = \"steel_4340\"\nstrength = { model = \"elastic_plastic\" }",
            "[materials.steel]\nbase = \"steel_4340\"\nstrength = { model = \"elastic_plastic\" }\n# 4340 steel: Uintah JohnsonCookDamage4340Steel.xml\ndamage = { model = \"johnson_cook\", d1 = 0.05, d2 = 3.44, d3 = -2.12, d4 = 0.002, d5 = 0.61 }",
        )
        .replace("base = \"al6061_t6\"", "base = \"steel_4340\"");
    assert!(text.contains("johnson_cook"));
    let path = Path::new("damage.toml");
    let value = breakup::deck::parse_value(path, &text).unwrap();
    let d = breakup::deck::from_value(path, value).unwrap();
    let scene = breakup::deck::build_scene(path, d).unwrap();
    let (s, sim) = run_scene::<2>(&scene, &RunOptions::default()).unwrap();
    let st = sim.particles.stress.as_ref().unwrap();
    let (steel_max, plate_max) = (0..sim.particles.len()).fold((0.0f64, 0.0f64), |(a, b), i| {
        if sim.particles.body[i] == 0 {
            (a.max(st.damage[i]), b)
        } else {
            (a, b.max(st.damage[i]))
        }
    });
    println!("max damage: projectile {steel_max:.3}, plate (no damage model) {plate_max:.3}; energy error {:.2e}", s.energy_rel_error);
    assert!(steel_max > 0.0 && steel_max <= 1.0, "{steel_max}");
    assert_eq!(
        plate_max, 0.0,
        "a material without a damage model never damages"
    );
    assert_eq!(
        s.damage.get("steel").map(String::as_str),
        Some("johnson_cook")
    );
}
