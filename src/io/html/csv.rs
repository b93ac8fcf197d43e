//! The plain CSV files of a run (`series.csv`, `ledger.csv`, `sweep.csv`): a header line and
//! comma-separated fields without quoting, as [`crate::io::series`] and the ledger write them.

use std::path::Path;

/// A CSV file as a header and rows of text fields.
#[derive(Clone, Debug, Default)]
pub struct Csv {
    /// Column names.
    pub header: Vec<String>,
    /// Rows of fields (a row may be shorter than the header; missing fields read as absent).
    pub rows: Vec<Vec<String>>,
}

impl Csv {
    /// Parses `text`; None when it has no header line.
    pub fn parse(text: &str) -> Option<Csv> {
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header = lines
            .next()?
            .split(',')
            .map(|s| s.trim().to_string())
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(|s| s.trim().to_string()).collect())
            .collect();
        Some(Csv { header, rows })
    }

    /// Reads and parses `path`; None when it is absent, unreadable or empty.
    pub fn read(path: &Path) -> Option<Csv> {
        std::fs::read_to_string(path)
            .ok()
            .and_then(|t| Csv::parse(&t))
    }

    /// Index of column `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    /// The values of column `name` as numbers (NaN where a field is absent or not a number).
    pub fn numbers(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.column(name)?;
        Some(
            self.rows
                .iter()
                .map(|r| r.get(k).and_then(|f| f.parse().ok()).unwrap_or(f64::NAN))
                .collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_by_name_and_bad_fields_as_nan() {
        let c = Csv::parse("time_s,total_j\n0e0,1.5\n1e-6,x\n2e-6\n").unwrap();
        assert_eq!(c.column("total_j"), Some(1));
        let v = c.numbers("total_j").unwrap();
        assert_eq!(v[0], 1.5);
        assert!(v[1].is_nan() && v[2].is_nan());
        assert_eq!(c.numbers("time_s").unwrap()[1], 1e-6);
        assert!(c.numbers("nope").is_none());
        assert!(Csv::parse("").is_none());
    }
}
