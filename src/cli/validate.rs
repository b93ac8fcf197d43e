//! `breakup validate [CASE…] [--json FILE] [--quick] [--threads N] [--plot DIR [--from FILE…]]`.
use crate::io::atomic::write_atomic;
use crate::validate::{self, Level, Row};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `breakup validate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Cases to run (default: all). `--list` shows them.
    cases: Vec<String>,
    /// Also write the rows as a JSON array to FILE.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Run only the two coarsest resolutions (CI's reduced run).
    #[arg(long)]
    quick: bool,
    /// List the cases and exit.
    #[arg(long)]
    list: bool,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Draw error against wall time for every case into DIR (one PNG per case, and index.md
    /// with the convergence orders).
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
    /// With --plot: take the rows from these JSON files (written by --json) instead of running
    /// the cases; a case in several files is taken from the last.
    #[arg(long, value_name = "FILE", requires = "plot", num_args = 1..)]
    from: Vec<PathBuf>,
}

/// A [`Row`] as `--json` writes it: a value or tolerance that is not a number (a resolution
/// whose tolerance is not asserted) is `null`.
#[derive(serde::Deserialize)]
struct Stored {
    case: String,
    resolution: String,
    metric: String,
    value: Option<f64>,
    tolerance: Option<f64>,
    pass: bool,
    wall_s: f64,
    particles: usize,
    steps: u64,
}

impl From<Stored> for Row {
    fn from(s: Stored) -> Row {
        Row {
            case: s.case,
            resolution: s.resolution,
            metric: s.metric,
            value: s.value.unwrap_or(f64::NAN),
            tolerance: s.tolerance.unwrap_or(f64::NAN),
            pass: s.pass,
            wall_s: s.wall_s,
            particles: s.particles,
            steps: s.steps,
        }
    }
}

/// The rows of `files`, a case found in several taken from the last file that has it.
fn read_rows(files: &[PathBuf]) -> Result<Vec<Row>, String> {
    let mut rows: Vec<Row> = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(f)
            .map_err(|e| format!("cannot read `{}`: {e}", f.display()))?;
        let stored: Vec<Stored> = serde_json::from_str(&text).map_err(|e| {
            format!(
                "`{}` is not a JSON array of validation rows (as `breakup validate --json` writes): {e}",
                f.display()
            )
        })?;
        let new: Vec<Row> = stored.into_iter().map(Row::from).collect();
        rows.retain(|r| !new.iter().any(|n| n.case == r.case));
        rows.extend(new);
    }
    Ok(rows)
}

/// Writes the figures; false (the error printed) when it could not.
fn plot(dir: &Path, rows: &[Row]) -> bool {
    match validate::plot::write_plots(dir, rows) {
        Ok(files) => {
            for f in files {
                println!("wrote {}", f.display());
            }
            true
        }
        Err(e) => {
            super::print_error(&e);
            false
        }
    }
}

pub fn main(a: Args) -> ExitCode {
    if a.list {
        for c in validate::registry() {
            println!("{:<14} {}", c.name, c.about);
        }
        return ExitCode::SUCCESS;
    }
    if let (Some(dir), false) = (&a.plot, a.from.is_empty()) {
        return match read_rows(&a.from) {
            Ok(rows) if plot(dir, &rows) => ExitCode::SUCCESS,
            Ok(_) => ExitCode::FAILURE,
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        };
    }
    let level = if a.quick { Level::Quick } else { Level::Full };
    let rows = match super::with_threads(a.threads, || validate::run(&a.cases, level)) {
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
        Ok(Err(e)) => {
            super::print_error(&e);
            return ExitCode::FAILURE;
        }
        Ok(Ok(rows)) => rows,
    };
    print!("{}", validate::table(&rows));
    if let Some(path) = &a.json {
        let json = match serde_json::to_vec_pretty(&rows) {
            Ok(j) => j,
            Err(e) => {
                eprintln!("error: cannot encode the rows as JSON: {e}");
                return ExitCode::FAILURE;
            }
        };
        if let Err(e) = write_atomic(path, &json) {
            super::print_error(&e);
            return ExitCode::FAILURE;
        }
    }
    if let Some(dir) = &a.plot {
        if !plot(dir, &rows) {
            return ExitCode::FAILURE;
        }
    }
    let failed = rows.iter().filter(|r| !r.pass).count();
    println!("{} passed, {} failed", rows.len() - failed, failed);
    if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
