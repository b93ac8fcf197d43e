//! `breakup plot DIR [--field F] [--times T…] [--window X0 X1 Y0 Y1]`: PNG frames of a finished
//! run from its `snapshots.h5`, into `DIR/frames/` (every frame without `--times`, else the
//! nearest frame to each time; the x–y region `--window` when given).
use crate::io::plot::{plot_run, ColourBy, Window};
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
    /// The x–y region shown, 2D and 3D: four lengths X0 X1 Y0 Y1 with units ("-12 cm" "28 cm"
    /// "-20 cm" "2 cm") or in metres; default every particle but the outermost 0.2 %.
    #[arg(long, num_args = 4, allow_hyphen_values = true, value_names = ["X0", "X1", "Y0", "Y1"])]
    window: Vec<String>,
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
    let mut w = [0.0; 4];
    for (k, s) in a.window.iter().enumerate() {
        match units::parse_quantity(s, units::Dim::LENGTH) {
            Ok(v) if v.is_finite() => w[k] = v,
            Ok(v) => {
                eprintln!("error: --window {s:?}: {v} is not a finite length");
                return ExitCode::from(2);
            }
            Err(e) => {
                eprintln!("error: --window {s:?}: {e}");
                return ExitCode::from(2);
            }
        }
    }
    let ordered = w[0] < w[1] && w[2] < w[3];
    if !a.window.is_empty() && !ordered {
        eprintln!("error: --window X0 X1 Y0 Y1: expected X0 < X1 and Y0 < Y1, found {w:?} m");
        return ExitCode::from(2);
    }
    let window = (!a.window.is_empty()).then_some(Window {
        x: [w[0], w[1]],
        y: [w[2], w[3]],
    });
    match plot_run(
        &a.dir,
        &ColourBy::parse(&a.field),
        times,
        window,
        &a.materials,
    ) {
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
