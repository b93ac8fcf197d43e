//! `breakup run DECK [--out DIR] [--threads N] [--quiet] [--no-report]`.
use crate::driver::{run_deck, RunOptions};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `breakup run`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The deck (TOML).
    deck: PathBuf,
    /// Output directory (default runs/<deck name>/).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// No progress bar or progress lines on stderr (the final line is still printed).
    #[arg(long, short)]
    quiet: bool,
    /// Do not build the debris report (report.json, debris.csv, plots/) at the end.
    #[arg(long)]
    no_report: bool,
}

/// The debris report of the finished run in `dir`.
fn report(dir: &std::path::Path) -> ExitCode {
    let opts = crate::analysis::report::ReportOptions::default();
    match crate::analysis::report::write_report(dir, &opts) {
        Ok(r) => {
            super::report::print_totals(dir, &r, opts.plots);
            ExitCode::SUCCESS
        }
        Err(e) => {
            super::print_error(&e);
            ExitCode::FAILURE
        }
    }
}

pub fn main(a: Args) -> ExitCode {
    let opts = RunOptions {
        out_dir: a.out.clone(),
        write_outputs: true,
        progress: !a.quiet,
    };
    match super::with_threads(a.threads, || run_deck(&a.deck, &opts)) {
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
        Ok(Err(e)) => {
            super::print_error(&e);
            ExitCode::FAILURE
        }
        Ok(Ok(s)) => {
            println!(
                "{}: {} particles, {} steps to t = {:.4e} s in {:.2} s wall ({:.3e} particle-steps/s), energy error {:.2e}, momentum error {:.2e} kg m/s",
                s.out_dir.as_deref().unwrap_or("-"),
                s.particles,
                s.steps,
                s.end_time_s,
                s.wall_s,
                s.particle_steps_per_s,
                s.energy_rel_error,
                s.momentum_abs_error
            );
            match (a.no_report, s.out_dir.as_deref()) {
                (false, Some(dir)) => report(std::path::Path::new(dir)),
                _ => ExitCode::SUCCESS,
            }
        }
    }
}
