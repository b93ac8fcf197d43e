//! `breakup plot DIR [--field F] [--times T…]`: PNG frames of a finished run from its
//! `snapshots.h5`, into `DIR/frames/` (every frame without `--times`, else the nearest frame to
//! each time).
use crate::io::plot::{plot_run, ColourBy};
use crate::units;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `breakup plot`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The run directory (holding snapshots.h5).
    dir: PathBuf,
    /// Colour by `material` (default), `speed` or a scalar dataset (`density`, `pressure`, …);
    /// in 1D, the field plotted against x.
    #[arg(long, default_value = "material")]
    field: String,
    /// Times of the frames, with units ("2 us") or in seconds; default every frame.
    #[arg(long, num_args = 1..)]
    times: Vec<String>,
    /// Material names for the legend, in index order (default `material 0`, …).
    #[arg(long, num_args = 1..)]
    materials: Vec<String>,
}

pub fn main(a: Args) -> ExitCode {
    let mut times = Vec::with_capacity(a.times.len());
    for t in &a.times {
        match units::parse_quantity(t, units::Dim::TIME) {
            Ok(v) => times.push(v),
            Err(e) => {
                eprintln!("error: --times {t:?}: {e}");
                return ExitCode::from(2);
            }
        }
    }
    let times = (!times.is_empty()).then_some(times.as_slice());
    match plot_run(&a.dir, &ColourBy::parse(&a.field), times, &a.materials) {
        Ok(files) => {
            for f in &files {
                println!("{}", f.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            super::print_error(&e);
            ExitCode::FAILURE
        }
    }
}
