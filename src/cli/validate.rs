//! `breakup validate [CASE…] [--json FILE] [--quick] [--threads N]`.
use crate::io::atomic::write_atomic;
use crate::validate::{self, Level};
use std::path::PathBuf;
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
}

pub fn main(a: Args) -> ExitCode {
    if a.list {
        for c in validate::registry() {
            println!("{:<14} {}", c.name, c.about);
        }
        return ExitCode::SUCCESS;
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
    let failed = rows.iter().filter(|r| !r.pass).count();
    println!("{} passed, {} failed", rows.len() - failed, failed);
    if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
