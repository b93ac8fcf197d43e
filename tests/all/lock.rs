//! Two processes on one output folder: the second refuses at once, naming the first (its pid
//! and deck), and leaves the first's outputs as they are; the first then finishes its work
//! (here: SIGTERM, a final checkpoint) and its files verify and restart.
use crate::restart::{scratch, solid_deck, wait_for};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[test]
fn a_second_process_on_a_running_folder_refuses_at_once_naming_the_first() {
    let exe = env!("CARGO_BIN_EXE_breakup");
    let dir = scratch("lock-two-processes");
    // Far from its end within the test: the first run holds the folder throughout.
    let deck = solid_deck(&dir, "40 us", "0.05 us");
    let out = dir.join("run");
    let run_args = |extra: &[&str]| {
        let mut a = vec![
            "run".to_string(),
            deck.to_string_lossy().into_owned(),
            "--out".into(),
            out.to_string_lossy().into_owned(),
            "--quiet".into(),
            "--threads".into(),
            "1".into(),
        ];
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    };
    let mut first = Command::new(exe)
        .args(run_args(&["--no-report"]))
        .spawn()
        .unwrap();
    // The t = 0 checkpoint is written once the set-up is done: the first run is stepping.
    assert!(
        wait_for(&out.join("checkpoint.h5"), Duration::from_secs(120)),
        "the first run wrote no checkpoint"
    );
    let holder = std::fs::read_to_string(out.join(breakup::io::lock::LOCK_FILE)).unwrap();
    assert!(holder.contains(&format!("pid {}", first.id())), "{holder}");

    // The second run (with its report on: it must not write the first's page either).
    let t = Instant::now();
    let second = Command::new(exe)
        .args(run_args(&[]))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .output()
        .unwrap();
    let took = t.elapsed();
    let stderr = String::from_utf8_lossy(&second.stderr);
    println!("second run: {:?} after {took:?}: {stderr}", second.status);
    assert_eq!(second.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains(&format!("pid {}", first.id())), "{stderr}");
    assert!(
        stderr.contains("solid.toml"),
        "names the first run's deck: {stderr}"
    );
    assert!(
        stderr.contains(out.to_str().unwrap()),
        "names the folder: {stderr}"
    );
    // "At once": before any set-up (the deck alone takes seconds to set up and minutes to run).
    assert!(took < Duration::from_secs(20), "{took:?}");
    assert!(
        !out.join("report.html").exists(),
        "the refused run wrote a page into the first run's folder"
    );
    assert!(
        first.try_wait().unwrap().is_none(),
        "the first run kept running"
    );

    // The first run stops on SIGTERM: a final checkpoint, an interrupted summary, exit 130.
    Command::new("kill")
        .args(["-TERM", &first.id().to_string()])
        .status()
        .unwrap();
    let status = first.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    assert!(
        !out.join(breakup::io::lock::LOCK_FILE).exists(),
        "lock released"
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["interrupted"], true);
    // Its files verify (checksums, ranges) and the run goes on from them.
    let ck = breakup::io::checkpoint::read_checkpoint::<2>(&out.join("checkpoint.h5")).unwrap();
    let snaps = breakup::io::snapshot::read_snapshots(&out.join("snapshots.h5")).unwrap();
    assert!(!snaps.frames.is_empty());
    let r = breakup::driver::run_deck(
        &deck,
        &breakup::driver::RunOptions {
            out_dir: Some(out.clone()),
            write_outputs: true,
            restart: Some(out.join("checkpoint.h5")),
            max_steps: Some(ck.state.step + 5),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(r.steps, ck.state.step + 5);
    std::fs::remove_dir_all(&dir).ok();
}
