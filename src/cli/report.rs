//! `breakup report DIR [--time T] [--deck DECK]`: the debris report of a run's outputs.
use crate::analysis::report::{write_report, ReportOptions};
use crate::units::{parse_quantity, Dim};
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `breakup report`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The run directory (holds snapshots.h5 and summary.json).
    dir: PathBuf,
    /// Snapshot time, with units ("8 us"): the output closest to it (default the last).
    #[arg(long)]
    time: Option<String>,
    /// The run's deck (default: the `deck` of DIR/summary.json).
    #[arg(long)]
    deck: Option<PathBuf>,
    /// Friends-of-friends link factor b (link when r < b (s_i + s_j)/2).
    #[arg(long, default_value_t = crate::coupling::fragments::DEFAULT_LINK_FACTOR)]
    link_factor: f64,
    /// Smallest particle count of a resolved fragment.
    #[arg(long, default_value_t = crate::analysis::catalogue::DEFAULT_MIN_PARTICLES)]
    min_particles: usize,
    /// Skip the PNG plots.
    #[arg(long)]
    no_plots: bool,
}

pub fn main(a: Args) -> ExitCode {
    let time = match a.time.as_deref().map(|t| parse_quantity(t, Dim::TIME)) {
        Some(Err(e)) => {
            eprintln!("error: --time: {e}");
            return ExitCode::from(2);
        }
        Some(Ok(t)) => Some(t),
        None => None,
    };
    let mut opts = ReportOptions {
        time,
        deck: a.deck,
        min_particles: a.min_particles,
        plots: !a.no_plots,
        ..ReportOptions::default()
    };
    opts.fragments.link_factor = a.link_factor;
    match write_report(&a.dir, &opts) {
        Err(e) => {
            super::print_error(&e);
            ExitCode::FAILURE
        }
        Ok(r) => {
            print_totals(&a.dir, &r, opts.plots);
            ExitCode::SUCCESS
        }
    }
}

/// One paragraph of figures, shared with `breakup run`.
pub(crate) fn print_totals(
    dir: &std::path::Path,
    r: &crate::analysis::report::Report,
    plots: bool,
) {
    let t = &r.totals;
    println!(
        "{}: report at t = {:.4e} s: {} fragments ({} resolved, ≥ {} particles), largest {:.4e} kg ({:.1} % of {:.4e} kg), ejecta mean |Δv| {:.0} m/s; SBM N(>1 mm) = {:.1}; wrote report.json, debris.csv{}",
        dir.display(),
        r.event.time_s,
        t.fragments,
        t.resolved_fragments,
        r.settings.min_particles,
        t.largest_fragment_kg,
        100.0 * t.largest_fragment_fraction,
        t.fragment_mass_kg,
        t.ejecta_mean_dv_m_s,
        r.event.sbm.n_gt_1mm,
        if plots { ", plots/" } else { "" }
    );
}
