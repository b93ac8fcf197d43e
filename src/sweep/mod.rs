//! Component-matrix studies (`breakup sweep`): many small runs over components × impact
//! conditions, and one table of what each did.
//!
//! ```text
//! matrix.toml ──> matrix::Matrix::load ──> cases (deck::set_key on the base deck, each checked)
//!                 └─> runner::run_sweep (one case per worker, each single-threaded; resumable)
//!                       └─> DIR/cases/<hash>/ (the run's outputs, report.json, row.json)
//!                 └─> results: DIR/sweep.csv, DIR/sweep.json; plots: DIR/plots/*.png; DIR/sweep.html
//! ```
//!
//! - [`matrix`]: the matrix deck (a base deck or component axis, `[[axes]]` combined as a full
//!   product, `[[cases]]` listed; or a union of such products as `[[study]]` blocks), expanded
//!   into [`Case`]s that are ordinary decks, each validated before anything runs; a case is
//!   identified by the hash of its resolved deck text.
//! - [`metrics`]: the figures of one finished case (perforation, hole size, crater depth, ejecta,
//!   fragments, debris speed and spread), each defined precisely in its doc comment.
//! - [`runner`]: runs the cases on one machine (`--jobs N`), one at a time (`--case K`, for
//!   scheduler job arrays), or collects what is done (`--collect`).
//! - [`results`]: the row of a case and the `sweep.csv` / `sweep.json` tables.
//! - [`plots`]: perforation maps (ballistic-limit curves) over speed × thickness and the
//!   fragment count and debris speed against impact speed, per component.
//! - [`html`]: `sweep.html`, the study's page (case table, plots, links to each case's
//!   `report.html`, failed cases).
//! - `mpi` (cargo feature `mpi`, off by default): under `mpirun -n N`, rank 0 hands out cases
//!   to the other ranks and gathers their rows.

mod case;
pub mod html;
pub mod matrix;
pub mod metrics;
#[cfg(feature = "mpi")]
pub mod mpi;
pub mod plots;
pub mod results;
pub mod runner;

pub use matrix::{Case, Matrix};
pub use results::{CaseRow, CaseStatus};
pub use runner::{collect, run_one, run_sweep, SweepOptions, SweepOutcome};

use std::path::PathBuf;

/// Why a matrix study cannot go on. A failing *case* is not an error: it is a row with its
/// error, and the other cases run.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The matrix file cannot be read or is not valid TOML.
    #[error(transparent)]
    Read(#[from] crate::deck::DeckError),
    /// A key of the matrix file is wrong.
    #[error("matrix {file}: key `{key}`: {message}")]
    Matrix {
        /// The matrix file.
        file: PathBuf,
        /// Key path in the matrix file, e.g. `axes[1].values`.
        key: String,
        /// What was expected and what was found.
        message: String,
    },
    /// A case cannot be made from its base deck (a key path that does not exist, a value the
    /// deck rejects).
    #[error("matrix {file}: case {case} ({name}): key `{key}`: {message}")]
    Case {
        /// The matrix file.
        file: PathBuf,
        /// Case index (0-based, as `--case` takes it).
        case: usize,
        /// Case name.
        name: String,
        /// The deck key concerned.
        key: String,
        /// What is wrong, with the base deck's file where the deck check says it.
        message: String,
    },
    /// A file of the study cannot be written or read.
    #[error(transparent)]
    Io(#[from] crate::io::IoError),
    /// `--case K` names no case.
    #[error("matrix {file} has {count} cases (0 to {last}), no case {case}", last = count.saturating_sub(1))]
    NoSuchCase {
        /// The matrix file.
        file: PathBuf,
        /// The index asked for.
        case: usize,
        /// How many cases there are.
        count: usize,
    },
    /// A plot could not be drawn.
    #[error("cannot draw {file}: {reason}")]
    Plot {
        /// The picture.
        file: PathBuf,
        /// Why.
        reason: String,
    },
    /// The MPI layer failed (feature `mpi`).
    #[error("mpi: {0}")]
    Mpi(String),
}
