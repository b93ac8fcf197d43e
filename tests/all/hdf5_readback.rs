//! h5py reads `snapshots.h5` as written by `breakup::io::snapshot`: the layout is the contract
//! with the Python post-processing, so it is checked with the reader users will actually use.

use std::path::{Path, PathBuf};
use std::process::Command;

use breakup::io::atomic::write_atomic;
use breakup::io::snapshot::{encode_file, read_snapshots, FieldData, Frame, SnapshotWriter};

/// Prints, as JSON, everything the test compares; f64 values travel as their bit patterns.
const SCRIPT: &str = r#"
import json, sys
import h5py, numpy as np
out = {}
with h5py.File(sys.argv[1], "r") as f:
    a = f.attrs
    out["root"] = {k: (v.decode() if isinstance(v, bytes) else v.item() if hasattr(v, "item") else v)
                   for k, v in a.items()}
    out["root_types"] = {k: type(v).__name__ for k, v in a.items()}
    frames = []
    for name in sorted(f["output"].keys()):
        g = f["output"][name]
        fr = {"name": name, "time_bits": int(np.float64(g.attrs["time"]).view(np.uint64)),
              "step": int(g.attrs["step"]), "shapes": {}, "dtypes": {}}
        for ds in g.keys():
            fr["shapes"][ds] = list(g[ds].shape)
            fr["dtypes"][ds] = g[ds].dtype.str
        fr["position_bits"] = g["position"][...].view(np.uint64).ravel().tolist()
        fr["mass_bits"] = g["mass"][...].view(np.uint64).tolist()
        fr["id"] = [int(x) for x in g["id"][...]]
        fr["material"] = [int(x) for x in g["material"][...]]
        frames.append(fr)
    out["frames"] = frames
print(json.dumps(out))
"#;

/// A scratch directory removed on drop.
struct Scratch(PathBuf);
impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Whether h5py is importable; decides (with `CI`) whether the test runs, skips or fails.
fn h5py_available() -> bool {
    Command::new("python3")
        .args(["-c", "import h5py"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

fn frame(n: usize, k: u64) -> Frame {
    let d = 2;
    let f = |i: usize, s: f64| (i as f64 + 0.25) * s * (k + 1) as f64;
    let mut fields = vec![
        (
            "id".to_string(),
            FieldData::U64((0..n as u64).map(|i| u64::MAX - i).collect()),
        ),
        (
            "material".into(),
            FieldData::U32((0..n as u32).map(|i| i % 3).collect()),
        ),
        (
            "position".into(),
            FieldData::F64 {
                data: (0..n * d).map(|i| f(i, 1e-3)).collect(),
                shape: vec![n, d],
            },
        ),
        (
            "velocity".into(),
            FieldData::F64 {
                data: (0..n * d).map(|i| -f(i, 7.0)).collect(),
                shape: vec![n, d],
            },
        ),
        (
            "fragment".into(),
            FieldData::I64((0..n as i64).map(|i| i - 1).collect()),
        ),
    ];
    for (j, name) in [
        "mass",
        "density",
        "pressure",
        "internal_energy",
        "smoothing_length",
    ]
    .iter()
    .enumerate()
    {
        fields.push((
            name.to_string(),
            FieldData::scalar((0..n).map(|i| f(i, 0.1 / (j + 1) as f64)).collect()),
        ));
    }
    Frame {
        time: 1.0e-7 * k as f64 + 1.0 / 3.0,
        step: 100 * k,
        fields,
    }
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

fn f64_data<'a>(f: &'a Frame, name: &str) -> &'a [f64] {
    match f.field(name) {
        Some(FieldData::F64 { data, .. }) => data,
        _ => panic!("no f64 field {name}"),
    }
}

fn write_file(dir: &Path) -> (PathBuf, Vec<Frame>) {
    let path = dir.join("snapshots.h5");
    let frames: Vec<Frame> = (0..12).map(|k| frame(20, k)).collect();
    let mut writer = SnapshotWriter::new(&path, 2, "impact_2d.toml");
    for f in &frames {
        writer.push(f.clone()).unwrap();
    }
    (path, frames)
}

#[test]
fn h5py_reads_snapshots() {
    if !h5py_available() {
        if std::env::var("CI").as_deref() == Ok("true") {
            panic!("h5py is required in CI: install it with `pip install h5py`");
        }
        println!("h5py not installed: skipping h5py read-back");
        return;
    }
    let dir = Scratch(std::env::temp_dir().join(format!("breakup-h5py-{}", std::process::id())));
    let _ = std::fs::remove_dir_all(&dir.0);
    std::fs::create_dir_all(&dir.0).unwrap();
    // 12 frames: more than the 8 links a compact HDF5 group holds, so the in-place appends
    // also exercise the switch to dense link storage.
    let (path, frames) = write_file(&dir.0);

    let out = Command::new("python3")
        .arg("-c")
        .arg(SCRIPT)
        .arg(&path)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "h5py failed to read {}: {stderr}",
        path.display()
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();

    let root = &json["root"];
    assert_eq!(root["dimension"], 2);
    assert_eq!(root["units"], "SI");
    assert_eq!(root["deck"], "impact_2d.toml");
    // Variable-length strings, so h5py hands back `str` rather than `bytes`.
    assert_eq!(json["root_types"]["units"], "str");
    assert_eq!(json["root_types"]["deck"], "str");

    let got = json["frames"].as_array().unwrap();
    assert_eq!(got.len(), frames.len());
    for (k, (g, f)) in got.iter().zip(&frames).enumerate() {
        assert_eq!(g["name"], format!("{k:06}"));
        assert_eq!(g["time_bits"], f.time.to_bits());
        assert_eq!(g["step"], f.step);
        for (name, field) in &f.fields {
            let shape: Vec<u64> = field.shape().iter().map(|&n| n as u64).collect();
            assert_eq!(
                g["shapes"][name],
                serde_json::json!(shape),
                "{name} in frame {k}"
            );
        }
        assert_eq!(g["shapes"].as_object().unwrap().len(), f.fields.len());
        assert_eq!(g["dtypes"]["position"], "<f8");
        assert_eq!(g["dtypes"]["id"], "<u8");
        assert_eq!(g["dtypes"]["material"], "<u4");
        assert_eq!(g["dtypes"]["fragment"], "<i8");
        assert_eq!(
            g["position_bits"],
            serde_json::json!(bits(f64_data(f, "position")))
        );
        assert_eq!(g["mass_bits"], serde_json::json!(bits(f64_data(f, "mass"))));
        let Some(FieldData::U64(id)) = f.field("id") else {
            panic!()
        };
        assert_eq!(g["id"], serde_json::json!(id));
        let Some(FieldData::U32(material)) = f.field("material") else {
            panic!()
        };
        assert_eq!(g["material"], serde_json::json!(material));
    }
}

/// Push cost for 20,000 particles in 2D with the 11 standard fields: appending a copy in place
/// (what `SnapshotWriter::push` does) versus re-encoding every frame so far.
/// Run with `cargo test --release --test all -- --ignored --nocapture`.
#[test]
#[ignore]
fn snapshot_push_timing() {
    let dir = Scratch(std::env::temp_dir().join(format!("breakup-timing-{}", std::process::id())));
    let _ = std::fs::remove_dir_all(&dir.0);
    std::fs::create_dir_all(&dir.0).unwrap();
    let path = dir.0.join("snapshots.h5");
    // The 9 fields of the base layout plus the two the damage model adds.
    let n = 20_000;
    let mut base = frame(n, 0);
    base.fields.retain(|(name, _)| name != "fragment");
    base.fields
        .push(("damage".into(), FieldData::scalar(vec![0.5; n])));
    let stress = FieldData::F64 {
        data: vec![1.0e6; n * 4],
        shape: vec![n, 2, 2],
    };
    base.fields.push(("deviatoric_stress".into(), stress));
    assert_eq!(base.fields.len(), 11);
    let mut writer = SnapshotWriter::new(&path, 2, "deck.toml");
    let mut all = Vec::new();
    for k in 1..=50u64 {
        let f = Frame {
            step: k,
            ..base.clone()
        };
        all.push(f.clone());
        let t = std::time::Instant::now();
        writer.push(f).unwrap();
        let append = t.elapsed();
        if [1, 10, 50].contains(&k) {
            let t = std::time::Instant::now();
            let bytes = encode_file(&path, 2, "deck.toml", &all).unwrap();
            write_atomic(&dir.0.join("rewrite.h5"), &bytes).unwrap();
            let rewrite = t.elapsed();
            let t = std::time::Instant::now();
            std::fs::copy(&path, dir.0.join("copy.h5")).unwrap();
            let copy = t.elapsed();
            let size = std::fs::metadata(&path).unwrap().len();
            println!("k={k:2}: append {append:?} (of which copy {copy:?}), rewrite {rewrite:?}, {size} B");
        }
    }
    assert_eq!(read_snapshots(&path).unwrap().frames.len(), 50);
}
