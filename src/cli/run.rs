//! `breakup run DECK [--out DIR] [--threads N] [--quiet] [--no-report] [--restart FILE]`.
//!
//! SIGINT and SIGTERM raise a flag that the driver polls every step: it writes a final
//! checkpoint and a `summary.json` marked `"interrupted": true`, and the command exits 130.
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
    /// Stop after this many steps in all (a checkpoint is written there).
    #[arg(long)]
    max_steps: Option<u64>,
    /// Continue from a checkpoint (`DIR/checkpoint.h5`); the outputs stay in DIR unless --out.
    #[arg(long)]
    restart: Option<PathBuf>,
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
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        if let Err(e) = signal_hook::flag::register(sig, std::sync::Arc::clone(&stop)) {
            eprintln!("warning: cannot catch signal {sig}: {e}");
        }
    }
    let out_dir = a.out.clone().or_else(|| {
        a.restart
            .as_ref()
            .and_then(|r| r.parent().map(|d| d.to_path_buf()))
    });
    let opts = RunOptions {
        out_dir,
        write_outputs: true,
        progress: !a.quiet,
        restart: a.restart.clone(),
        stop: Some(stop),
        max_steps: a.max_steps,
        ledger: false,
    };
    match super::with_threads(a.threads, || run_deck(&a.deck, &opts)) {
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
        Ok(Err(e)) => {
            super::print_error(&e);
            match e {
                crate::driver::RunError::Interrupted { .. } => ExitCode::from(130),
                _ => ExitCode::FAILURE,
            }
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
            if let Some(h) = &s.handover {
                let st = &h.stats;
                println!(
                    "  handover: {} freezes, {} wakes, {} SPH steps ({:.3e} particle-steps), {} rigid-only steps over {:.3e} s; ledger drift mass {:.1e}, momentum {:.1e}, angular momentum {:.1e}, energy {:.1e} (the SPH errors above count SPH particles only)",
                    st.freezes,
                    st.wakes,
                    st.sph_steps,
                    st.sph_particle_steps as f64,
                    st.rigid_only_steps,
                    st.rigid_only_time,
                    h.drift.mass,
                    h.drift.momentum,
                    h.drift.angular_momentum,
                    h.drift.energy
                );
            }
            match (a.no_report, s.out_dir.as_deref()) {
                (false, Some(dir)) => report(std::path::Path::new(dir)),
                _ => ExitCode::SUCCESS,
            }
        }
    }
}
