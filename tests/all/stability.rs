//! Stability sweep of the integrator with strength: an aluminium plate struck by a steel disk in
//! 2D over 0.5–10 km/s and three resolutions, for a short time. Every run must end without a
//! non-physical state (NaN, ρ ≤ 0: the solver stops with `SimError::NonPhysical`) and without a
//! time-step collapse (dt below 1e-4 of its first value: `SimError::TimestepCollapse`), and
//! with its total energy conserved to [`ENERGY_BOUND`]. The default test runs a reduced sweep;
//! the full one is ignored (`cargo test --release -- --ignored stability`).
//!
//! The stability grid (speed 0.1–15 km/s × obliquity 0–80° × four projectile/target pairs, one
//! a water-filled wall × three resolutions in 2D, and a 3D set; `validation/stability/README.md`)
//! is ignored too: `.ci/run` runs `stability_grid_reduced`, `stability_grid_full` takes half an
//! hour.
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

/// Projectile/target pairs of the stability grid: density ratios 1 (Al/Al), 2.9 (steel/Al)
/// and 6.2 (Ta/Al), and an Al projectile onto an Al wall backed by a water fill (a tank).
#[derive(Clone, Copy, Debug)]
enum Pair {
    AlAl,
    SteelAl,
    TaAl,
    AlOntoWaterTank,
}

const PAIRS: [Pair; 4] = [Pair::AlAl, Pair::SteelAl, Pair::TaAl, Pair::AlOntoWaterTank];

impl Pair {
    fn projectile(self) -> &'static str {
        match self {
            Pair::AlAl | Pair::AlOntoWaterTank => "al6061_t6",
            Pair::SteelAl => "steel_4340",
            Pair::TaAl => "tantalum",
        }
    }
}

/// One case of the grid.
#[derive(Clone, Copy, Debug)]
struct Case {
    pair: Pair,
    speed_kms: f64,
    obliquity_deg: f64,
    spacing_mm: f64,
    dim: usize,
}

/// Projectile radius and its gap to the target [mm].
const RADIUS_MM: f64 = 1.5;
const GAP_MM: f64 = 0.1;

impl Case {
    /// Contact after `GAP / v_n`, then the time to travel one projectile radius, within
    /// [1.5, 8] µs: long enough for the shock to cross the target and reflect, short enough
    /// for a grid of hundreds of cases.
    fn end_us(&self) -> f64 {
        let v = self.speed_kms * 1e3;
        let vn = v * self.obliquity_deg.to_radians().cos();
        let t = GAP_MM * 1e-3 / vn + RADIUS_MM * 1e-3 / v;
        (t * 1e6).clamp(1.5, 8.0)
    }

    /// The deck: the projectile (disk or sphere) flies at `obliquity` from the target's normal
    /// (−y) towards the origin on the target's surface y = 0. Pairs of different materials
    /// take the volume form (`[sph] material_interface = "volume"`): with the default mass
    /// form, the light particle of a dense pair is drained to ρ → 0 at 15 km/s (Ta on Al in
    /// 3D, the Al wall on its water fill in 2D) and the time step collapses
    /// (`validation/stability/README.md`).
    fn deck(&self) -> String {
        let theta = self.obliquity_deg.to_radians();
        let s = (RADIUS_MM + GAP_MM) / theta.cos();
        let (cx, cy) = (-s * theta.sin(), s * theta.cos());
        // Half width of the target: the oblique projectile starts up to 9 mm to the side.
        let w = if self.dim == 2 { 15.0 } else { 6.0 + cx.abs() };
        let (zmin, zmax) = if self.dim == 3 {
            (", \"-6 mm\"", ", \"6 mm\"")
        } else {
            ("", "")
        };
        let center = if self.dim == 3 {
            format!("[\"{cx} mm\", \"{cy} mm\", 0]")
        } else {
            format!("[\"{cx} mm\", \"{cy} mm\"]")
        };
        let shape = if self.dim == 3 { "sphere" } else { "disk" };
        let velocity = if self.dim == 3 {
            let v = self.speed_kms;
            format!(
                "{{ vector = [\"{} km/s\", \"{} km/s\", \"0 km/s\"] }}",
                v * theta.sin(),
                -v * theta.cos()
            )
        } else {
            format!(
                "{{ speed = \"{} km/s\", direction = \"{} deg\" }}",
                self.speed_kms,
                -90.0 + self.obliquity_deg
            )
        };
        let dx = self.spacing_mm;
        let slab = |material: &str, y0: f64, y1: f64| {
            format!(
                "\n[[bodies]]\nmaterial = \"{material}\"\nspacing = \"{dx} mm\"\nshape = {{ type = \"box\", min = [\"-{w} mm\", \"{y0} mm\"{zmin}], max = [\"{w} mm\", \"{y1} mm\"{zmax}] }}\n"
            )
        };
        let target = match self.pair {
            Pair::AlOntoWaterTank => {
                slab("al", -1.0, 0.0) + &slab("water", -4.0, -1.0) + &slab("al", -5.0, -4.0)
            }
            _ => slab("al", -2.0, 0.0),
        };
        format!(
            r#"
[simulation]
dimension = {dim}
end_time = "{end} us"

[sph]
h_over_dx = 1.3
density = "continuity"
artificial_stress = {{ epsilon = 0.3, n = 4 }}
material_interface = "volume"

[materials.al]
base = "al6061_t6"
strength = {{ model = "elastic_plastic" }}

[materials.projectile]
base = "{projectile}"
strength = {{ model = "elastic_plastic" }}

[materials.water]
base = "water"

[[bodies]]
material = "projectile"
spacing = "{dx} mm"
shape = {{ type = "{shape}", center = {center}, radius = "{RADIUS_MM} mm" }}
velocity = {velocity}
{target}"#,
            dim = self.dim,
            end = self.end_us(),
            projectile = self.pair.projectile(),
        )
    }
}

/// What one case of the grid gave.
struct Outcome {
    energy_rel_error: f64,
    dt_min: f64,
    steps: u64,
    particles: usize,
    wall_s: f64,
}

fn run_case(c: &Case) -> Result<Outcome, String> {
    let path = Path::new("stability_grid.toml");
    let text = c.deck();
    let value = breakup::deck::parse_value(path, &text).map_err(|e| e.to_string())?;
    let d = breakup::deck::from_value(path, value).map_err(|e| e.to_string())?;
    let scene = breakup::deck::build_scene(path, d).map_err(|e| e.to_string())?;
    let run = match c.dim {
        2 => run_scene::<2>(&scene, &RunOptions::default()).map(|(s, _)| s),
        _ => run_scene::<3>(&scene, &RunOptions::default()).map(|(s, _)| s),
    };
    let s = run.map_err(|e| e.to_string())?;
    let end = c.end_us() * 1e-6;
    if (s.end_time_s - end).abs() > 1e-9 * end {
        return Err(format!(
            "stopped at {:e} s before its end {end:e} s",
            s.end_time_s
        ));
    }
    if !s.energy_rel_error.is_finite() {
        return Err("energy error not finite".into());
    }
    Ok(Outcome {
        energy_rel_error: s.energy_rel_error,
        dt_min: s.dt_min.map_or(f64::NAN, |m| m.dt_s),
        steps: s.steps,
        particles: s.particles,
        wall_s: s.wall_s,
    })
}

/// Energy bound of the grid. Its cases run up to 8 µs, 15 km/s and through a water fill, past
/// the short sweep above: a missing heating term still leaves an error of order 1e-2.
const GRID_ENERGY_BOUND: f64 = 1e-3;

/// Runs every case; prints one row each and the grid's totals (cases, failures, worst energy
/// error, smallest dt); fails on any NaN, time-step collapse, early stop or energy error
/// beyond [`GRID_ENERGY_BOUND`].
fn grid(cases: &[Case]) {
    let mut failures = Vec::new();
    let (mut worst, mut dt_min, mut wall) = (0.0f64, f64::INFINITY, 0.0);
    println!("dim pair             v[km/s] obl[deg] dx[mm] particles steps energy_err  dt_min[s] wall[s]");
    for c in cases {
        match run_case(c) {
            Ok(o) => {
                println!(
                    "{}D  {:<16} {:>6} {:>8} {:>6} {:>9} {:>5} {:+.3e} {:.3e} {:>6.2}",
                    c.dim,
                    format!("{:?}", c.pair),
                    c.speed_kms,
                    c.obliquity_deg,
                    c.spacing_mm,
                    o.particles,
                    o.steps,
                    o.energy_rel_error,
                    o.dt_min,
                    o.wall_s
                );
                worst = worst.max(o.energy_rel_error.abs());
                dt_min = dt_min.min(o.dt_min);
                wall += o.wall_s;
                if o.energy_rel_error.abs() > GRID_ENERGY_BOUND {
                    failures.push(format!("{c:?}: energy error {:e}", o.energy_rel_error));
                }
            }
            Err(e) => {
                // The failing deck is kept to be run again (`breakup run`).
                let dir = std::env::temp_dir().join("breakup-stability-grid");
                let file = dir.join(format!(
                    "{}d_{:?}_{}kms_{}deg_{}mm.toml",
                    c.dim, c.pair, c.speed_kms, c.obliquity_deg, c.spacing_mm
                ));
                let kept = std::fs::create_dir_all(&dir)
                    .and_then(|()| std::fs::write(&file, c.deck()))
                    .map_or(String::new(), |()| format!(" (deck: {})", file.display()));
                println!("{c:?}: FAILED: {e}{kept}");
                failures.push(format!("{c:?}: {e}{kept}"));
            }
        }
    }
    println!(
        "grid: {} cases, {} failed; worst |energy error| {worst:.3e}; smallest dt {dt_min:.3e} s; {wall:.1} s of runs",
        cases.len(),
        failures.len()
    );
    assert!(failures.is_empty(), "{failures:#?}");
}

fn product(dim: usize, speeds: &[f64], angles: &[f64], spacings: &[f64]) -> Vec<Case> {
    let mut v = Vec::new();
    for &spacing_mm in spacings {
        for pair in PAIRS {
            for &obliquity_deg in angles {
                for &speed_kms in speeds {
                    v.push(Case {
                        pair,
                        speed_kms,
                        obliquity_deg,
                        spacing_mm,
                        dim,
                    });
                }
            }
        }
    }
    v
}

/// The stability grid of the reliability issue: 0.1–15 km/s × obliquity 0–80° × four pairs
/// × three resolutions in 2D, and a reduced 3D set. Minutes: `.ci/run` runs
/// [`stability_grid_reduced`]; this one with `--ignored stability_grid_full`.
#[test]
#[ignore = "the whole grid: tens of minutes; run with --ignored --nocapture"]
fn stability_grid_full() {
    let mut cases = product(
        2,
        &[0.1, 1.0, 4.0, 8.0, 15.0],
        &[0.0, 45.0, 80.0],
        &[0.25, 0.18, 0.125],
    );
    cases.extend(product(3, &[1.0, 7.0, 15.0], &[0.0, 45.0], &[0.5, 0.4]));
    grid(&cases);
}

/// Every pair and obliquity at the grid's ends of speed, one resolution, and 3D at normal
/// incidence (`.ci/run` runs it).
#[test]
#[ignore = "a few minutes: .ci/run runs it"]
fn stability_grid_reduced() {
    let mut cases = product(2, &[0.1, 4.0, 15.0], &[0.0, 45.0, 80.0], &[0.25]);
    cases.extend(product(3, &[1.0, 15.0], &[0.0], &[0.5]));
    grid(&cases);
}
