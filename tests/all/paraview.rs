//! ParaView itself (Debian's `python3-paraview`, 5.11) as the client of `snapshots.xdmf`: 1D,
//! 2D and 3D runs opened with the XDMF Reader and both Xdmf3 readers, their times, points and
//! arrays checked against `snapshots.h5`, and the 2D run's last frame rendered offscreen as
//! Point Gaussian coloured by density (tests/scripts/paraview_check.py). `#[ignore]`d: `.ci/run`
//! installs ParaView and runs it through tests/scripts/ci_clients.sh.

use std::path::Path;
use std::process::Command;

use breakup::io::snapshot::{read_snapshots, FieldData};

use super::browser::{run_reduced, scratch};

/// What ParaView must find in the run in `dir`: times, points per step, array names.
fn expected(dir: &Path, radius: f64) -> serde_json::Value {
    let h5 = read_snapshots(&dir.join("snapshots.h5")).unwrap();
    let times: Vec<f64> = h5.frames.iter().map(|f| f.time).collect();
    let points: Vec<usize> = h5
        .frames
        .iter()
        .map(|f| f.field("position").unwrap().shape()[0])
        .collect();
    let last = h5.frames.last().unwrap();
    let arrays: Vec<&str> = last
        .fields
        .iter()
        .filter(|(n, f)| !n.contains('/') && !matches!(f, FieldData::Str(_)))
        .map(|(n, _)| n.as_str())
        .collect();
    serde_json::json!({
        "xdmf": dir.join("snapshots.xdmf"), "times": times, "points": points,
        "arrays": arrays, "radius": radius,
    })
}

/// The command that runs pvbatch (under xvfb-run when there is no display), if installed.
fn pvbatch() -> Option<Vec<String>> {
    let has = |c: &str| {
        Command::new("sh")
            .args(["-c", &format!("command -v {c}")])
            .output()
            .is_ok_and(|o| o.status.success())
    };
    if !has("pvbatch") {
        assert_ne!(
            std::env::var("CI").as_deref(),
            Ok("true"),
            "ParaView is required in CI: .ci/run must install it (apt-get install -y python3-paraview xvfb)"
        );
        println!("pvbatch not installed: skipping the ParaView test");
        return None;
    }
    let mut cmd = Vec::new();
    if std::env::var_os("DISPLAY").is_none() && has("xvfb-run") {
        cmd.extend(["xvfb-run", "-a"].map(String::from));
    }
    cmd.push("pvbatch".into());
    Some(cmd)
}

#[test]
#[ignore = "needs ParaView; .ci/run runs it (tests/scripts/ci_clients.sh)"]
fn paraview_opens_1d_2d_and_3d_runs() {
    let Some(cmd) = pvbatch() else { return };
    let dir = scratch("paraview");
    let d2 = dir.0.join("impact_2d");
    let set2 = [
        ("bodies[0].spacing", toml::Value::from("0.5 mm")),
        ("bodies[1].spacing", toml::Value::from("0.5 mm")),
        ("simulation.end_time", toml::Value::from("4 us")),
        ("output.interval", toml::Value::from("1 us")),
    ];
    let d3 = dir.0.join("taylor_bar");
    let set3 = [
        ("bodies[0].spacing", toml::Value::from(1.6e-3)),
        ("simulation.end_time", toml::Value::from("4 us")),
    ];
    let d1 = dir.0.join("sod");
    for (deck, set, d) in [
        ("decks/impact_2d.toml", &set2[..], &d2),
        ("validation/taylor_bar/deck.toml", &set3[..], &d3),
        ("validation/sod/deck.toml", &[][..], &d1),
    ] {
        std::fs::create_dir_all(d).unwrap();
        run_reduced(deck, set, d, false);
    }
    let runs = serde_json::json!({"runs": [expected(&d2, 2.5e-4), expected(&d3, 8e-4), expected(&d1, 1e-3)], "render": 0});
    let json = dir.0.join("expected.json");
    std::fs::write(&json, serde_json::to_vec_pretty(&runs).unwrap()).unwrap();
    let png = match std::env::var_os("BREAKUP_SCREENSHOTS") {
        Some(d) => Path::new(&d).join("paraview_impact_2d.png"),
        None => dir.0.join("paraview_impact_2d.png"),
    };
    let out = Command::new(&cmd[0])
        .args(&cmd[1..])
        .arg("tests/scripts/paraview_check.py")
        .arg(&json)
        .arg(&png)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    println!("{stdout}");
    assert!(
        out.status.success(),
        "ParaView check failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains(", 0 failed"), "{stdout}");
    let img = image::open(&png).unwrap();
    assert_eq!((img.width(), img.height()), (1200, 800));
}
