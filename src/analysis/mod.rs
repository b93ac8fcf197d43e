//! Debris characterisation: what a run's particles became.
//!
//! ```text
//! snapshots.h5 ──> coupling::fragments (friends-of-friends) ──> catalogue (one record per fragment)
//!                                                               └─> distributions ──> plots (PNG)
//! sbm: the NASA Standard Breakup Model on its own (`breakup sbm`) and as the curve beside every
//! distribution; report: `report.json`, `debris.csv` and `plots/` of a run (`breakup report`).
//! ble: the NASA JSC Whipple-shield ballistic-limit equation, the curve beside shield matrices.
//! ```

pub mod ble;
pub mod catalogue;
pub mod components;
pub mod distributions;
pub mod plots;
pub mod report;
pub mod sbm;

use std::path::PathBuf;

/// Why a report cannot be built. Messages name the file concerned.
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    /// A file could not be read or written.
    #[error(transparent)]
    Io(#[from] crate::io::IoError),
    /// The run's deck is invalid or missing.
    #[error(transparent)]
    Deck(#[from] crate::deck::DeckError),
    /// Fragments could not be computed.
    #[error("{file}: {source}")]
    Fragments {
        /// The snapshot file.
        file: PathBuf,
        /// Why.
        source: crate::coupling::FragmentError,
    },
    /// Something the report needs is not in the run's outputs.
    #[error("{file}: missing {what}")]
    Missing {
        /// The file that lacks it.
        file: PathBuf,
        /// What is missing.
        what: String,
    },
    /// The run's outputs disagree with its deck.
    #[error("{file}: {reason}")]
    Inconsistent {
        /// The file concerned.
        file: PathBuf,
        /// What disagrees.
        reason: String,
    },
    /// An input out of its range (a negative thickness given to an empirical equation).
    #[error("{what}: expected {expected}, found {found}")]
    Input {
        /// The quantity.
        what: String,
        /// What it must be.
        expected: String,
        /// Its value.
        found: f64,
    },
    /// A plot could not be drawn or written.
    #[error("cannot draw {file}: {reason}")]
    Plot {
        /// The picture.
        file: PathBuf,
        /// The plotting library's message.
        reason: String,
    },
}
