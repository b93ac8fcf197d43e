//! `breakup bench [--case C] [--steps N] [--threads N] [--json]`: a fixed problem stepped a fixed
//! number of times; prints particle-steps per second, neighbours per particle, the wall time of
//! each stage and the machine's load (the machine may be shared, which the figures then show).
//!
//! Cases (decks embedded):
//! - `hydro_2d` (default): a 2D Mie–Grüneisen aluminium impact of about 10⁵ particles without
//!   strength (`decks/bench_2d.toml`);
//! - `solid_2d`: the 2D elastic–plastic steel-on-aluminium impact of PySPH's
//!   `examples/solid_mech/impact.py`, with artificial stress, about 16 k particles
//!   (`decks/bench_solid_2d.toml`);
//! - `solid_3d`: its 3D form, `impact3d.py`, about 37 k particles (`decks/bench_solid_3d.toml`).
use crate::deck;
use crate::sim::{Simulation, StageTimers};
use serde::Serialize;
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

/// A bench problem.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Case {
    /// 2D hydrodynamics, no strength, 10⁵ particles.
    #[value(name = "hydro_2d")]
    Hydro2d,
    /// 2D elastic–plastic impact with artificial stress (PySPH's impact.py), 16 k particles.
    #[value(name = "solid_2d")]
    Solid2d,
    /// 3D elastic–plastic impact with artificial stress (PySPH's impact3d.py), 37 k particles.
    #[value(name = "solid_3d")]
    Solid3d,
}

impl Case {
    fn deck(self) -> (&'static str, &'static str) {
        match self {
            Case::Hydro2d => (
                "decks/bench_2d.toml",
                include_str!("../../decks/bench_2d.toml"),
            ),
            Case::Solid2d => (
                "decks/bench_solid_2d.toml",
                include_str!("../../decks/bench_solid_2d.toml"),
            ),
            Case::Solid3d => (
                "decks/bench_solid_3d.toml",
                include_str!("../../decks/bench_solid_3d.toml"),
            ),
        }
    }
}

/// Arguments of `breakup bench`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The problem to time.
    #[arg(long, value_enum, default_value = "hydro_2d")]
    case: Case,
    /// Steps to time (after one untimed warm-up step).
    #[arg(long, default_value_t = 30)]
    steps: u64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Print the figures as JSON.
    #[arg(long)]
    json: bool,
}

/// The stages of a step, s: [`StageTimers`] and what they leave out (the physical-state check,
/// the boundary power).
#[derive(Serialize)]
struct Stages {
    #[serde(flatten)]
    timed: StageTimers,
    other: f64,
}

#[derive(Serialize)]
struct Figures {
    case: Case,
    particles: usize,
    steps: u64,
    threads: usize,
    wall_s: f64,
    particle_steps_per_s: f64,
    neighbours_per_particle: f64,
    /// Simulated time covered by the timed steps, s.
    simulated_s: f64,
    stage_s: Stages,
    /// /proc/loadavg before and after the run (1-, 5- and 15-minute load), when readable.
    load_before: Option<[f64; 3]>,
    load_after: Option<[f64; 3]>,
}

/// The 1-, 5- and 15-minute load averages of /proc/loadavg (None where there is no such file).
fn load() -> Option<[f64; 3]> {
    let s = std::fs::read_to_string("/proc/loadavg").ok()?;
    let mut it = s.split_whitespace().map(|w| w.parse::<f64>().ok());
    Some([it.next()??, it.next()??, it.next()??])
}

fn bench(case: Case, steps: u64) -> Result<Figures, String> {
    let (file, text) = case.deck();
    let path = Path::new(file);
    let value = deck::parse_value(path, text).map_err(|e| e.to_string())?;
    let d = deck::from_value(path, value).map_err(|e| e.to_string())?;
    let scene = deck::build_scene(path, d).map_err(|e| e.to_string())?;
    match scene.dimension() {
        2 => bench_in::<2>(case, &scene, steps),
        3 => bench_in::<3>(case, &scene, steps),
        other => Err(format!("{file}: a bench deck in {other}D")),
    }
}

fn bench_in<const D: usize>(
    case: Case,
    scene: &deck::Scene,
    steps: u64,
) -> Result<Figures, String> {
    let p = scene.particles::<D>().map_err(|e| e.to_string())?;
    let mut sim = Simulation::new(p, scene.materials.clone(), scene.sph_options())
        .map_err(|e| e.to_string())?;
    sim.step(f64::INFINITY).map_err(|e| e.to_string())?;
    sim.timers = Default::default();
    let load_before = load();
    let t0 = sim.time;
    let start = Instant::now();
    for _ in 0..steps {
        sim.step(f64::INFINITY).map_err(|e| e.to_string())?;
    }
    let wall = start.elapsed().as_secs_f64();
    let n = sim.particles.len();
    let s = sim.timers;
    let timed = s.neighbours + s.density + s.eos + s.forces + s.integration;
    Ok(Figures {
        case,
        particles: n,
        steps,
        threads: rayon::current_num_threads(),
        wall_s: wall,
        particle_steps_per_s: n as f64 * steps as f64 / wall,
        neighbours_per_particle: sim.pairs() as f64 / n as f64,
        simulated_s: sim.time - t0,
        stage_s: Stages {
            timed: s,
            other: (wall - timed).max(0.0),
        },
        load_before,
        load_after: load(),
    })
}

fn print_table(f: &Figures) {
    let name = match f.case {
        Case::Hydro2d => "hydro_2d",
        Case::Solid2d => "solid_2d",
        Case::Solid3d => "solid_3d",
    };
    println!(
        "{name}: {} particles, {} steps on {} threads in {:.3} s: {:.3e} particle-steps/s ({:.1} neighbours per particle)",
        f.particles, f.steps, f.threads, f.wall_s, f.particle_steps_per_s, f.neighbours_per_particle
    );
    let s = &f.stage_s.timed;
    for (name, t) in [
        ("neighbours", s.neighbours),
        ("density", s.density),
        ("eos", s.eos),
        ("forces", s.forces),
        ("integration", s.integration),
        ("other", f.stage_s.other),
    ] {
        println!(
            "  {name:<12} {t:>8.3} s  {:>5.1} %",
            100.0 * t / f.wall_s.max(f64::MIN_POSITIVE)
        );
    }
    let fmt = |l: Option<[f64; 3]>| {
        l.map_or("unknown".to_string(), |l| {
            format!("{:.2} {:.2} {:.2}", l[0], l[1], l[2])
        })
    };
    println!(
        "  load (1, 5, 15 min) before {}, after {}",
        fmt(f.load_before),
        fmt(f.load_after)
    );
}

pub fn main(a: Args) -> ExitCode {
    let f = match super::with_threads(a.threads, || bench(a.case, a.steps.max(1))) {
        Ok(Ok(f)) => f,
        Ok(Err(e)) | Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    if a.json {
        match serde_json::to_string_pretty(&f) {
            Ok(s) => println!("{s}"),
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::FAILURE;
            }
        }
        return ExitCode::SUCCESS;
    }
    print_table(&f);
    ExitCode::SUCCESS
}
