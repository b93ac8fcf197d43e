//! A shipped deck runs end to end: `summary.json` has the promised keys and `snapshots.h5`
//! reads back with the promised layout.
use breakup::driver::{run_deck, RunOptions};
use breakup::io::snapshot::read_snapshots;
use std::path::Path;

#[test]
fn sod_deck_runs_and_writes_its_outputs() {
    let out = std::env::temp_dir().join(format!("breakup-run-{}", std::process::id()));
    let opts = RunOptions {
        out_dir: Some(out.clone()),
        write_outputs: true,
        progress: false,
        ..Default::default()
    };
    let s = run_deck(Path::new("validation/sod/deck.toml"), &opts).unwrap();
    assert!(
        s.energy_rel_error.abs() < 1e-4,
        "energy error {}",
        s.energy_rel_error
    );
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    for key in [
        "deck",
        "dimension",
        "particles",
        "steps",
        "end_time_s",
        "wall_s",
        "particle_steps_per_s",
        "energy_rel_error",
        "momentum_abs_error",
        "dt_limiter_counts",
    ] {
        assert!(json.get(key).is_some(), "summary.json lacks `{key}`");
    }
    let snap = read_snapshots(&out.join("snapshots.h5")).unwrap();
    assert_eq!(snap.dimension, 1);
    // t = 0, the deck's 0.1 and the end time 0.2.
    let times: Vec<f64> = snap.frames.iter().map(|f| f.time).collect();
    assert_eq!(times, vec![0.0, 0.1, 0.2]);
    let last = snap.frames.last().unwrap();
    for name in [
        "id",
        "material",
        "position",
        "velocity",
        "mass",
        "density",
        "pressure",
        "internal_energy",
        "smoothing_length",
    ] {
        let f = last
            .field(name)
            .unwrap_or_else(|| panic!("no dataset {name}"));
        assert_eq!(f.shape()[0], s.particles, "{name}");
    }
    std::fs::remove_dir_all(&out).ok();
}
