//! `snapshots.xdmf` indexes `snapshots.h5` exactly: every DataItem resolves to a dataset of the
//! stated shape and type, every dataset of every group is listed, times match; and meshio, the
//! reader Python users reach for, reads the series back to the same values.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use breakup::driver::{run_scene, RunOptions};
use breakup::io::snapshot::{read_snapshots, FieldData};
use quick_xml::events::Event;

/// A scratch directory removed on drop.
struct Scratch(PathBuf);
impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// `decks/impact_2d.toml` at 1 mm spacing to 2 µs, snapshots every 0.5 µs, PNG frames at 1 and
/// 2 µs coloured by density, written into a fresh directory.
fn run_small(tag: &str) -> Scratch {
    let dir = std::env::temp_dir().join(format!("breakup-xdmf-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let path = Path::new("decks/impact_2d.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let mut value = breakup::deck::parse_value(path, &text).unwrap();
    let set = |v: &mut toml::Value, k: &str, x: toml::Value| breakup::deck::set_key(v, k, x);
    for (key, x) in [
        ("bodies[0].spacing", toml::Value::from("1 mm")),
        ("bodies[1].spacing", toml::Value::from("1 mm")),
        ("simulation.end_time", toml::Value::from("2 us")),
        ("output.interval", toml::Value::from("0.5 us")),
        ("output.frames", toml::Value::from(vec!["1 us", "2 us"])),
        ("output.frame_field", toml::Value::from("density")),
    ] {
        set(&mut value, key, x).unwrap();
    }
    let deck = breakup::deck::from_value(path, value).unwrap();
    let scene = breakup::deck::build_scene(path, deck).unwrap();
    let opts = RunOptions {
        out_dir: Some(dir.clone()),
        write_outputs: true,
        progress: false,
        ..Default::default()
    };
    run_scene::<2>(&scene, &opts).unwrap();
    Scratch(dir)
}

/// An XML element with its attributes, text and children (enough of a DOM for the test).
#[derive(Debug, Default)]
struct Node {
    name: String,
    attrs: BTreeMap<String, String>,
    text: String,
    children: Vec<Node>,
}

impl Node {
    fn attr(&self, k: &str) -> &str {
        self.attrs
            .get(k)
            .map(String::as_str)
            .unwrap_or_else(|| panic!("<{}> has no {k}", self.name))
    }
    fn kids<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Node> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
    fn kid<'a>(&'a self, name: &'a str) -> &'a Node {
        self.kids(name)
            .next()
            .unwrap_or_else(|| panic!("<{}> has no <{name}>", self.name))
    }
}

fn parse(xml: &str) -> Node {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut stack = vec![Node::default()];
    let open = |e: &quick_xml::events::BytesStart<'_>| Node {
        name: String::from_utf8(e.name().as_ref().to_vec()).unwrap(),
        attrs: e
            .attributes()
            .map(|a| {
                let a = a.unwrap();
                let k = String::from_utf8(a.key.as_ref().to_vec()).unwrap();
                (k, String::from_utf8(a.value.to_vec()).unwrap())
            })
            .collect(),
        ..Node::default()
    };
    loop {
        match reader.read_event().unwrap() {
            Event::Start(e) => stack.push(open(&e)),
            Event::Empty(e) => {
                let node = open(&e);
                stack.last_mut().unwrap().children.push(node);
            }
            Event::End(_) => {
                let node = stack.pop().unwrap();
                stack.last_mut().unwrap().children.push(node);
            }
            Event::Text(t) => stack
                .last_mut()
                .unwrap()
                .text
                .push_str(&t.decode().unwrap()),
            Event::Eof => break,
            _ => {}
        }
    }
    assert_eq!(stack.len(), 1, "unbalanced XML");
    stack.pop().unwrap().children.pop().unwrap()
}

/// Dimensions of a DataItem.
fn dims(item: &Node) -> Vec<usize> {
    item.attr("Dimensions")
        .split_whitespace()
        .map(|d| d.parse().unwrap())
        .collect()
}

#[test]
fn xdmf_points_at_every_dataset_of_every_frame() {
    let dir = run_small("index");
    let xml = std::fs::read_to_string(dir.0.join("snapshots.xdmf")).unwrap();
    let h5 = read_snapshots(&dir.0.join("snapshots.h5")).unwrap();
    let root = parse(&xml);
    assert_eq!(root.name, "Xdmf");
    assert_eq!(root.attr("Version"), "3.0");
    let series = root.kid("Domain").kid("Grid");
    assert_eq!(series.attr("GridType"), "Collection");
    assert_eq!(series.attr("CollectionType"), "Temporal");
    let grids: Vec<&Node> = series.kids("Grid").collect();
    assert_eq!(grids.len(), h5.frames.len());
    assert_eq!(h5.frames.len(), 5, "0, 0.5, 1, 1.5 and 2 µs");
    for (k, (grid, frame)) in grids.iter().zip(&h5.frames).enumerate() {
        let group = format!("{k:06}");
        let t: f64 = grid.kid("Time").attr("Value").parse().unwrap();
        assert_eq!(t.to_bits(), frame.time.to_bits(), "time of {group}");
        let n = frame.field("id").unwrap().len();
        let topo = grid.kid("Topology");
        assert_eq!(topo.attr("TopologyType"), "Polyvertex");
        assert_eq!(topo.attr("NumberOfElements"), n.to_string());
        let geo = grid.kid("Geometry");
        assert_eq!(geo.attr("GeometryType"), "XY");
        let item = geo.kid("DataItem");
        assert_eq!(
            item.text.trim(),
            format!("snapshots.h5:/output/{group}/position")
        );
        assert_eq!(dims(item), vec![n, 2]);
        let mut listed = Vec::new();
        for att in grid.kids("Attribute") {
            let item = att.kid("DataItem");
            let (file, target) = item.text.trim().split_once(':').unwrap();
            assert_eq!(file, "snapshots.h5");
            let prefix = format!("/output/{group}/");
            let name = target
                .strip_prefix(&prefix)
                .unwrap_or_else(|| panic!("{target}"));
            let field = frame
                .field(name)
                .unwrap_or_else(|| panic!("{target} not in the file"));
            assert_eq!(dims(item), field.shape(), "{target}");
            assert_eq!(att.attr("Name"), name);
            assert_eq!(att.attr("Center"), "Node");
            let kind = if field.shape().len() == 1 {
                "Scalar"
            } else {
                "Vector"
            };
            assert_eq!(att.attr("AttributeType"), kind, "{target}");
            let (number, precision) = match field {
                FieldData::F64 { .. } => ("Float", "8"),
                FieldData::U64(_) => ("UInt", "8"),
                FieldData::U32(_) => ("UInt", "4"),
                FieldData::I64(_) => ("Int", "8"),
                FieldData::U8(_) => ("UChar", "1"),
                FieldData::Str(_) => panic!("{target}: strings are never indexed"),
            };
            assert_eq!(item.attr("NumberType"), number, "{target}");
            assert_eq!(item.attr("Precision"), precision, "{target}");
            assert_eq!(item.attr("Format"), "HDF");
            listed.push(name.to_string());
        }
        let mut stored: Vec<String> = frame.fields.iter().map(|(n, _)| n.clone()).collect();
        listed.sort();
        stored.sort();
        assert_eq!(listed, stored, "datasets of {group}");
    }
    // The other per-output files of the run.
    let csv = std::fs::read_to_string(dir.0.join("series.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + h5.frames.len(), "{csv}");
    for name in ["density_000002.png", "density_000004.png"] {
        let png = std::fs::read(dir.0.join("frames").join(name)).unwrap();
        assert_eq!(&png[1..4], b"PNG", "{name}");
    }
}

/// Prints the step count, the mesh and the last frame's time and density bits as JSON.
const MESHIO: &str = r#"
import json, sys
import meshio, numpy as np
with meshio.xdmf.TimeSeriesReader(sys.argv[1]) as r:
    points, cells = r.read_points_cells()
    t, point_data, _ = r.read_data(r.num_steps - 1)
    print(json.dumps({
        "steps": r.num_steps,
        "points": list(points.shape),
        "cells": [[c.type, len(c.data)] for c in cells],
        "time": t,
        "fields": sorted(point_data),
        "density_bits": np.asarray(point_data["density"], dtype=np.float64).view(np.uint64).tolist(),
    }))
"#;

/// Whether meshio (and the h5py it reads HDF5 with) imports.
fn meshio_available() -> bool {
    Command::new("python3")
        .args(["-c", "import meshio, h5py"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

#[test]
fn meshio_reads_the_series() {
    if !meshio_available() {
        if std::env::var("CI").as_deref() == Ok("true") {
            panic!("meshio and h5py are required in CI: .ci/run must install them (pip install h5py meshio)");
        }
        println!("meshio or h5py not installed: skipping the meshio read-back of snapshots.xdmf");
        return;
    }
    let dir = run_small("meshio");
    let xdmf = dir.0.join("snapshots.xdmf");
    let out = Command::new("python3")
        .arg("-c")
        .arg(MESHIO)
        .arg(&xdmf)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "meshio failed on {}: {stderr}",
        xdmf.display()
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let h5 = read_snapshots(&dir.0.join("snapshots.h5")).unwrap();
    let last = h5.frames.last().unwrap();
    let n = last.field("id").unwrap().len();
    assert_eq!(json["steps"], h5.frames.len());
    assert_eq!(json["points"], serde_json::json!([n, 2]));
    assert_eq!(json["cells"], serde_json::json!([["vertex", n]]));
    assert_eq!(
        json["time"].as_f64().unwrap().to_bits(),
        last.time.to_bits()
    );
    let Some(FieldData::F64 { data, .. }) = last.field("density") else {
        panic!("no density")
    };
    let bits: Vec<u64> = data.iter().map(|x| x.to_bits()).collect();
    assert_eq!(json["density_bits"], serde_json::json!(bits));
    let names: Vec<&str> = last.fields.iter().map(|(n, _)| n.as_str()).collect();
    for name in names {
        assert!(
            json["fields"].as_array().unwrap().iter().any(|f| f == name),
            "{name}"
        );
    }
}

/// A 1D run (the Sod tube): meshio reads its (x, 0, 0) points and its fields; before, it
/// refused the index (`Unknown geometry_type 'X_Y_Z'`).
#[test]
fn meshio_reads_a_1d_run() {
    if !meshio_available() {
        assert_ne!(
            std::env::var("CI").as_deref(),
            Ok("true"),
            "meshio and h5py are required in CI"
        );
        println!("meshio or h5py not installed: skipping the meshio read-back of a 1D run");
        return;
    }
    let dir = std::env::temp_dir().join(format!("breakup-xdmf-1d-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let path = Path::new("validation/sod/deck.toml");
    let (_, deck) = breakup::deck::load(path).unwrap();
    let scene = breakup::deck::build_scene(path, deck).unwrap();
    let opts = RunOptions {
        out_dir: Some(dir.clone()),
        write_outputs: true,
        ..Default::default()
    };
    run_scene::<1>(&scene, &opts).unwrap();
    let dir = Scratch(dir);
    let out = Command::new("python3")
        .arg("-c")
        .arg(MESHIO)
        .arg(dir.0.join("snapshots.xdmf"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "meshio failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let h5 = read_snapshots(&dir.0.join("snapshots.h5")).unwrap();
    let last = h5.frames.last().unwrap();
    let n = last.field("id").unwrap().len();
    assert_eq!(json["steps"], h5.frames.len());
    assert_eq!(json["points"], serde_json::json!([n, 3]));
    let Some(FieldData::F64 { data, .. }) = last.field("density") else {
        panic!("no density")
    };
    let bits: Vec<u64> = data.iter().map(|x| x.to_bits()).collect();
    assert_eq!(json["density_bits"], serde_json::json!(bits));
}
