//! `series.csv`: one row of global figures per output step (energy budget, momentum, the step
//! and what limited it, peak pressure), for plotting a run's history without opening HDF5.
//!
//! The file is small, so it is rewritten whole (atomically) after every output: a reader never
//! sees a torn row, and a crash leaves the rows written so far.

use std::path::{Path, PathBuf};

use super::{atomic, IoError};

/// The global figures of one output step.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SeriesRow {
    /// Simulated time, s.
    pub time_s: f64,
    /// The last time step taken that was not shortened to land on an output, s (0 before).
    pub dt_s: f64,
    /// The criterion that limited that step (`cfl`, `viscosity`, `growth`, …; `none` before).
    pub dt_limiter: String,
    /// Σ ½ m v², J (per unit length in 2D, per unit area in 1D).
    pub kinetic_j: f64,
    /// Σ m e, J.
    pub internal_j: f64,
    /// Deviatoric elastic strain energy, J: a part of `internal_j`, reported apart.
    pub elastic_j: f64,
    /// kinetic + internal + work done on fixed particles, J (elastic is inside internal).
    pub total_j: f64,
    /// Σ m v, kg m/s, D components.
    pub momentum: Vec<f64>,
    /// Active particles.
    pub particles: usize,
    /// Largest particle pressure, Pa.
    pub max_pressure_pa: f64,
}

/// Accumulates rows and keeps `series.csv` complete after every push.
#[derive(Debug)]
pub struct SeriesWriter {
    path: PathBuf,
    dimension: usize,
    rows: Vec<SeriesRow>,
}

impl SeriesWriter {
    /// A writer for `path` in a run of dimension `dimension` (the number of momentum columns).
    pub fn new(path: impl Into<PathBuf>, dimension: usize) -> Self {
        SeriesWriter {
            path: path.into(),
            dimension,
            rows: Vec::new(),
        }
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The CSV header line (without newline).
    pub fn header(&self) -> String {
        let mut cols = vec![
            "time_s",
            "dt_s",
            "dt_limiter",
            "kinetic_j",
            "internal_j",
            "elastic_j",
            "total_j",
        ];
        cols.extend(
            ["momentum_x", "momentum_y", "momentum_z"]
                .iter()
                .take(self.dimension),
        );
        cols.extend(["particles", "max_pressure_pa"]);
        cols.join(",")
    }

    /// Adds a row and rewrites the file; on error the row is dropped and the old file kept.
    pub fn push(&mut self, row: SeriesRow) -> Result<(), IoError> {
        if row.momentum.len() != self.dimension {
            return Err(IoError::Invalid {
                path: self.path.clone(),
                reason: format!(
                    "a row has {} momentum components in a {}D run",
                    row.momentum.len(),
                    self.dimension
                ),
            });
        }
        self.rows.push(row);
        let header = self.header();
        let rows = &self.rows;
        let result = atomic::write_atomic_with(&self.path, |w| {
            writeln!(w, "{header}")?;
            for r in rows {
                write!(
                    w,
                    "{:e},{:e},{},{:e},{:e},{:e},{:e}",
                    r.time_s,
                    r.dt_s,
                    r.dt_limiter,
                    r.kinetic_j,
                    r.internal_j,
                    r.elastic_j,
                    r.total_j
                )?;
                for p in &r.momentum {
                    write!(w, ",{p:e}")?;
                }
                writeln!(w, ",{},{:e}", r.particles, r.max_pressure_pa)?;
            }
            Ok(())
        });
        if result.is_err() {
            self.rows.pop();
        }
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_have_as_many_columns_as_the_header() {
        let dir = std::env::temp_dir().join(format!("breakup-series-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut w = SeriesWriter::new(dir.join("series.csv"), 2);
        let row = SeriesRow {
            time_s: 1e-6,
            dt_s: 2e-9,
            dt_limiter: "cfl".into(),
            kinetic_j: 1.0,
            internal_j: 2.0,
            elastic_j: 0.0,
            total_j: 3.0,
            momentum: vec![0.5, -0.5],
            particles: 10,
            max_pressure_pa: 1e9,
        };
        w.push(row.clone()).unwrap();
        w.push(row.clone()).unwrap();
        let text = std::fs::read_to_string(w.path()).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 3);
        assert!(lines[0].starts_with("time_s,dt_s,dt_limiter,kinetic_j"));
        assert!(lines[0].contains("momentum_y,particles") && !lines[0].contains("momentum_z"));
        for l in &lines[1..] {
            assert_eq!(l.split(',').count(), lines[0].split(',').count(), "{l}");
        }
        let bad = SeriesRow {
            momentum: vec![1.0],
            ..row
        };
        assert!(w.push(bad).is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
