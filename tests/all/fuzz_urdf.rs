//! Seeded fuzzing of the URDF loader: the shipped satellites, mutated (attribute values made
//! non-finite, huge, negative, too short or too long, elements removed or repeated, bytes
//! changed), are loaded into a rigid world in-process. No mutant may panic; a refused one must
//! name its file and a link, joint, attribute or line (a parse error that no locator places is
//! counted apart); an accepted one is stepped. The default
//! run is a few hundred mutants; `urdf_mutants_full` (ignored) runs thousands.
use crate::fuzz::{damage_text, Rng};
use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

/// The URDFs mutated: the shipped satellites and the good fixtures.
fn seed_urdfs() -> Vec<(PathBuf, String)> {
    [
        "satellites/generic_satellite.urdf",
        "satellites/microsat.urdf",
    ]
    .iter()
    .map(|p| (PathBuf::from(p), std::fs::read_to_string(p).unwrap()))
    .collect()
}

/// Byte ranges of the attribute values of a URDF text (between the quotes of `name="…"`).
fn attribute_values(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i + 1 < b.len() {
        if b[i] == b'=' && b[i + 1] == b'"' {
            if let Some(len) = text[i + 2..].find('"') {
                out.push((i + 2, i + 2 + len));
                i += 2 + len;
            }
        }
        i += 1;
    }
    out
}

/// A hostile value for a URDF attribute that held `old`.
fn hostile_attribute(rng: &mut Rng, old: &str) -> String {
    let numbers: Vec<f64> = old
        .split_whitespace()
        .filter_map(|t| t.parse().ok())
        .collect();
    match rng.below(6) {
        0 => rng
            .pick(&[
                "nan",
                "inf",
                "-inf",
                "-1",
                "0",
                "1e300",
                "-1e300",
                "1e-300",
                "",
                "abc",
                "1 2",
                "1 2 3 4",
                "NaN NaN NaN",
                "0 0 0",
                "1e308 1e308 1e308",
                "ghost",
                "bus",
            ])
            .to_string(),
        1 | 2 if !numbers.is_empty() => {
            // One number of the list scaled by 10^(3k), negated or made non-finite.
            let k = rng.below(numbers.len());
            let mut v = numbers.clone();
            v[k] = match rng.below(4) {
                0 => -v[k],
                1 => v[k] * 10f64.powi(3 * (rng.below(13) as i32 - 6)),
                2 => f64::NAN,
                _ => 1e300,
            };
            v.iter()
                .map(|x| x.to_string())
                .collect::<Vec<_>>()
                .join(" ")
        }
        3 if !numbers.is_empty() => {
            // One number fewer or more.
            let mut v: Vec<String> = numbers.iter().map(|x| x.to_string()).collect();
            if rng.below(2) == 0 {
                v.pop();
            } else {
                v.push("1".into());
            }
            v.join(" ")
        }
        _ => format!("{old}{}", rng.pick(&["x", "0", "e9", "-", " 1", "\u{0}"])),
    }
}

/// One mutation of a URDF text: an attribute value changed, an element removed or repeated,
/// or bytes damaged.
fn mutate_urdf(rng: &mut Rng, text: &str) -> (String, String) {
    match rng.below(10) {
        0..=5 => {
            let spans = attribute_values(text);
            let (a, b) = *rng.pick(&spans);
            let new = hostile_attribute(rng, &text[a..b]);
            let what = format!("value {:?} at byte {a} -> {new:?}", &text[a..b]);
            (format!("{}{new}{}", &text[..a], &text[b..]), what)
        }
        6 | 7 => {
            // Remove (or repeat) one element `<tag …/>` or `<tag …>…</tag>` on one line.
            let starts: Vec<usize> = text.match_indices('<').map(|(i, _)| i).collect();
            let s = *rng.pick(&starts);
            let end = text[s..].find('>').map_or(text.len(), |e| s + e + 1);
            let repeat = rng.below(2) == 0;
            let piece = &text[s..end];
            let what = format!("{} {piece:?}", if repeat { "repeat" } else { "remove" });
            let middle = if repeat {
                format!("{piece}{piece}")
            } else {
                String::new()
            };
            (format!("{}{middle}{}", &text[..s], &text[end..]), what)
        }
        _ => (damage_text(rng, text), "text damaged".into()),
    }
}

/// What became of one URDF mutant: the error variant that refused it, or `Accepted`.
fn urdf_class(e: &breakup::rigid::SatelliteError) -> &'static str {
    use breakup::rigid::SatelliteError as E;
    match e {
        E::Read { .. } => "Read",
        E::Parse { .. } => "Parse",
        E::Options { .. } => "Options",
        E::UnknownLink { .. } => "UnknownLink",
        E::Tree { .. } => "Tree",
        E::Mesh { .. } => "Mesh",
        E::Geometry { .. } => "Geometry",
        E::Inertia { .. } => "Inertia",
        E::Value { .. } => "Value",
        E::NoMaterial { .. } => "NoMaterial",
        E::Joint { .. } => "Joint",
        E::World { .. } => "World",
    }
}

/// Loads one URDF mutant into a rigid world and, when accepted, steps it; the class, or why it
/// failed the test.
fn evaluate_urdf(path: &Path) -> Result<&'static str, String> {
    use breakup::rigid::{satellite::load, Placement, RigidOptions, RigidWorld, SatelliteOptions};
    let mut world = RigidWorld::new(RigidOptions::default());
    let options = SatelliteOptions::default();
    match load(path, &options, &Placement::default(), 1, &mut world) {
        Ok(_) => {
            for _ in 0..3 {
                world.step(1e-4);
            }
            Ok("Accepted")
        }
        Err(e) => {
            let msg = e.to_string();
            let file = path.file_name().unwrap().to_string_lossy();
            // "Line: " is xml-rs's own place ("Parse error; Line: 87, Column: 5").
            let located = ["link `", "joint `", "attribute `", "line ", "Line: "]
                .iter()
                .any(|w| msg.contains(w));
            let parse = matches!(e, breakup::rigid::SatelliteError::Parse { .. });
            match (msg.contains(file.as_ref()), located, parse) {
                (true, true, _) => Ok(urdf_class(&e)),
                (false, _, _) => Err(format!("error names no file: {msg}")),
                // A parse error that neither the parser's message nor the locators
                // (`rigid::xml_check`, `rigid::urdf_structure`) place: counted apart.
                (true, false, true) => {
                    println!("unlocated: {}", msg.chars().take(240).collect::<String>());
                    Ok("ParseUnlocated")
                }
                (true, false, false) => Err(format!(
                    "error names no link, joint, attribute or line: {msg}"
                )),
            }
        }
    }
}

/// Runs `n` seeded URDF mutants; returns the count of each class, panicking on any failure.
fn run_urdf_mutants(n: usize, seed: u64) -> BTreeMap<&'static str, usize> {
    let seeds = seed_urdfs();
    let dir = std::env::temp_dir().join(format!("breakup-urdf-fuzz-{seed}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut rng = Rng::new(seed);
    let mut counts = BTreeMap::new();
    let mut failures = Vec::new();
    for case in 0..n {
        let (src, text) = rng.pick(&seeds).clone();
        let (mutant, what) = mutate_urdf(&mut rng, &text);
        let path = dir.join(src.file_name().unwrap());
        std::fs::write(&path, mutant).unwrap();
        match catch_unwind(AssertUnwindSafe(|| evaluate_urdf(&path))) {
            Ok(Ok(class)) => *counts.entry(class).or_insert(0) += 1,
            Ok(Err(e)) => failures.push(format!("case {case} {} ({what}): {e}", src.display())),
            Err(_) => failures.push(format!("case {case} {} ({what}): PANIC", src.display())),
        }
    }
    std::fs::remove_dir_all(&dir).ok();
    println!("URDF mutants: {n}, seed {seed}: {counts:?}");
    assert!(
        failures.is_empty(),
        "{} of {n} URDF mutants failed:\n{}",
        failures.len(),
        failures.join("\n")
    );
    counts
}

#[test]
fn urdf_mutants_are_refused_naming_link_joint_or_attribute() {
    let counts = run_urdf_mutants(300, 23);
    for class in ["Accepted", "Value", "Parse"] {
        assert!(counts.contains_key(class), "no {class} in {counts:?}");
    }
}

#[test]
#[ignore = "thousands of URDF mutants: run with --ignored --nocapture for the counts"]
fn urdf_mutants_full() {
    run_urdf_mutants(2000, 2323);
}
