//! The per-output files of a run, kept in step: `snapshots.h5`, its XDMF index
//! `snapshots.xdmf` and `series.csv`. The driver hands each output's [`Frame`] and
//! [`SeriesRow`] to [`RunOutputs::push`]; each file is complete on disk after every push.

use std::path::{Path, PathBuf};

use super::series::{SeriesRow, SeriesWriter};
use super::snapshot::{Frame, SnapshotWriter};
use super::xdmf::XdmfWriter;
use super::IoError;

/// The writers of one run directory.
#[derive(Debug)]
pub struct RunOutputs {
    dir: PathBuf,
    snapshots: SnapshotWriter,
    xdmf: XdmfWriter,
    series: SeriesWriter,
}

impl RunOutputs {
    /// Writers for `dir` (which must exist) in dimension `dimension`; `deck` is the deck's file
    /// name, recorded in `snapshots.h5`.
    pub fn new(dir: &Path, dimension: usize, deck: &str) -> Self {
        RunOutputs {
            dir: dir.to_path_buf(),
            snapshots: SnapshotWriter::new(dir.join("snapshots.h5"), dimension, deck),
            xdmf: XdmfWriter::new(dir, "snapshots.h5", dimension),
            series: SeriesWriter::new(dir.join("series.csv"), dimension),
        }
    }

    /// Writes one output: the snapshot, then the index that points into it, then the row.
    pub fn push(&mut self, frame: Frame, row: SeriesRow) -> Result<(), IoError> {
        // The index needs a position; with `fields` excluding it there is nothing to index.
        let entry = match frame.field("position") {
            Some(_) => Some(self.xdmf.entry(&frame)?),
            None => None,
        };
        self.snapshots.push(frame)?;
        if let Some(e) = entry {
            self.xdmf.commit(e)?;
        }
        self.series.push(row)
    }

    /// Snapshots written so far.
    pub fn frames(&self) -> usize {
        self.snapshots.frames()
    }

    /// The run directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }
}
