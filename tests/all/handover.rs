//! The handover of debris between SPH and rigid bodies: a scripted freeze → flight → wake cycle
//! conserves mass, momentum and angular momentum to round-off (issue: "Conservation through a
//! scripted freeze → flight → wake cycle … to 1e-12 relative"), in 2D and in 3D, and a free run
//! freezes, flies in rigid-only steps and wakes before the secondary impact.

use breakup::coupling::ledger::LedgerRow;
use breakup::coupling::RigidSide;
use breakup::deck;
use breakup::sim::stepper::step_with;
use breakup::sim::{Simulation, Taken, Vote};
use std::path::Path;

fn scene(text: &str) -> deck::Scene {
    let path = Path::new("handover_test.toml");
    let v = deck::parse_value(path, text).unwrap();
    deck::build_scene(path, deck::from_value(path, v).unwrap()).unwrap()
}

const DECK_2D: &str = r#"
[simulation]
dimension = 2
end_time = "30 us"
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
dwell = 0
check_every = 1
"#;

const DECK_3D: &str = r#"
[simulation]
dimension = 3
end_time = "30 us"
[sph]
h_over_dx = 1.3
viscosity = { alpha = 1.0, beta = 2.0 }
[materials.al]
base = "al2024"
[[bodies]]
name = "block"
material = "al"
spacing = "0.25 mm"
shape = { type = "box", min = ["0 mm", "0 mm", "0 mm"], max = ["1.5 mm", "1 mm", "0.5 mm"] }
velocity = { vector = ["1 km/s", "0.2 km/s", "0 m/s"] }
[handover]
dwell = 0
check_every = 1
"#;

/// Particles of the deck with a rigid spin `w` (rad/s, about z in 2D) added about the block's
/// centre.
fn spun<const D: usize>(s: &deck::Scene, w: [f64; 3]) -> Simulation<D> {
    let mut p = s.particles::<D>().unwrap();
    let block: Vec<usize> = (0..p.len()).filter(|&i| p.body[i] == 0).collect();
    let m: f64 = block.iter().map(|&i| p.m[i]).sum();
    let mut c = [0.0; 3];
    for &i in &block {
        for (k, ck) in c.iter_mut().enumerate().take(D) {
            *ck += p.m[i] * p.x[i][k] / m;
        }
    }
    for &i in &block {
        let r: Vec<f64> = (0..3)
            .map(|k| if k < D { p.x[i][k] - c[k] } else { 0.0 })
            .collect();
        let u = [
            w[1] * r[2] - w[2] * r[1],
            w[2] * r[0] - w[0] * r[2],
            w[0] * r[1] - w[1] * r[0],
        ];
        for (k, uk) in u.iter().enumerate().take(D) {
            p.v[i][k] += uk;
        }
    }
    Simulation::new(p, s.materials.clone(), s.sph_options()).unwrap()
}

/// Mass, momentum and angular momentum to 1e-12 relative; energy to `tol_e`.
fn close(a: &LedgerRow, b: &LedgerRow, scale_p: f64, scale_l: f64, tol_e: f64, what: &str) {
    let rel_m = (a.mass_kg - b.mass_kg).abs() / a.mass_kg;
    let dp = (0..3)
        .map(|k| (a.momentum[k] - b.momentum[k]).powi(2))
        .sum::<f64>()
        .sqrt();
    let dl = (0..3)
        .map(|k| (a.angular_momentum[k] - b.angular_momentum[k]).powi(2))
        .sum::<f64>()
        .sqrt();
    // The kinetic energy woken particles carry beyond their body's (recorded, frozen.rs) is
    // the one energy a wake adds.
    let de =
        ((a.total_j - a.moved_at_wake_j) - (b.total_j - b.moved_at_wake_j)).abs() / a.total_j.abs();
    println!(
        "{what}: mass {rel_m:.1e}, momentum {:.1e}, angular momentum {:.1e}, energy {de:.1e}",
        dp / scale_p,
        dl / scale_l
    );
    assert!(rel_m < 1e-12, "{what}: mass {rel_m:e}");
    assert!(dp < 1e-12 * scale_p, "{what}: momentum {:e}", dp / scale_p);
    assert!(
        dl < 1e-12 * scale_l,
        "{what}: angular momentum {:e}",
        dl / scale_l
    );
    assert!(de < tol_e, "{what}: energy {de:e}");
}

fn scales(r: &LedgerRow) -> (f64, f64) {
    let n = |v: &[f64; 3]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    (n(&r.momentum), n(&r.angular_momentum).max(1e-30))
}

fn scripted_cycle<const D: usize>(text: &str, w: [f64; 3]) {
    let s = scene(text);
    let mut sim = spun::<D>(&s, w);
    let mut h = RigidSide::new(s.handover, None, &sim);
    let r0 = h.ledger_row(&sim);
    let (sp, sl) = scales(&r0);
    h.check_freeze(&mut sim).unwrap();
    assert_eq!(
        sim.active_particles(),
        0,
        "everything isolated and rigid freezes"
    );
    let r1 = h.ledger_row(&sim);
    close(&r0, &r1, sp, sl, 1e-12, "freeze");
    assert!(r1.rigid_rotational_j > 0.0);
    // Flight: rigid-only steps (nothing ahead in 3D; in 2D they stop short of the plate).
    for _ in 0..5 {
        match step_with(&mut sim, &mut h, 5e-6).unwrap() {
            Taken::Step(Vote::Rigid { .. }) => {}
            other => panic!("expected a rigid-only step, got {other:?}"),
        }
    }
    let r2 = h.ledger_row(&sim);
    // A tumbling body's energy moves at O((ω dt)²) per rigid step (the attitude update keeps
    // L exactly, not ½ L·I⁻¹L; `max_rotation` = 0.1 rad bounds ω dt), so 1e-3 in 3D.
    let tol_e = if D == 3 { 1e-3 } else { 1e-12 };
    close(&r0, &r2, sp, sl, tol_e, "flight");
    h.wake_all(&mut sim).unwrap();
    let r3 = h.ledger_row(&sim);
    close(&r0, &r3, sp, sl, tol_e, "wake");
    assert_eq!(h.frozen_particles(), 0);
    assert_eq!(sim.particles.len(), s.particles::<D>().unwrap().len());
}

#[test]
fn scripted_freeze_flight_wake_conserves_to_round_off_2d() {
    scripted_cycle::<2>(DECK_2D, [0.0, 0.0, 2.0e5]);
}

#[test]
fn scripted_freeze_flight_wake_conserves_to_round_off_3d() {
    // Spin about a non-principal axis: the body tumbles in flight.
    scripted_cycle::<3>(DECK_3D, [3.0e5, -2.0e5, 4.0e5]);
}

#[test]
fn debris_flies_rigid_and_wakes_before_the_plate() {
    let s = scene(DECK_2D);
    let mut sim = spun::<2>(&s, [0.0, 0.0, 0.0]);
    let mut h = RigidSide::new(s.handover, None, &sim);
    let (mut rigid, mut woke, mut sph_after_wake) = (0, 0, 0);
    while sim.time < 21.0e-6 {
        let row = h.ledger_row(&sim);
        match step_with(&mut sim, &mut h, 21.0e-6).unwrap() {
            Taken::Step(Vote::Rigid { .. }) => rigid += 1,
            Taken::Woke => {
                woke += 1;
                let after = h.ledger_row(&sim);
                let (sp, sl) = scales(&row);
                close(&row, &after, sp, sl, 1e-12, "wake on approach");
            }
            Taken::Step(Vote::Sph(_)) => {
                if woke > 0 {
                    sph_after_wake += 1;
                }
            }
        }
    }
    println!("rigid-only steps {rigid}, wakes {woke}, SPH steps after the wake {sph_after_wake}");
    assert!(woke >= 1, "the block and the plate wake before they meet");
    assert!(
        rigid <= 10,
        "the 2 cm flight takes a few rigid steps, took {rigid}"
    );
    assert!(sph_after_wake > 10, "the impact is resolved by SPH");
    // Block and plate are SPH again, and the block has reached the plate.
    assert_eq!(h.frozen_particles(), 0);
    let p = &sim.particles;
    let front = (0..p.len())
        .filter(|&i| p.body[i] == 0)
        .map(|i| p.x[i][0])
        .fold(f64::MIN, f64::max);
    assert!(front > 0.0195, "block front at {front} m");
}

#[test]
fn a_large_frozen_target_wakes_a_patch_held_by_its_rest() {
    // The same scene with a patch radius: the plate (10 mm tall) wakes 2 mm about the contact,
    // and its two ends freeze again as bodies held to the patch by rings of boundary particles.
    let text = DECK_2D.replace("check_every = 1", "check_every = 1\nwake_radius = \"2 mm\"");
    let s = scene(&text);
    let mut sim = spun::<2>(&s, [0.0, 0.0, 0.0]);
    let n0 = sim.particles.len();
    let mut h = RigidSide::new(s.handover, None, &sim);
    let mut patch_checked = false;
    let r_start = h.ledger_row(&sim);
    let (sp0, sl0) = scales(&r_start);
    while sim.time < 21.0e-6 {
        let row = h.ledger_row(&sim);
        if let Taken::Woke = step_with(&mut sim, &mut h, 21.0e-6).unwrap() {
            let after = h.ledger_row(&sim);
            let (sp, sl) = scales(&row);
            close(&row, &after, sp, sl, 1e-12, "patch wake");
            if h.state.stats.patch_wakes > 0 && !patch_checked {
                patch_checked = true;
                let (all, _) = h.all_particles(&sim);
                assert_eq!(all.len(), n0, "ring copies are not counted twice");
                let rings = sim.particles.fixed.iter().filter(|&&f| f).count();
                let pieces = h.state.frozen.len();
                println!(
                    "patch: {} active plate particles, {rings} ring particles, {pieces} frozen pieces",
                    (0..sim.particles.len())
                        .filter(|&i| sim.particles.body[i] == 1 && !sim.particles.fixed[i])
                        .count()
                );
                assert_eq!(pieces, 2, "the plate's two ends freeze again");
                assert!(rings > 0, "the patch is held by boundary particles");
                assert_eq!(h.ring_copies().len(), rings);
            }
        }
    }
    assert!(patch_checked, "the plate woke a patch");
    // Through the impact the rings pass the patch's forces to the frozen ends, the impulse
    // ½dt(F(t) + F(t+dt)) of the pair forces (boundary.rs): momentum to round-off, angular
    // momentum to the step's lever-arm change (measured 4e-13).
    let end = h.ledger_row(&sim);
    let rel_m = (end.mass_kg - r_start.mass_kg).abs() / r_start.mass_kg;
    let dp = (0..3)
        .map(|k| (end.momentum[k] - r_start.momentum[k]).powi(2))
        .sum::<f64>()
        .sqrt()
        / sp0;
    let dl = (0..3)
        .map(|k| (end.angular_momentum[k] - r_start.angular_momentum[k]).powi(2))
        .sum::<f64>()
        .sqrt()
        / sl0.max(sp0 * 1e-2);
    println!(
        "impact with a held patch: mass {rel_m:.1e}, momentum {dp:.1e}, angular momentum {dl:.1e}"
    );
    assert!(rel_m < 1e-12, "mass {rel_m:e}");
    assert!(dp < 1e-12, "momentum {dp:e}");
    assert!(dl < 1e-9, "angular momentum {dl:e}");
}

#[test]
fn a_held_patch_freezes_onto_its_holders_and_wakes_again_conserving() {
    // The held-patch scene with a 50 m/s floor and no dwell: the plate's patch, woken as the
    // block approaches, is still quiet and freezes welded to the plate's two frozen ends
    // (rule 5), wakes again whole when the block arrives, and the run ends all frozen in
    // rigid-only time; mass, momentum and angular momentum to round-off throughout.
    let text = DECK_2D
        .replace(
            "check_every = 1",
            "check_every = 1\nwake_radius = \"2 mm\"\nrigid_floor = \"50 m/s\"",
        )
        .replace("end_time = \"30 us\"", "end_time = \"80 us\"");
    let s = scene(&text);
    let mut sim = spun::<2>(&s, [0.0, 0.0, 0.0]);
    let n0 = sim.particles.len();
    let mut h = RigidSide::new(s.handover, None, &sim);
    let start = h.ledger_row(&sim);
    let (sp0, sl0) = scales(&start);
    let (mut rigid_after, mut attached_at) = (0, None);
    while sim.time < 80.0e-6 {
        let row = h.ledger_row(&sim);
        let before = h.state.stats.attached_freezes;
        let stepped = step_with(&mut sim, &mut h, 80.0e-6).unwrap();
        if h.state.stats.attached_freezes > before {
            let after = h.ledger_row(&sim);
            let (sp, sl) = scales(&row);
            close(&row, &after, sp, sl, 1e-12, "attached freeze");
            attached_at.get_or_insert(sim.time);
        }
        if attached_at.is_some() && stepped.is_rigid() {
            rigid_after += 1;
        }
    }
    let end = h.ledger_row(&sim);
    let rel_m = (end.mass_kg - start.mass_kg).abs() / start.mass_kg;
    let dp = (0..3)
        .map(|k| (end.momentum[k] - start.momentum[k]).powi(2))
        .sum::<f64>()
        .sqrt()
        / sp0;
    let dl = (0..3)
        .map(|k| (end.angular_momentum[k] - start.angular_momentum[k]).powi(2))
        .sum::<f64>()
        .sqrt()
        / sl0.max(sp0 * 1e-2);
    let (all, _) = h.all_particles(&sim);
    println!(
        "attached freezes {} (first at {:?} us), rigid-only steps after it {rigid_after}, active \
         {}, mass {rel_m:.1e}, momentum {dp:.1e}, angular momentum {dl:.1e}",
        h.state.stats.attached_freezes,
        attached_at.map(|t| t * 1e6),
        sim.active_particles()
    );
    for e in &h.state.events {
        println!(
            "  {} at {:.2} us: body {} ({} particles)",
            e.kind,
            e.time * 1e6,
            e.body,
            e.particles
        );
    }
    assert!(
        attached_at.is_some(),
        "the quiet patch freezes onto its holders"
    );
    assert_eq!(sim.active_particles(), 0, "nothing is left in SPH");
    assert!(rigid_after > 0, "time goes rigid-only");
    assert_eq!(all.len(), n0, "every particle counted once");
    assert!(
        rel_m < 1e-12 && dp < 1e-12 && dl < 1e-9,
        "{rel_m:e} {dp:e} {dl:e}"
    );
}

#[test]
fn a_held_patch_freezes_past_a_loose_particle_that_stays_in_sph() {
    // The held-patch scene; when the plate's patch wakes, one particle of its far face is
    // copied 1.8 spacings beyond it (unlinked, inside one kernel support) sliding along the
    // face at 300 m/s: loose debris passing inside the isolation margin. Rule 5 alone keeps
    // the patch in SPH while it is there (every particle must move rigidly with the patch);
    // rule 5′ leaves it out: the patch freezes welded to the plate's ends with a ring of its
    // particles about the loose one, which stays in SPH and keeps meeting them. Mass and
    // momentum to round-off through it (the pending half impulse goes to the holders), and no
    // freeze–wake churn.
    let text = DECK_2D
        .replace(
            "check_every = 1",
            "check_every = 1\nwake_radius = \"2 mm\"\nrigid_floor = \"50 m/s\"",
        )
        .replace("end_time = \"30 us\"", "end_time = \"80 us\"");
    let s = scene(&text);
    let mut sim = spun::<2>(&s, [0.0, 0.0, 0.0]);
    let mut h = RigidSide::new(s.handover, None, &sim);
    let end = 19.0e-6;
    while h.state.stats.patch_wakes == 0 && sim.time < end {
        step_with(&mut sim, &mut h, end).unwrap();
    }
    assert!(h.state.stats.patch_wakes > 0, "the plate woke a patch");
    // The loose particle: a copy of the patch's far-face particle nearest y = -1 mm.
    let p = &sim.particles;
    let face = (0..p.len())
        .filter(|&i| p.body[i] == 1 && !p.fixed[i])
        .max_by(|&a, &b| {
            let key = |i: usize| p.x[i][0] - (p.x[i][1] + 1e-3).abs();
            key(a).total_cmp(&key(b))
        })
        .unwrap();
    let mut take = vec![false; p.len()];
    take[face] = true;
    let mut one = p.clone().split_off(&take);
    let dx = 0.2e-3;
    one.id[0] = p.id.iter().copied().max().unwrap() + 1_000_000;
    one.x[0][0] += 1.8 * dx;
    one.v[0][1] += 300.0;
    let loose_id = one.id[0];
    sim.insert_particles(one).unwrap();
    let h0 = h.state.stats.clone();
    let start = h.ledger_row(&sim);
    let (sp0, _) = scales(&start);
    let mut froze_past = None;
    while sim.time < end && froze_past.is_none() {
        let before = h.state.stats.attached_freezes;
        step_with(&mut sim, &mut h, end).unwrap();
        if h.state.stats.attached_freezes > before {
            let p = &sim.particles;
            let Some(k) = (0..p.len()).find(|&i| p.id[i] == loose_id && !p.fixed[i]) else {
                continue;
            };
            let near = (0..p.len())
                .filter(|&i| p.fixed[i])
                .map(|i| (p.x[i] - p.x[k]).norm() / p.h[k])
                .fold(f64::INFINITY, f64::min);
            froze_past = Some((sim.time, near));
        }
    }
    let row = h.ledger_row(&sim);
    let rel_m = (row.mass_kg - start.mass_kg).abs() / start.mass_kg;
    let dp = (0..3)
        .map(|k| (row.momentum[k] - start.momentum[k]).powi(2))
        .sum::<f64>()
        .sqrt()
        / sp0;
    let (freezes, wakes) = (
        h.state.stats.freezes - h0.freezes,
        h.state.stats.wakes + h.state.stats.patch_wakes - h0.wakes - h0.patch_wakes,
    );
    println!(
        "froze past the loose particle at {:?} (t us, nearest ring / h), freezes {freezes}, \
         wakes {wakes}, active {}, mass {rel_m:.1e}, momentum {dp:.1e}",
        froze_past.map(|(t, d)| (t * 1e6, d)),
        sim.active_particles()
    );
    let (_, near) = froze_past.expect("the patch freezes while the loose particle passes");
    assert!(
        near < 2.0,
        "the loose particle meets a ring of the patch ({near} h)"
    );
    assert!(
        freezes <= 3 && wakes <= 1,
        "no churn: {freezes} freezes, {wakes} wakes"
    );
    assert!(
        rel_m < 1e-12 && dp < 1e-12,
        "mass {rel_m:e}, momentum {dp:e}"
    );
}

const PAIR_DECK: &str = r#"
[simulation]
dimension = 2
end_time = "30 us"
[sph]
h_over_dx = 1.3
[materials.al]
base = "al2024"
[[bodies]]
name = "pair"
material = "al"
spacing = "0.2 mm"
shape = { type = "rectangle", min = ["0 mm", "0 mm"], max = ["0.4 mm", "0.2 mm"] }
[handover]
check_every = 1
"#;

/// Moves the two particles of `PAIR_DECK` by hand for `t_end` at 6 km/s along x, apart along
/// x about their centre: oscillating (bound, separation 2(r0 + A sin Ωt) with A Ω = 500 m/s,
/// as the tensile-instability pairs of a debris cloud) or parting at ±50 m/s, checking the
/// freeze rule every 0.1 µs. Returns the time at which the two froze as one body, if they did.
fn pair_freezes_together(bound: bool, t_end: f64) -> Option<f64> {
    let s = scene(PAIR_DECK);
    let mut sim = Simulation::<2>::new(
        s.particles::<2>().unwrap(),
        s.materials.clone(),
        s.sph_options(),
    )
    .unwrap();
    assert_eq!(sim.particles.len(), 2);
    let mut h = RigidSide::new(s.handover, None, &sim);
    let (v, r0, a, omega, u) = (6000.0, 1.0e-4, 5.0e-5, 1.0e7, 50.0);
    let dt = 1.0e-7;
    let mut t = 0.0;
    while t < t_end {
        if sim.particles.len() < 2 {
            // Frozen (or split off): is there a body of two?
            return h.state.frozen.iter().any(|f| f.len() == 2).then_some(t);
        }
        let (r, dr) = if bound {
            (r0 + a * (omega * t).sin(), a * omega * (omega * t).cos())
        } else {
            (r0 + u * t, u)
        };
        for (k, sign) in [(0usize, -1.0), (1, 1.0)] {
            let slot = (0..2).find(|&i| sim.particles.id[i] == k as u64).unwrap();
            let p = &mut sim.particles;
            p.x[slot][0] = v * t + sign * r;
            p.x[slot][1] = 0.0;
            p.v[slot][0] = v + sign * dr;
            p.v[slot][1] = 0.0;
        }
        h.check_freeze(&mut sim).unwrap();
        sim.advance_idle(dt, f64::INFINITY);
        t += dt;
    }
    h.state.frozen.iter().any(|f| f.len() == 2).then_some(t)
}

#[test]
fn a_bound_pair_freezes_and_a_parting_pair_does_not() {
    // Not rigid (relative speed up to 1 km/s, or 100 m/s, against 0.5 % of 6 km/s + 2 m/s)
    // either way. Bound: its rms radius stays within a spacing; it freezes after the window
    // Δx / (0.005 |V|) = 6.7 µs.
    let bound = pair_freezes_together(true, 12e-6);
    println!("oscillating pair froze together at {bound:?} s");
    let t = bound.expect("an oscillating pair freezes");
    assert!(t > 6.0e-6 && t < 8.0e-6, "after the window, at {t}");
    // Parting at 100 m/s: its radius grows by a spacing in 2 µs, it never freezes as one.
    let parting = pair_freezes_together(false, 12e-6);
    println!("parting pair froze together at {parting:?} s");
    assert!(parting.is_none());
}

/// Steps the resting plate of `DECK_2D` alone (the block removed; dwell 1 µs, a check every 5
/// steps; one particle nudged by `nudge` m/s along y) until it freezes or 2 µs pass; returns
/// the time of the freeze.
fn resting_plate_freezes_at(nudge: f64) -> Option<f64> {
    let path = Path::new("resting_plate.toml");
    let mut v = deck::parse_value(path, DECK_2D).unwrap();
    if let Some(bodies) = v.get_mut("bodies").and_then(|b| b.as_array_mut()) {
        bodies.remove(0);
    }
    deck::set_key(&mut v, "handover.dwell", "1 us".into()).unwrap();
    deck::set_key(&mut v, "handover.check_every", 5.into()).unwrap();
    let s = deck::build_scene(path, deck::from_value(path, v).unwrap()).unwrap();
    let mut sim = Simulation::<2>::new(
        s.particles::<2>().unwrap(),
        s.materials.clone(),
        s.sph_options(),
    )
    .unwrap();
    sim.particles.v[7][1] += nudge;
    let mut h = RigidSide::new(s.handover, None, &sim);
    while sim.time < 2e-6 {
        step_with(&mut sim, &mut h, 2e-6).unwrap();
        if h.frozen_particles() > 0 {
            return Some(sim.time);
        }
    }
    None
}

#[test]
fn a_plate_at_rest_freezes_at_its_first_check_and_a_nudged_one_after_the_dwell() {
    // Rule 4″: at rest in its initial state (zero pressure at ρ0, no stress, v = 0 bit for bit)
    // the plate is in exact equilibrium and freezes at the first check, 5 steps in.
    let resting = resting_plate_freezes_at(0.0).expect("the resting plate freezes");
    println!("resting plate froze at {resting:e} s");
    assert!(
        resting < 0.1e-6,
        "at the first check, not after the dwell: {resting:e} s"
    );
    // Nudged by 1 mm/s, far within the rigid floor (2 m/s): rigid, but not in equilibrium, so
    // it waits out the 1 µs dwell like any fragment.
    let nudged = resting_plate_freezes_at(1e-3).expect("the nudged plate freezes");
    println!("nudged plate froze at {nudged:e} s");
    assert!(nudged >= 1e-6, "after the dwell: {nudged:e} s");
}
