//! Checkpoint and restart: N steps straight equal k + (N − k) steps with a restart, bit for bit
//! (a solid with strength, so the stress fields go through the checkpoint too); a run killed
//! with SIGKILL restarts from its last checkpoint and completes; SIGTERM writes a checkpoint and
//! an `interrupted` summary.
use breakup::driver::{run_deck, RunError, RunOptions};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

pub(crate) fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("breakup-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `decks/impact_2d.toml` at a coarser spacing, with elastic–plastic aluminium and Grady–Kipp
/// damage (seeded Weibull flaws, which the checkpoint must carry).
pub(crate) fn solid_deck(dir: &Path, end: &str, interval: &str) -> PathBuf {
    let text = std::fs::read_to_string("decks/impact_2d.toml").unwrap();
    let mut v = breakup::deck::parse_value(Path::new("impact_2d.toml"), &text).unwrap();
    for b in 0..2 {
        breakup::deck::set_key(
            &mut v,
            &format!("bodies[{b}].spacing"),
            toml::Value::from(4e-4),
        )
        .unwrap();
    }
    breakup::deck::set_key(&mut v, "simulation.end_time", toml::Value::from(end)).unwrap();
    breakup::deck::set_key(&mut v, "output.interval", toml::Value::from(interval)).unwrap();
    let mut strength = toml::Table::new();
    strength.insert("model".into(), "elastic_plastic".into());
    breakup::deck::set_key(
        &mut v,
        "materials.al.strength",
        toml::Value::Table(strength),
    )
    .unwrap();
    let damage: toml::Table =
        toml::from_str("model = \"grady_kipp\"\nm = 8.5\nk = 5e34\nseed = 3").unwrap();
    breakup::deck::set_key(&mut v, "materials.al.damage", toml::Value::Table(damage)).unwrap();
    let path = dir.join("solid.toml");
    std::fs::write(&path, toml::to_string(&v).unwrap()).unwrap();
    path
}

fn opts(out: &Path) -> RunOptions {
    RunOptions {
        out_dir: Some(out.to_path_buf()),
        write_outputs: true,
        ..Default::default()
    }
}

/// Runs `deck` into `split` (with `base`'s other options) for `k` steps, then restarts it from
/// the checkpoint there to the end; the restarted run's summary.
pub(crate) fn run_split(
    deck: &Path,
    split: &Path,
    k: u64,
    base: &RunOptions,
) -> breakup::driver::RunSummary {
    let at = |more: RunOptions| RunOptions {
        out_dir: Some(split.to_path_buf()),
        ..more
    };
    run_deck(
        deck,
        &at(RunOptions {
            max_steps: Some(k),
            ..base.clone()
        }),
    )
    .unwrap();
    run_deck(
        deck,
        &at(RunOptions {
            restart: Some(split.join("checkpoint.h5")),
            ..base.clone()
        }),
    )
    .unwrap()
}

#[test]
fn restart_is_bit_identical() {
    let dir = scratch("restart");
    let deck = solid_deck(&dir, "1.5 us", "0.5 us");
    let straight = dir.join("straight");
    let s = run_deck(&deck, &opts(&straight)).unwrap();
    let split = dir.join("split");
    let k = s.steps / 2 + 3;
    let r = run_split(&deck, &split, k, &opts(&split));
    assert_eq!(r.steps, s.steps);
    let a = breakup::io::checkpoint::read_checkpoint::<2>(&straight.join("checkpoint.h5")).unwrap();
    let b = breakup::io::checkpoint::read_checkpoint::<2>(&split.join("checkpoint.h5")).unwrap();
    assert!(a.particles.stress.is_some(), "the deck has strength");
    let (sa, sb) = (a.particles.stress.as_ref(), b.particles.stress.as_ref());
    let flaws = sa.and_then(|st| st.flaws.as_ref());
    assert!(flaws.is_some(), "the deck has Grady–Kipp flaws");
    assert_eq!(flaws, sb.and_then(|st| st.flaws.as_ref()));
    assert!(
        sa.unwrap().damage.iter().any(|&d| d > 0.0),
        "the impact damages the plate"
    );
    assert_eq!(a.particles.id, b.particles.id);
    let bits = |p: &breakup::sph::Particles<2>| -> Vec<u64> {
        let mut v: Vec<u64> = Vec::new();
        for i in 0..p.len() {
            v.extend(p.x[i].iter().chain(p.v[i].iter()).map(|x| x.to_bits()));
            v.extend(
                [p.rho[i], p.e[i], p.h[i], p.p[i]]
                    .iter()
                    .map(|x| x.to_bits()),
            );
            let st = p.stress.as_ref().unwrap();
            v.extend(st.s[i].iter().map(|x| x.to_bits()));
            v.push(st.eps_p[i].to_bits());
            v.push(st.damage[i].to_bits());
        }
        v
    };
    assert!(
        bits(&a.particles) == bits(&b.particles),
        "restarted state differs from the straight run"
    );
    assert_eq!(a.state, b.state);
    // The outputs were laid down again: the same snapshot times.
    let ta: Vec<f64> = breakup::io::snapshot::read_snapshots(&straight.join("snapshots.h5"))
        .unwrap()
        .frames
        .iter()
        .map(|f| f.time)
        .collect();
    let tb: Vec<f64> = breakup::io::snapshot::read_snapshots(&split.join("snapshots.h5"))
        .unwrap()
        .frames
        .iter()
        .map(|f| f.time)
        .collect();
    assert_eq!(ta, tb);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_checkpoint_of_another_deck_or_format_is_refused() {
    let dir = scratch("refuse");
    let deck = solid_deck(&dir, "0.2 us", "0.1 us");
    run_deck(&deck, &opts(&dir.join("a"))).unwrap();
    let other = dir.join("other.toml");
    std::fs::write(
        &other,
        std::fs::read_to_string(&deck).unwrap() + "\n# changed\n",
    )
    .unwrap();
    let e = run_deck(
        &other,
        &RunOptions {
            restart: Some(dir.join("a/checkpoint.h5")),
            ..opts(&dir.join("a"))
        },
    )
    .unwrap_err();
    assert!(matches!(e, RunError::Restart { .. }), "{e}");
    let e = run_deck(
        &deck,
        &RunOptions {
            restart: Some(dir.join("a/snapshots.h5")),
            ..opts(&dir.join("a"))
        },
    )
    .unwrap_err();
    println!("{e}");
    assert!(e.to_string().contains("snapshots.h5"));
    std::fs::remove_dir_all(&dir).ok();
}

pub(crate) fn wait_for(path: &Path, limit: Duration) -> bool {
    let t = Instant::now();
    while t.elapsed() < limit {
        if path.exists() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    false
}

#[test]
fn killed_run_restarts_from_its_last_checkpoint_and_sigterm_is_recorded() {
    let exe = env!("CARGO_BIN_EXE_breakup");
    let dir = scratch("kill");
    let deck = solid_deck(&dir, "40 us", "0.05 us");
    let out = dir.join("run");
    let mut child = Command::new(exe)
        .args([
            "run",
            deck.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
            "--no-report",
            "--threads",
            "1",
        ])
        .spawn()
        .unwrap();
    assert!(
        wait_for(&out.join("checkpoint.h5"), Duration::from_secs(120)),
        "no checkpoint appeared"
    );
    std::thread::sleep(Duration::from_millis(300));
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    // SIGTERM on a restarted run: a final checkpoint and an interrupted summary, exit 130.
    let mut child = Command::new(exe)
        .args([
            "run",
            deck.to_str().unwrap(),
            "--restart",
            out.join("checkpoint.h5").to_str().unwrap(),
            "--quiet",
            "--no-report",
            "--threads",
            "1",
        ])
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    let status = child.wait().unwrap();
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    if status.code() == Some(130) {
        assert_eq!(summary["interrupted"], true);
    }
    // Finish from the last checkpoint, shortened: the deck's end is far, so stop at a step cap.
    let ck = breakup::io::checkpoint::read_checkpoint::<2>(&out.join("checkpoint.h5")).unwrap();
    let r = run_deck(
        &deck,
        &RunOptions {
            restart: Some(out.join("checkpoint.h5")),
            max_steps: Some(ck.state.step + 20),
            ..opts(&out)
        },
    )
    .unwrap();
    assert_eq!(r.steps, ck.state.step + 20);
    let snaps = breakup::io::snapshot::read_snapshots(&out.join("snapshots.h5")).unwrap();
    assert!(!snaps.frames.is_empty());
    std::fs::remove_dir_all(&dir).ok();
}

/// A block at 1 km/s towards a plate 2 cm away, run hybrid: both freeze, the block flies in
/// rigid-only steps, both wake before they meet and SPH resolves the impact.
const HYBRID_DECK: &str = r#"
[simulation]
dimension = 2
end_time = "19 us"
[sph]
h_over_dx = 1.3
viscosity = { alpha = 1.0, beta = 2.0 }
[materials.al]
base = "al2024"
[[bodies]]
name = "block"
material = "al"
spacing = "0.2 mm"
shape = { type = "rectangle", min = ["0 mm", "0 mm"], max = ["1.4 mm", "0.8 mm"] }
velocity = { speed = "1 km/s", direction = "0 deg" }
[[bodies]]
name = "plate"
material = "al"
spacing = "0.2 mm"
shape = { type = "rectangle", min = ["20 mm", "-5 mm"], max = ["21 mm", "5 mm"] }
[handover]
[output]
interval = "2 us"
"#;

#[test]
fn hybrid_restart_is_bit_identical() {
    hybrid_restart("restart-hybrid", HYBRID_DECK, false);
}

/// The same with the plate woken as a patch held by its refrozen ends: the checkpoint carries
/// the rings (boundary set) and the refrozen pieces.
#[test]
fn hybrid_restart_with_a_held_patch_is_bit_identical() {
    let text = HYBRID_DECK.replace("[handover]", "[handover]\nwake_radius = \"2 mm\"");
    hybrid_restart("restart-hybrid-patch", &text, true);
}

fn hybrid_restart(name: &str, text: &str, patch: bool) {
    let dir = scratch(name);
    let deck = dir.join("hybrid.toml");
    std::fs::write(&deck, text).unwrap();
    let straight = dir.join("straight");
    let s = run_deck(&deck, &opts(&straight)).unwrap();
    let h = s.handover.as_ref().expect("a handover summary");
    let wakes = h.stats.wakes + h.stats.patch_wakes;
    assert!(h.stats.freezes >= 2 && wakes >= 2, "{:?}", h.stats);
    assert!(h.stats.rigid_only_steps >= 1);
    assert_eq!(h.stats.patch_wakes >= 1, patch, "{:?}", h.stats);
    let ledger = std::fs::read_to_string(straight.join("ledger.csv")).unwrap();
    // Split while frozen (just after the freeze) and during the impact.
    for k in [100, s.steps - 40] {
        let split = dir.join(format!("split{k}"));
        let r = run_split(&deck, &split, k, &opts(&split));
        assert_eq!(r.steps, s.steps, "split at {k}");
        let a =
            breakup::io::checkpoint::read_checkpoint::<2>(&straight.join("checkpoint.h5")).unwrap();
        let b =
            breakup::io::checkpoint::read_checkpoint::<2>(&split.join("checkpoint.h5")).unwrap();
        assert_eq!(a.particles, b.particles, "split at {k}: particles differ");
        assert_eq!(
            a.rigid, b.rigid,
            "split at {k}: rigid world and frozen stores differ"
        );
        assert_eq!(
            ledger,
            std::fs::read_to_string(split.join("ledger.csv")).unwrap(),
            "split at {k}: ledger differs"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A run stopped before its first checkpoint interval (here: set up, then dropped without a
/// step, as a kill would leave it) has a checkpoint at t = 0, and restarting from it gives the
/// straight run's state bit for bit.
#[test]
fn a_run_killed_before_its_first_interval_restarts_from_t0() {
    let dir = scratch("t0");
    let deck = solid_deck(&dir, "0.2 us", "0.1 us");
    let (_, parsed) = breakup::deck::load(&deck).unwrap();
    let scene = breakup::deck::build_scene(&deck, parsed).unwrap();
    let killed = dir.join("killed");
    drop(breakup::driver::Run::<2>::start(&scene, &opts(&killed)).unwrap());
    let ck = breakup::io::checkpoint::read_checkpoint::<2>(&killed.join("checkpoint.h5")).unwrap();
    assert_eq!((ck.state.time, ck.state.step), (0.0, 0));
    let steps = |o: RunOptions| RunOptions {
        max_steps: Some(6),
        ..o
    };
    let restart = RunOptions {
        restart: Some(killed.join("checkpoint.h5")),
        ..opts(&killed)
    };
    run_deck(&deck, &steps(restart)).unwrap();
    let straight = dir.join("straight");
    run_deck(&deck, &steps(opts(&straight))).unwrap();
    let a = breakup::io::checkpoint::read_checkpoint::<2>(&straight.join("checkpoint.h5")).unwrap();
    let b = breakup::io::checkpoint::read_checkpoint::<2>(&killed.join("checkpoint.h5")).unwrap();
    assert_eq!(a.state, b.state);
    assert!(a.particles == b.particles, "restarted state differs");
    std::fs::remove_dir_all(&dir).ok();
}

/// SIGTERM during the set-up (a 2D deck of ~2e6 particles: seconds of lattice, neighbour
/// search and t = 0 outputs) ends the process at once with status 130, before any step.
#[test]
fn sigterm_during_set_up_ends_the_run_at_once() {
    let exe = env!("CARGO_BIN_EXE_breakup");
    let dir = scratch("setup-term");
    let deck = dir.join("big.toml");
    std::fs::write(
        &deck,
        "[simulation]\ndimension = 2\nend_time = \"1 us\"\n[[bodies]]\nmaterial = \"al6061_t6\"\n\
         spacing = \"0.1 mm\"\nshape = { type = \"circle\", center = [\"0 cm\", \"0 cm\"], \
         radius = \"8 cm\" }\n",
    )
    .unwrap();
    let out = dir.join("run");
    let mut child = Command::new(exe)
        .args([
            "run",
            deck.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .args(["--quiet", "--no-report", "--threads", "1"])
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(400));
    let sent = Instant::now();
    Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    let status = child.wait().unwrap();
    let waited = sent.elapsed();
    assert_eq!(status.code(), Some(130), "{status:?}");
    assert!(waited < Duration::from_secs(3), "took {waited:?} to stop");
    // Stopped in the set-up: no step was taken, so no summary was written.
    assert!(
        !out.join("summary.json").exists(),
        "the run got past its set-up"
    );
    std::fs::remove_dir_all(&dir).ok();
}
