//! `breakup run DECK [--out DIR] [--threads N] [--quiet] [--no-report] [--restart FILE]`.
//!
//! SIGINT and SIGTERM raise a flag that the driver polls every step: it writes a final
//! checkpoint and a `summary.json` marked `"interrupted": true`, and the command exits 130.
//! During the set-up (reading the deck and the URDF, laying the particles, the first
//! neighbour search, the t = 0 outputs and checkpoint) they end the process at once with exit
//! status 130: there is nothing to save yet.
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
    /// Do not build the debris report (report.json, debris.csv, plots/) nor report.html at the end.
    #[arg(long)]
    no_report: bool,
    /// Stop after this many steps in all (a checkpoint is written there).
    #[arg(long)]
    max_steps: Option<u64>,
    /// Continue from a checkpoint (`DIR/checkpoint.h5`); the outputs stay in DIR unless --out.
    #[arg(long)]
    restart: Option<PathBuf>,
    /// The memory the run may need ("16 GiB", "500 MB", bytes); default: the deck's
    /// simulation.memory_limit, else the available memory.
    #[arg(long, value_parser = memory_limit)]
    memory_limit: Option<u64>,
}

fn memory_limit(s: &str) -> Result<u64, String> {
    crate::deck::scene::memory::parse_size(s)
        .ok_or_else(|| format!("expected a memory size such as \"16 GiB\", found {s:?}"))
}

/// The debris report of the finished run in `dir`, then its `report.html` (written even when
/// the debris report fails, so the page says what there is).
fn report(dir: &std::path::Path) -> ExitCode {
    let opts = crate::analysis::report::ReportOptions::default();
    let code = match crate::analysis::report::write_report(dir, &opts) {
        Ok(r) => {
            super::report::print_totals(dir, &r, opts.plots);
            ExitCode::SUCCESS
        }
        Err(e) => {
            super::print_error(&e);
            ExitCode::FAILURE
        }
    };
    if super::report::write_html(dir) {
        code
    } else {
        ExitCode::FAILURE
    }
}

/// The directory of a run that stopped with `e`: `--out`, else the interrupted run's checkpoint's.
fn stopped_dir(e: &crate::driver::RunError, out: Option<&std::path::Path>) -> Option<PathBuf> {
    match e {
        crate::driver::RunError::Interrupted { checkpoint, .. } => std::path::Path::new(checkpoint)
            .parent()
            .map(|d| d.to_path_buf()),
        // The folder belongs to the run that holds its lock: its page is that run's to write.
        crate::driver::RunError::Io(crate::io::IoError::Locked { .. }) => None,
        _ => out.map(|d| d.to_path_buf()),
    }
}

pub fn main(a: Args) -> ExitCode {
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let in_setup = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(true));
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        let setup = signal_hook::flag::register_conditional_shutdown(
            sig,
            130,
            std::sync::Arc::clone(&in_setup),
        );
        let flag = signal_hook::flag::register(sig, std::sync::Arc::clone(&stop));
        if let Err(e) = setup.and(flag) {
            eprintln!("warning: cannot catch signal {sig}: {e}");
        }
    }
    if let Ok((value, _)) = crate::deck::load(&a.deck) {
        for b in crate::deck::bare_numbers(&value) {
            eprintln!("warning: deck {}: {b}", a.deck.display());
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
        in_setup: Some(in_setup),
        max_steps: a.max_steps,
        ledger: false,
        memory_limit: a.memory_limit,
    };
    match super::with_threads(a.threads, || run_deck(&a.deck, &opts)) {
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
        Ok(Err(e)) => {
            super::print_error(&e);
            // What a stopped run wrote still gets its page (it says why the run stopped).
            let dir = stopped_dir(&e, opts.out_dir.as_deref())
                .filter(|d| d.join("summary.json").exists());
            if let (false, Some(dir)) = (a.no_report, dir) {
                super::report::write_html(&dir);
            }
            match e {
                crate::driver::RunError::Interrupted { .. } => ExitCode::from(130),
                _ => ExitCode::FAILURE,
            }
        }
        Ok(Ok(s)) => {
            println!("{}", super::report::closing_line(&s));
            match (a.no_report, s.out_dir.as_deref()) {
                (false, Some(dir)) => report(std::path::Path::new(dir)),
                _ => ExitCode::SUCCESS,
            }
        }
    }
}
