//! `report.html` of a run and the page pieces `sweep.html` shares ([`page`]).
//!
//! The run report reads only the files the run left in its directory, so it serves a finished,
//! a failed, an interrupted and a half-written run alike, and `breakup report DIR --html` can
//! rebuild it later:
//!
//! ```text
//! summary.json ──> header banner (finished / interrupted / stopped by an error), figures, limiters
//! deck (summary.json `deck`) ──> key parameters, the whole deck folded
//! series.csv, ledger.csv ──> history charts (energy, momentum; the ledger by representation)
//! frames/*.png ──> the frames strip          report.json, plots/*.png ──> the debris section
//! summary.json `handover`, `rigid` ──> the freeze / wake / joint-break timeline
//! ```
//!
//! A missing optional file leaves its section out (the page says which file it lacked); a
//! file that exists but cannot be parsed is reported in the page, not as an error: the page is
//! for reading what there is. Only writing the page itself can fail.

mod charts;
mod csv;
pub mod page;
mod run;
mod sections;

pub use csv::Csv;
pub use run::{render_run_report, write_run_report};
