//! `breakup sbm --target-mass M --projectile-mass m --speed v [--json]`: the NASA Standard
//! Breakup Model of a collision, without a simulation.
use crate::analysis::sbm::{Collision, SbmSummary};
use crate::units::{parse_quantity, Dim};
use std::process::ExitCode;

/// Arguments of `breakup sbm`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Target mass, with units ("1000 kg").
    #[arg(long)]
    target_mass: String,
    /// Projectile mass, with units ("570 g").
    #[arg(long)]
    projectile_mass: String,
    /// Impact speed, with units ("6.8 km/s").
    #[arg(long)]
    speed: String,
    /// Print a JSON object instead of text.
    #[arg(long)]
    json: bool,
}

pub fn main(a: Args) -> ExitCode {
    let parse = |key: &str, text: &str, dim: Dim| {
        parse_quantity(text, dim)
            .map_err(|e| format!("--{key}: {e}"))
            .and_then(|v| {
                if v > 0.0 && v.is_finite() {
                    Ok(v)
                } else {
                    Err(format!("--{key}: must be positive, found {text:?}"))
                }
            })
    };
    let values = (
        parse("target-mass", &a.target_mass, Dim::MASS),
        parse("projectile-mass", &a.projectile_mass, Dim::MASS),
        parse("speed", &a.speed, Dim::VELOCITY),
    );
    let (mt, mp, v) = match values {
        (Ok(mt), Ok(mp), Ok(v)) => (mt, mp, v),
        (a, b, c) => {
            for e in [a.err(), b.err(), c.err()].into_iter().flatten() {
                eprintln!("error: {e}");
            }
            return ExitCode::from(2);
        }
    };
    let s = SbmSummary::new(Collision::new(mt, mp, v));
    if a.json {
        match serde_json::to_string_pretty(&s) {
            Ok(j) => println!("{j}"),
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::FAILURE;
            }
        }
    } else {
        let c = &s.collision;
        println!(
            "EMR = {:.1} J/g ({}), M = {:.4e} kg\nN(>1 mm) = {:.1}\nN(>1 cm) = {:.1}\nN(>10 cm) = {:.1}",
            c.energy_to_mass_j_per_g,
            if c.catastrophic { "catastrophic" } else { "non-catastrophic" },
            c.mass_m_kg,
            s.n_gt_1mm,
            s.n_gt_1cm,
            s.n_gt_10cm
        );
    }
    ExitCode::SUCCESS
}
