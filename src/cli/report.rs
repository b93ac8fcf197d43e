//! `breakup report DIR [--time T] [--deck DECK]`: the debris report of a run's outputs;
//! `breakup report DIR --html`: the page `report.html` of the run from the files it left.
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
    /// Write only DIR/report.html, from the files in DIR (no debris analysis: run without
    /// --html first to rebuild report.json and plots/).
    #[arg(long)]
    html: bool,
}

pub fn main(a: Args) -> ExitCode {
    if a.html {
        return html(&a.dir);
    }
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

/// Writes `dir/report.html` and says so.
fn html(dir: &std::path::Path) -> ExitCode {
    if write_html(dir) {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// Writes `dir/report.html`, prints its path or the error; true when written. Shared with
/// `breakup run`.
pub(crate) fn write_html(dir: &std::path::Path) -> bool {
    match crate::io::html::write_run_report(dir) {
        Ok(path) => {
            println!("{}: wrote {}", dir.display(), path.display());
            true
        }
        Err(e) => {
            super::print_error(&e);
            false
        }
    }
}

/// The closing line of `breakup run`: the whole system's conservation first (the ledger over
/// every representation in a hybrid run), then size and speed, then the SPH-only figures named
/// as such when they are not the whole system.
pub(crate) fn closing_line(s: &crate::driver::RunSummary) -> String {
    let dir = s.out_dir.as_deref().unwrap_or("-");
    let sph = format!(
        "energy error {:.2e}, momentum error {:.2e} kg m/s",
        s.energy_rel_error, s.momentum_abs_error
    );
    let (whole, sph) = match (&s.handover, &s.rigid) {
        (Some(h), _) => (
            format!(
                "whole system (ledger over SPH, rigid and frozen matter): drift mass {:.1e}, momentum {:.1e}, angular momentum {:.1e}, energy {:.1e}",
                h.drift.mass, h.drift.momentum, h.drift.angular_momentum, h.drift.energy
            ),
            format!("; SPH particles alone: {sph}"),
        ),
        (None, Some(_)) => (
            format!("SPH particles only (the rigid bodies are not counted): {sph}"),
            String::new(),
        ),
        (None, None) => (format!("whole system: {sph}"), String::new()),
    };
    let mut line = format!(
        "{dir}: {whole}; {} particles at the end, {} steps to t = {:.4e} s in {:.2} s wall ({:.3e} SPH particle-steps/s){sph}",
        s.particles, s.steps, s.end_time_s, s.wall_s, s.particle_steps_per_s
    );
    if let Some(h) = &s.handover {
        let st = &h.stats;
        line.push_str(&format!(
            "\n  handover: {} freezes, {} wakes, {} SPH steps ({:.3e} particle-steps), {} rigid-only steps over {:.3e} s",
            st.freezes, st.wakes, st.sph_steps, st.sph_particle_steps as f64, st.rigid_only_steps, st.rigid_only_time
        ));
    }
    line
}
