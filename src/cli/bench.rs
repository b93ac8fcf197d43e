//! `breakup bench [--steps N] [--threads N] [--json]`: a fixed 2D Mie–Grüneisen aluminium
//! impact of about 10⁵ particles (`decks/bench_2d.toml`, embedded), stepped a fixed number of
//! times; prints particle-steps per second and the wall time of each stage.
use crate::deck;
use crate::sim::Simulation;
use serde::Serialize;
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

const DECK: &str = include_str!("../../decks/bench_2d.toml");

/// Arguments of `breakup bench`.
#[derive(clap::Args, Debug)]
pub struct Args {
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

#[derive(Serialize)]
struct Figures {
    particles: usize,
    steps: u64,
    threads: usize,
    wall_s: f64,
    particle_steps_per_s: f64,
    neighbours_per_particle: f64,
    stage_s: crate::sim::StageTimers,
}

fn bench(steps: u64) -> Result<Figures, String> {
    let path = Path::new("decks/bench_2d.toml");
    let value = deck::parse_value(path, DECK).map_err(|e| e.to_string())?;
    let d = deck::from_value(path, value).map_err(|e| e.to_string())?;
    let scene = deck::build_scene(path, d).map_err(|e| e.to_string())?;
    let p = scene.particles::<2>().map_err(|e| e.to_string())?;
    let mut sim = Simulation::new(p, scene.materials.clone(), scene.sph_options())
        .map_err(|e| e.to_string())?;
    sim.step(f64::INFINITY).map_err(|e| e.to_string())?;
    sim.timers = Default::default();
    let start = Instant::now();
    for _ in 0..steps {
        sim.step(f64::INFINITY).map_err(|e| e.to_string())?;
    }
    let wall = start.elapsed().as_secs_f64();
    let n = sim.particles.len();
    Ok(Figures {
        particles: n,
        steps,
        threads: rayon::current_num_threads(),
        wall_s: wall,
        particle_steps_per_s: n as f64 * steps as f64 / wall,
        neighbours_per_particle: sim.pairs() as f64 / n as f64,
        stage_s: sim.timers,
    })
}

pub fn main(a: Args) -> ExitCode {
    let f = match super::with_threads(a.threads, || bench(a.steps.max(1))) {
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
    println!(
        "bench_2d: {} particles, {} steps on {} threads in {:.3} s: {:.3e} particle-steps/s ({:.1} neighbours per particle)",
        f.particles, f.steps, f.threads, f.wall_s, f.particle_steps_per_s, f.neighbours_per_particle
    );
    let s = &f.stage_s;
    let total = s.neighbours + s.density + s.eos + s.forces + s.integration;
    for (name, t) in [
        ("neighbours", s.neighbours),
        ("density", s.density),
        ("eos", s.eos),
        ("forces", s.forces),
        ("integration", s.integration),
    ] {
        println!(
            "  {name:<12} {t:>8.3} s  {:>5.1} %",
            100.0 * t / total.max(f64::MIN_POSITIVE)
        );
    }
    ExitCode::SUCCESS
}
