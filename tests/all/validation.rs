//! The reduced verification run (two coarsest resolutions of every case), as CI runs it; the
//! full run is `breakup validate`.
use breakup::validate::{run, table, Level};

#[test]
fn reduced_verification_run_passes() {
    let rows = run(&[], Level::Quick).unwrap();
    print!("{}", table(&rows));
    let failed: Vec<_> = rows.iter().filter(|r| !r.pass).collect();
    assert!(failed.is_empty(), "failed rows: {failed:#?}");
    for case in [
        "sod",
        "noh",
        "sedov",
        "flyer_plate",
        "spall",
        "taylor_bar_2d",
        "handover_two_plates",
        "handover_figure4",
        "microsat_low_velocity",
        "microsat_hypervelocity",
    ] {
        assert!(rows.iter().any(|r| r.case == case), "{case} missing");
    }
    check_magi(&rows);
}

/// The reduced MAGI runs (every figure's deck, coarsened and shortened) among `rows`: each
/// reaches its end time with no NaN or time-step collapse, conserves momentum to round-off and
/// energy to 0.1 %.
fn check_magi(rows: &[breakup::validate::Row]) {
    for case in [
        "magi_figure3",
        "magi_figure3_h13",
        "magi_figure4",
        "magi_figure5",
        "magi_figure5_damage",
        "magi_figure6",
    ] {
        for metric in ["reached_end_time", "energy_rel_err", "momentum_rel_err"] {
            let r = rows
                .iter()
                .find(|r| r.case == case && r.metric == metric)
                .unwrap_or_else(|| panic!("{case} {metric} missing"));
            assert!(
                r.pass,
                "{case} {metric} = {} (tolerance {})",
                r.value, r.tolerance
            );
        }
    }
}
