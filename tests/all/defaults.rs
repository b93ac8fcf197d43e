//! Each default stated once, and stated truly: every key of `decks/reference.toml` whose
//! comment says "default X" with X its own value (`cfl = 0.3 … default 0.3`) gives the run the
//! code gives without the key. The reference deck is run a few steps with and without each such
//! key, and the particles' states must agree bit for bit; a changed value must not (so the
//! comparison can tell).
use breakup::driver::{run_scene, RunOptions};
use std::path::Path;

const REFERENCE: &str = "decks/reference.toml";

/// `(key path, value)` of every active line whose comment states its own value as the default.
fn stated_defaults(text: &str) -> Vec<(String, String)> {
    let mut table = String::new();
    // Entries of each array of tables (`[[bodies]]`, `[[walls]]`) met so far.
    let mut entries = std::collections::BTreeMap::<String, usize>::new();
    let mut out = Vec::new();
    for line in text.lines() {
        let line = line.trim();
        if let Some(h) = line.strip_prefix("[[") {
            let name = h.split("]]").next().unwrap_or("").to_string();
            let k = entries.entry(name.clone()).or_insert(0);
            table = format!("{name}[{k}]");
            *k += 1;
            continue;
        }
        if let Some(h) = line.strip_prefix('[') {
            table = h.split(']').next().unwrap_or("").to_string();
            continue;
        }
        let Some((assign, comment)) = line.split_once('#') else {
            continue;
        };
        let Some((key, value)) = assign.split_once('=') else {
            continue;
        };
        let (key, value) = (key.trim(), value.trim());
        if value.starts_with('{') || value.starts_with('[') || line.starts_with('#') {
            continue;
        }
        let Some(stated) = comment
            .rsplit("default")
            .next()
            .filter(|_| comment.contains("default"))
        else {
            continue;
        };
        let stated = stated
            .trim_start_matches([':', ' '])
            .split([' ', ';', ',', '('])
            .next()
            .unwrap_or("");
        if !stated.is_empty() && value.trim_matches('"') == stated {
            out.push((format!("{table}.{key}"), value.to_string()));
        }
    }
    out
}

/// Removes the key at `path` (dotted, `bodies[k]` for entries of an array of tables) from a
/// deck value.
fn remove(v: &mut toml::Value, path: &str) -> bool {
    let parts: Vec<&str> = path.split('.').collect();
    let mut cur = v;
    for part in &parts[..parts.len() - 1] {
        cur = match part.split_once('[') {
            Some((name, idx)) => {
                let k: usize = idx.trim_end_matches(']').parse().unwrap();
                &mut cur[name][k]
            }
            None => &mut cur[*part],
        };
    }
    cur.as_table_mut()
        .and_then(|t| t.remove(parts[parts.len() - 1]))
        .is_some()
}

/// The particles' state after a few steps of the deck `v`, as bits.
fn state(v: toml::Value) -> Vec<u64> {
    let path = Path::new(REFERENCE);
    let d = breakup::deck::from_value(path, v).unwrap_or_else(|e| panic!("{e}"));
    let scene = breakup::deck::build_scene(path, d).unwrap_or_else(|e| panic!("{e}"));
    let opts = RunOptions {
        max_steps: Some(3),
        ..Default::default()
    };
    let (_, sim) = run_scene::<2>(&scene, &opts).unwrap_or_else(|e| panic!("{e}"));
    let p = &sim.particles;
    let mut bits = Vec::new();
    for i in 0..p.len() {
        bits.extend(p.x[i].iter().chain(p.v[i].iter()).map(|c| c.to_bits()));
        bits.push(p.rho[i].to_bits());
        bits.push(p.e[i].to_bits());
    }
    bits
}

#[test]
fn every_default_the_reference_deck_states_is_the_codes() {
    let text = std::fs::read_to_string(REFERENCE).unwrap();
    let base = breakup::deck::parse_value(Path::new(REFERENCE), &text).unwrap();
    assert_eq!(base["simulation"]["dimension"].as_integer(), Some(2));
    let keys = stated_defaults(&text);
    println!("{} keys state their own value as the default:", keys.len());
    for (k, v) in &keys {
        println!("  {k} = {v}");
    }
    // The SPH and time-step keys at least (the ones that move a run).
    for want in [
        "simulation.cfl",
        "sph.h_over_dx",
        "sph.density",
        "sph.viscosity.alpha",
    ] {
        assert!(keys.iter().any(|(k, _)| k == want), "{want} not found");
    }
    let reference = state(base.clone());
    let mut wrong = Vec::new();
    for (key, value) in &keys {
        let mut v = base.clone();
        assert!(remove(&mut v, key), "{key} not in the parsed deck");
        if state(v) != reference {
            wrong.push(format!(
                "{key}: the stated default {value} is not the code's"
            ));
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}");
    // The comparison tells a changed value apart.
    let mut v = base;
    breakup::deck::set_key(&mut v, "simulation.cfl", toml::Value::from(0.2)).unwrap();
    assert_ne!(state(v), reference, "a cfl of 0.2 must change the run");
}
