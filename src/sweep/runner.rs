//! Running the cases of a matrix: all of them on one machine (`jobs` workers, one case each at a
//! time, each case on a rayon pool of one thread so that the physics is that of a serial run
//! whatever `jobs` is), one of them (`--case K`, for scheduler job arrays), or none (`--collect`:
//! the tables of what is done).
//!
//! Resumable: a case is finished when `DIR/cases/<hash>/row.json` exists with that hash and
//! status `ok` (or `failed`, unless `retry_failed`); a finished case is not run again. A case
//! that fails (invalid deck, non-physical state, a panic in the solver) gets a `failed` row with
//! its error and the others go on.

use super::matrix::{Case, Matrix};
use super::metrics::{measure, CaseInputs, CaseMetrics};
use super::results::{self, read_row, table, write_row, CaseRow, CaseStatus, SweepTable};
use super::{plots, SweepError};
use crate::analysis::report::{write_report, ReportOptions};
use crate::deck;
use crate::driver::{run_deck, RunOptions};
use crate::io::atomic::write_atomic;
use crate::io::IoError;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// How to run a study.
#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// Output directory: `cases/<hash>/` per case, `sweep.csv`, `sweep.json`, `plots/`.
    pub out_dir: PathBuf,
    /// Cases run at once (each on one thread); at least 1.
    pub jobs: usize,
    /// Progress bar over the cases on stderr.
    pub progress: bool,
    /// Run failed cases again instead of keeping their rows.
    pub retry_failed: bool,
    /// Draw `plots/*.png` with the tables.
    pub plots: bool,
}

impl SweepOptions {
    /// Options for `matrix` with the default output directory `sweeps/<name>/`, one job, no
    /// progress, plots on.
    pub fn new(matrix: &Matrix) -> Self {
        SweepOptions {
            out_dir: PathBuf::from("sweeps").join(&matrix.name),
            jobs: 1,
            progress: false,
            retry_failed: false,
            plots: true,
        }
    }
}

/// What a sweep did.
#[derive(Clone, Debug)]
pub struct SweepOutcome {
    /// The table written (every case).
    pub table: SweepTable,
    /// Cases run now.
    pub ran: usize,
    /// Cases found finished and not run again.
    pub skipped: usize,
    /// Wall time of the sweep, s.
    pub wall_s: f64,
    /// Workers that ran cases (jobs, or MPI ranks other than 0).
    pub workers: usize,
}

/// The directory of a case's outputs.
pub fn case_dir(out: &Path, case: &Case) -> PathBuf {
    out.join("cases").join(&case.hash)
}

/// The case's row if it is finished (see the module doc).
pub fn finished(out: &Path, case: &Case, retry_failed: bool) -> Option<CaseRow> {
    let row = read_row(&case_dir(out, case).join("row.json"))?;
    let done = match row.status {
        CaseStatus::Ok => row.metrics.is_some(),
        CaseStatus::Failed => !retry_failed,
        CaseStatus::Pending => false,
    };
    (done && row.hash == case.hash).then(|| CaseRow {
        index: case.index,
        name: case.name.clone(),
        params: case.params.clone(),
        ..row
    })
}

/// An error and its causes on one line.
fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut src = e.source();
    while let Some(c) = src {
        s.push_str(": ");
        s.push_str(&c.to_string());
        src = c.source();
    }
    s
}

/// Runs, reports and measures the case whose `deck.toml` is in `dir`, on the current thread pool.
fn execute(matrix: &Matrix, dir: &Path) -> Result<CaseMetrics, String> {
    let deck_file = dir.join("deck.toml");
    let opts = RunOptions {
        out_dir: Some(dir.to_path_buf()),
        write_outputs: true,
        ..Default::default()
    };
    let summary = run_deck(&deck_file, &opts).map_err(|e| chain(&e))?;
    let ropts = ReportOptions {
        deck: Some(deck_file.clone()),
        min_particles: matrix.metrics.min_particles(),
        plots: false,
        ..ReportOptions::default()
    };
    let report = write_report(dir, &ropts).map_err(|e| format!("report: {}", chain(&e)))?;
    let (_, parsed) = deck::load(&deck_file).map_err(|e| chain(&e))?;
    let scene = deck::build_scene(&deck_file, parsed).map_err(|e| chain(&e))?;
    let inputs = CaseInputs {
        scene: &scene,
        report: &report,
        run: (
            summary.particles,
            summary.steps,
            summary.end_time_s,
            summary.energy_rel_error,
        ),
        projectile: matrix.projectile,
        settings: &matrix.metrics,
    };
    measure(dir, &inputs).map_err(|e| format!("metrics: {}", chain(&e)))
}

/// Runs one case into `DIR/cases/<hash>/` (whether or not it is finished) and writes its
/// `row.json`. Never fails: whatever goes wrong, panics included, is the row's `error`.
pub fn run_case(matrix: &Matrix, case: &Case, out: &Path) -> CaseRow {
    let start = Instant::now();
    let dir = case_dir(out, case);
    let mut row = CaseRow::pending(case);
    row.threads = 1;
    let prepared = std::fs::create_dir_all(&dir)
        .map_err(|source| IoError::Write {
            path: dir.clone(),
            source,
        })
        .and_then(|_| write_atomic(&dir.join("deck.toml"), case.deck_text.as_bytes()))
        .map_err(|e| chain(&e));
    let result = prepared.and_then(|_| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .map_err(|e| format!("cannot start a thread: {e}"))?;
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            pool.install(|| execute(matrix, &dir))
        }))
        .unwrap_or_else(|p| {
            let msg = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            Err(format!("the case panicked: {msg}"))
        })
    });
    match result {
        Ok(m) => {
            row.status = CaseStatus::Ok;
            row.metrics = Some(m);
        }
        Err(e) => {
            row.status = CaseStatus::Failed;
            row.error = Some(e);
        }
    }
    row.wall_s = start.elapsed().as_secs_f64();
    // The case's page, from whatever it wrote (a failed run's summary says why it stopped).
    if dir.join("summary.json").exists() {
        let _ = crate::io::html::write_run_report(&dir);
    }
    if let Err(e) = write_row(&dir.join("row.json"), &row) {
        let note = format!("cannot record the row: {}", chain(&e));
        row.error = Some(match row.error.take() {
            Some(old) => format!("{old}; {note}"),
            None => note,
        });
    }
    row
}

/// A progress bar over `n` cases (hidden unless `show`).
fn bar(show: bool, n: usize) -> ProgressBar {
    let target = if show {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let b = ProgressBar::with_draw_target(Some(n as u64), target);
    let style = ProgressStyle::with_template(
        "{bar:30.cyan/blue} {pos}/{len} cases [{elapsed_precise}, ETA {eta}] {msg}",
    )
    .unwrap_or_else(|_| ProgressStyle::default_bar());
    b.set_style(style);
    b
}

/// Creates the output folder and reads the rows of the cases already finished there (by slot,
/// `None` for a case still to run); returns them with the cases still to run, in order.
pub fn pending<'m>(
    matrix: &'m Matrix,
    opts: &SweepOptions,
) -> Result<(Vec<Option<CaseRow>>, Vec<&'m Case>), SweepError> {
    let out = &opts.out_dir;
    std::fs::create_dir_all(out).map_err(|source| IoError::Write {
        path: out.clone(),
        source,
    })?;
    let rows: Vec<Option<CaseRow>> = matrix
        .cases
        .iter()
        .map(|c| finished(out, c, opts.retry_failed))
        .collect();
    let todo = matrix
        .cases
        .iter()
        .filter(|c| rows[c.index].is_none())
        .collect();
    Ok((rows, todo))
}

/// Runs every unfinished case of `matrix` with `opts.jobs` workers, then writes the tables (and
/// plots). Errors only when the tables or plots cannot be written.
pub fn run_sweep(matrix: &Matrix, opts: &SweepOptions) -> Result<SweepOutcome, SweepError> {
    let start = Instant::now();
    let out = &opts.out_dir;
    let (mut rows, todo) = pending(matrix, opts)?;
    let skipped = matrix.cases.len() - todo.len();
    let progress = bar(opts.progress && !todo.is_empty(), todo.len());
    if skipped > 0 {
        progress.println(format!(
            "{skipped} cases already finished in {}",
            out.display()
        ));
    }
    let next = AtomicUsize::new(0);
    let workers = opts.jobs.clamp(1, todo.len().max(1));
    let (tx, rx) = std::sync::mpsc::channel::<CaseRow>();
    std::thread::scope(|s| {
        for _ in 0..workers {
            let tx = tx.clone();
            let (next, todo) = (&next, &todo);
            s.spawn(move || loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(case) = todo.get(i) else { break };
                if tx.send(run_case(matrix, case, out)).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        for row in rx {
            progress.set_message(format!(
                "{} {} ({:.1} s)",
                row.status.name(),
                row.name,
                row.wall_s
            ));
            progress.inc(1);
            let i = row.index;
            rows[i] = Some(row);
        }
    });
    progress.finish_and_clear();
    let rows: Vec<CaseRow> = rows
        .into_iter()
        .zip(&matrix.cases)
        .map(|(r, c)| r.unwrap_or_else(|| CaseRow::pending(c)))
        .collect();
    let table = write_all(matrix, out, rows, opts.plots)?;
    Ok(SweepOutcome {
        table,
        ran: todo.len(),
        skipped,
        wall_s: start.elapsed().as_secs_f64(),
        workers,
    })
}

pub(crate) fn write_all(
    matrix: &Matrix,
    out: &Path,
    rows: Vec<CaseRow>,
    draw: bool,
) -> Result<SweepTable, SweepError> {
    let t = table(matrix, rows);
    results::write_tables(out, &t)?;
    if draw {
        plots::write_plots(&out.join("plots"), &t)?;
    }
    super::html::write_sweep_html(out, &t)?;
    Ok(t)
}

/// Runs case `k` of `matrix` unless it is finished (for scheduler job arrays); writes only its
/// `row.json`. Returns its row and whether it ran now.
pub fn run_one(
    matrix: &Matrix,
    k: usize,
    opts: &SweepOptions,
) -> Result<(CaseRow, bool), SweepError> {
    let case = matrix.cases.get(k).ok_or_else(|| SweepError::NoSuchCase {
        file: matrix.file.clone(),
        case: k,
        count: matrix.cases.len(),
    })?;
    match finished(&opts.out_dir, case, opts.retry_failed) {
        Some(row) => Ok((row, false)),
        None => Ok((run_case(matrix, case, &opts.out_dir), true)),
    }
}

/// The tables (and plots) of what is finished in `opts.out_dir`, unfinished cases as `pending`.
pub fn collect(matrix: &Matrix, opts: &SweepOptions) -> Result<SweepTable, SweepError> {
    let rows = matrix
        .cases
        .iter()
        .map(|c| finished(&opts.out_dir, c, false).unwrap_or_else(|| CaseRow::pending(c)))
        .collect();
    std::fs::create_dir_all(&opts.out_dir).map_err(|source| IoError::Write {
        path: opts.out_dir.clone(),
        source,
    })?;
    write_all(matrix, &opts.out_dir, rows, opts.plots)
}
