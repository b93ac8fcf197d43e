//! The rigid world and the satellite loader: conservation while tumbling, joint breakup at the
//! threshold, the generic satellite's inertias against the shape formulas, bad URDFs.

use breakup::material::MaterialLibrary;
use breakup::rigid::satellite::{load, load_generic, GENERIC_OPTIONS};
use breakup::rigid::shape_inertia::Solid;
use breakup::rigid::{
    Gyroscopic, LinkShape, Placement, RigidOptions, RigidWorld, SatelliteError, SatelliteOptions,
};
use breakup::validate::cases::rigid::{pull, tumble, MOMENTUM_TOLERANCE, THRESHOLD};
use nalgebra::{Matrix3, Vector3};
use std::path::Path;

fn fixture(p: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures")
        .join(p)
}

#[test]
fn tumbling_satellite_conserves_momentum() {
    // One body: the momentum-conserving rotation update holds L to round-off; rapier's own
    // gyroscopic term drifts.
    let (dp, dl, de, n, _) = tumble(2.0, 1e-3, true, RigidOptions::default()).unwrap();
    println!("one body, momentum-conserving: dP {dp:.3e} dL {dl:.3e} dE {de:.3e} ({n} steps)");
    assert!(dp <= MOMENTUM_TOLERANCE && dl <= MOMENTUM_TOLERANCE);
    let rapier = RigidOptions {
        gyroscopic: Gyroscopic::Rapier,
        ..Default::default()
    };
    let (_, dl_rapier, _, _, _) = tumble(2.0, 1e-3, true, rapier).unwrap();
    println!("one body, rapier gyroscopic term: dL {dl_rapier:.3e}");
    // Jointed links: welded by their fixed joints into one rapier body, P and L to round-off.
    let (dp, dl, de, _, _) = tumble(2.0, 1e-3, false, RigidOptions::default()).unwrap();
    println!("12 links on fixed joints: dP {dp:.3e} dL {dl:.3e} dE {de:.3e}");
    assert!(dp <= MOMENTUM_TOLERANCE);
    assert!(dl <= MOMENTUM_TOLERANCE);
}

#[test]
fn joint_breaks_at_its_threshold_and_holds_below() {
    let (k, load, force) = pull(|k| 900.0 + k as f64, 400, 1e-3).expect("the joint must break");
    println!("ramp: broke at step {k}, load {load} N, reaction {force} N, threshold {THRESHOLD} N");
    assert!(force > THRESHOLD && force - THRESHOLD <= 1.0 + 1e-6);
    assert!(
        (force - load).abs() <= 1e-6 * load,
        "reaction = applied load"
    );
    assert!(pull(|_| 0.99 * THRESHOLD, 1000, 1e-3).is_none());
    assert!(
        pull(|_| 1.01 * THRESHOLD, 1, 1e-3).is_some(),
        "breaks in the first step"
    );
}

#[test]
fn generic_satellite_inertias_match_shape_formulas() {
    let mut world = RigidWorld::new(RigidOptions::default());
    let sat = load_generic(&Placement::default(), 1, &mut world).unwrap();
    let lib = MaterialLibrary::builtin().unwrap();
    let opts = SatelliteOptions::from_toml_str(GENERIC_OPTIONS, "generic_satellite.toml").unwrap();
    println!("{} links, {:.3} kg", sat.links.len(), sat.mass());
    for l in &sat.links {
        let rho = lib.require(&l.material).unwrap().rho0;
        let (shape, pose) = &l.shapes[0];
        let solid = match *shape {
            LinkShape::Box(d) => Solid::Box(d),
            LinkShape::Cylinder { radius, length } => Solid::Cylinder { radius, length },
            LinkShape::Sphere(r) => Solid::Sphere(r),
            _ => panic!("the generic satellite has only primitives"),
        };
        let expected = match l.wall_thickness {
            Some(t) => {
                let fill = l
                    .fill
                    .as_ref()
                    .map_or(0.0, |f| lib.require(f).unwrap().rho0);
                let mi = solid.shell(t, rho, fill).unwrap();
                assert!((mi.mass - l.mass).abs() < 1e-6 * l.mass, "{}: mass", l.name);
                mi
            }
            None => solid.uniform(l.mass),
        };
        let r = pose.rotation.to_rotation_matrix();
        let i = r.matrix()
            * Matrix3::from_diagonal(&Vector3::from(expected.moments))
            * r.matrix().transpose();
        let err = (i - l.inertia).abs().max() / l.inertia.abs().max();
        println!(
            "  {:<15} {:>8.4} kg {:<10} I diag {:?} rel err {err:.1e}",
            l.name,
            l.mass,
            l.material,
            l.inertia.diagonal().as_slice()
        );
        assert!(err < 1e-8, "{}: inertia {:?} vs {:?}", l.name, l.inertia, i);
        assert!(pose.translation.vector.norm() < 1e-12 && l.local_com.coords.norm() < 1e-12);
    }
    for o in opts.link_overrides.values() {
        if let Some(f) = &o.fill {
            lib.require(f).unwrap();
        }
    }
    assert!(sat.link("tank").unwrap().fill.as_deref() == Some("water"));
}

#[test]
fn mesh_links_and_revolute_joints_load() {
    let mut world = RigidWorld::new(RigidOptions::default());
    let path = fixture("urdf/mesh_and_revolute.urdf");
    let sat = load(
        &path,
        &SatelliteOptions::default(),
        &Placement::default(),
        1,
        &mut world,
    )
    .unwrap();
    let dish = sat.link("dish").unwrap();
    assert!(matches!(&dish.shapes[0].0, LinkShape::Mesh { vertices, .. } if vertices.len() == 8));
    assert!(world.mass(dish.body).unwrap() == 0.5);
    world.step(1e-3);
}

#[test]
fn two_d_world_keeps_bodies_in_plane() {
    let mut world = RigidWorld::new(RigidOptions {
        two_d: true,
        ..Default::default()
    });
    let placement = Placement {
        linvel: Vector3::new(1.0, 0.0, 0.3),
        angvel: Vector3::new(0.2, 0.0, 0.5),
        ..Default::default()
    };
    let sat = load_generic(&placement, 1, &mut world).unwrap();
    let bus = sat.link("bus").unwrap().body;
    let z0 = world.pose(bus).unwrap().translation.z;
    for _ in 0..100 {
        world.step(1e-3);
    }
    let (v, w) = world.velocity(bus).unwrap();
    let z1 = world.pose(bus).unwrap().translation.z;
    println!("2D: z drift {:.3e} m, v {v:?}, w {w:?}", z1 - z0);
    assert!((z1 - z0).abs() < 1e-12 && w.x.abs() < 1e-12 && w.y.abs() < 1e-12);
}

/// Every body's pose and velocity as bits.
fn state_bits(w: &RigidWorld) -> Vec<u64> {
    (0..w.body_count())
        .map(breakup::rigid::BodyId)
        .flat_map(|id| {
            let p = w.pose(id).unwrap();
            let (v, om) = w.velocity(id).unwrap();
            let mut x: Vec<f64> = p.translation.vector.iter().copied().collect();
            x.extend(p.rotation.coords.iter());
            x.extend(v.iter().chain(om.iter()));
            x
        })
        .map(f64::to_bits)
        .collect()
}

/// The generic satellite (tumbling, its assembly filtered by the pair hook) hit by the mesh
/// satellite, in 3D and 2D: a world saved and restored mid-collision steps on bit for bit.
#[test]
fn satellites_restore_bit_identically() {
    // The mesh fixture with its links renamed (the generic satellite has a `dish` too).
    let dir = std::env::temp_dir().join(format!("breakup-rigid-restore-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(fixture("urdf/mesh_and_revolute.urdf")).unwrap();
    let text = text
        .replace("\"dish\"", "\"mesh_dish\"")
        .replace("\"a\"", "\"mesh_a\"");
    std::fs::write(dir.join("shot.urdf"), text).unwrap();
    std::fs::copy(fixture("urdf/dish.obj"), dir.join("dish.obj")).unwrap();
    let urdf = dir.join("shot.urdf");
    for two_d in [false, true] {
        let build = || {
            let mut w = RigidWorld::new(RigidOptions {
                two_d,
                ..Default::default()
            });
            let spin = Placement {
                angvel: Vector3::new(0.3, 0.2, 1.0),
                ..Default::default()
            };
            load_generic(&spin, 1, &mut w).unwrap();
            let shot = Placement {
                pose: nalgebra::Isometry3::translation(-2.0, 0.1, 0.0),
                linvel: Vector3::new(20.0, 0.0, 0.0),
                ..Default::default()
            };
            load(&urdf, &SatelliteOptions::default(), &shot, 2, &mut w).unwrap();
            w
        };
        let (n, dt) = (100, 1e-3);
        let mut straight = build();
        let mut split = build();
        let mut contacts = 0;
        for _ in 0..n {
            contacts += straight.step(dt).collisions.len();
            split.step(dt);
        }
        let mut restored = RigidWorld::restore(&split.save().unwrap()).unwrap();
        drop(split);
        for k in 0..n {
            let (a, b) = (straight.step(dt), restored.step(dt));
            contacts += a.collisions.len();
            assert_eq!(a.joint_breaks, b.joint_breaks, "2D {two_d}, step {k}");
            assert!(
                state_bits(&straight) == state_bits(&restored),
                "2D {two_d}: step {k}"
            );
        }
        println!(
            "2D {two_d}: {} bodies, {contacts} collision events",
            straight.body_count()
        );
        assert!(contacts > 0, "the satellites collide");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_urdfs_give_clear_errors() {
    let cases: &[(&str, &str)] = &[
        ("unknown_link.urdf", "unknown child link `ghost`"),
        ("missing_mesh.urdf", "no_such_dish.obj"),
        ("zero_mass.urdf", "mass 0 kg is not positive"),
        ("not_positive_definite.urdf", "not positive definite"),
        ("triangle_inequality.urdf", "triangle inequality"),
        ("malformed.urdf", "not a valid URDF"),
        ("no_material.urdf", "no breakup material"),
        ("negative_box.urdf", "box size"),
        ("two_parents.urdf", "child of two joints"),
        ("floating_joint.urdf", "not supported"),
        (
            "nan_collision_origin.urdf",
            "link `a` <collision>[0]: attribute `origin xyz[1]`",
        ),
        (
            "huge_box.urdf",
            "link `a` <visual>[0]: attribute `box size[0]`",
        ),
        (
            "huge_inertia_child.urdf",
            "link `b` <inertial>: attribute `inertia ixx`",
        ),
        ("short_box_size.urdf", "line 5, <box> attribute `size`"),
    ];
    for (file, expected) in cases {
        let mut world = RigidWorld::new(RigidOptions::default());
        let path = fixture(&format!("bad_urdf/{file}"));
        let err: SatelliteError = load(
            &path,
            &SatelliteOptions::default(),
            &Placement::default(),
            1,
            &mut world,
        )
        .expect_err(file);
        let msg = err.to_string();
        println!("{file}: {msg}");
        assert!(msg.contains(expected), "{file}: `{msg}` lacks `{expected}`");
        assert!(msg.contains(file), "{file}: `{msg}` does not name the file");
    }
    let bad = SatelliteOptions::from_toml_str(
        "[link_overrides.nope]\nwall_thickness = 0.001\n",
        "x.toml",
    )
    .unwrap();
    let mut world = RigidWorld::new(RigidOptions::default());
    let err = load(
        &fixture("urdf/mesh_and_revolute.urdf"),
        &bad,
        &Placement::default(),
        1,
        &mut world,
    )
    .unwrap_err();
    assert!(err.to_string().contains("unknown link `nope`"), "{err}");
}

mod wake {
    use breakup::coupling::wake::{patch_points, LatticeShape};
    use breakup::coupling::{yield_wake_speed, LinkWake};
    use breakup::deck;
    use breakup::material::MaterialLibrary;
    use breakup::sim::stepper::step_with;
    use breakup::validate::cases::satellite_wall::{
        wall_impact, HOLE_TOLERANCE, MOMENTUM_TOLERANCE, WOKEN_TOLERANCE,
    };
    use nalgebra::{Isometry3, Point3};
    use std::path::Path;

    #[test]
    fn wall_impact_wakes_a_patch_that_holes_like_a_free_plate() {
        // Reduced size: 1 mm lattice (the 2 mm wall two particles thick), 1.5 cm patch, 3 us.
        let (dx, end, r) = (1e-3, 3e-6, 0.015);
        let sat = wall_impact(dx, end, r, true).unwrap();
        let plate = wall_impact(dx, end, r, false).unwrap();
        let hole = (sat.hole - plate.hole).abs() / plate.hole;
        let dp = (sat.gain - sat.loss).norm() / sat.loss.norm();
        println!(
            "woken {} of {:.3e} whole-satellite particles; hole {:.2} mm vs free plate {:.2} mm \
             ({hole:.2e}); bus gain {:?} vs loss {:?} ({dp:.2e}); rigid dP {:?}; {} + {} steps, \
             {:.1} + {:.1} s",
            sat.woken,
            sat.whole,
            sat.hole * 1e3,
            plate.hole * 1e3,
            sat.gain,
            sat.loss,
            sat.rigid,
            sat.steps,
            plate.steps,
            sat.wall,
            plate.wall
        );
        assert!(sat.woken > 500 && (sat.woken as f64) < WOKEN_TOLERANCE * sat.whole);
        assert!(plate.hole > 0.01 && plate.hole < 0.03, "a hole of 1-3 cm");
        assert!(hole <= HOLE_TOLERANCE);
        assert!(dp <= MOMENTUM_TOLERANCE);
        // The impact pushes the bus along the projectile's flight (-x), through the boundary.
        assert!(sat.loss.x < 0.0 && sat.gain.x < 0.0);
    }

    #[test]
    fn slow_contact_does_not_wake_and_small_parts_wake_whole() {
        let lib = MaterialLibrary::builtin().unwrap();
        let al = lib.get("al6061_t6").unwrap();
        let u = yield_wake_speed(al).unwrap();
        println!("wake speed of Al 6061-T6: {u:.2} m/s");
        assert!(u > 5.0 && u < 50.0);
        // A 10 m/s projectile stays below the wake speed: the satellite stays dormant.
        let text = super::wake_deck("10 m/s");
        let sc = scene(&text);
        let mut sim = breakup::validate::simulation::<3>(&sc).unwrap();
        let sat = sc.satellite.as_ref().unwrap();
        let bodies = sat.bodies(&sc.materials, 1).unwrap();
        let mut r = breakup::coupling::RigidSide::new(None, Some(bodies), &sim);
        for _ in 0..20 {
            step_with(&mut sim, &mut r, 1e-3).unwrap();
        }
        let c = &r.bodies.as_ref().unwrap().components;
        assert!(c.events.is_empty(), "{:?}", c.events);
        assert!(c.links.iter().all(|l| l.state != LinkWake::Patch));
        // At 7 km/s it wakes a patch of the bus at once.
        let (_, mut sim, mut r) = coupled(&super::wake_deck("7 km/s"), 1);
        step_with(&mut sim, &mut r, 1e-3).unwrap();
        let c = &r.bodies.as_ref().unwrap().components;
        assert_eq!(c.events.len(), 1);
        assert_eq!(c.events[0].link, "bus");
        assert!(!c.events[0].whole && c.events[0].boundary > 0);
        // A box smaller than the wake radius wakes whole: every lattice point, none boundary.
        let small = LatticeShape::from_link(
            &breakup::rigid::LinkShape::Box([0.01, 0.01, 0.004]),
            Isometry3::identity(),
            None,
            0,
            None,
        )
        .unwrap();
        let pts = patch_points(
            &small,
            &Isometry3::identity(),
            &Point3::origin(),
            f64::INFINITY,
            0.0,
            1e-3,
        );
        assert_eq!(pts.len(), 10 * 10 * 4);
        assert!(pts.iter().all(|p| !p.boundary));
    }

    #[test]
    fn a_second_strike_far_from_a_patch_wakes_a_second_patch_and_a_near_one_does_not() {
        // Three 7 km/s spheres at the +x wall: A at y = 0 and B at y = 30 cm strike at once,
        // C at y = -2.7 cm a little later, within 2 (R + ring) = 3.0 cm of A's patch.
        let mut text = super::wake_deck("7 km/s");
        for (y, x) in [("30 cm", "50.7 cm"), ("-2.7 cm", "51.5 cm")] {
            text.push_str(&format!(
                r#"
[[bodies]]
material = "al6061_t6"
spacing = "2 mm"
shape = {{ type = "sphere", center = ["{x}", "{y}", "0 cm"], radius = "0.6 cm" }}
velocity = {{ vector = ["-7 km/s", "0 m/s", "0 m/s"] }}
"#
            ));
        }
        let (_, mut sim, mut r) = coupled(&text, 3);
        for _ in 0..25 {
            step_with(&mut sim, &mut r, 1e-3).unwrap();
        }
        let c = &r.bodies.as_ref().unwrap().components;
        let ys: Vec<f64> = c.events.iter().map(|e| e.point[1]).collect();
        println!(
            "{} wakes at y = {ys:?} m, {} near-patch arrivals, t = {:.2} us",
            c.events.len(),
            c.near_patch_arrivals,
            sim.time * 1e6
        );
        assert_eq!(c.events.len(), 2, "{:?}", c.events);
        assert!(c.events.iter().all(|e| e.link == "bus" && !e.whole));
        let mut ys = ys;
        ys.sort_by(f64::total_cmp);
        assert!(ys[0].abs() < 2e-3 && (ys[1] - 0.3).abs() < 2e-3, "{ys:?}");
        assert!(c.near_patch_arrivals > 0, "C arrived near A's patch");
        // No lattice site twice: the two patches (with their rings) are disjoint.
        let p = &sim.particles;
        let mut sites = std::collections::BTreeSet::new();
        for i in (0..p.len()).filter(|&i| p.body[i] >= c.body_tag0) {
            let key = [0, 1, 2].map(|d| (p.x[i][d] / 1e-4).round() as i64);
            assert!(sites.insert(key), "two particles at {:?}", p.x[i]);
        }
        assert_eq!(
            c.links
                .iter()
                .find(|l| l.name == "bus")
                .unwrap()
                .patches
                .len(),
            2
        );
    }

    #[test]
    fn a_quiet_wall_patch_freezes_onto_the_bus_and_time_goes_rigid() {
        // The 7 km/s sphere through the +x wall with a handover: the debris freezes and flies
        // off, the holed patch calms down and freezes onto the bus (rule 5: every particle
        // within the floor of 150 m/s, for this coarse one-particle wall's petals); once the bound
        // pairs of the cloud have frozen too (rule 4′, window shortened by a 5 % tolerance)
        // the rigid world steps alone, until the debris nears the tank (~49 us). Momentum
        // stays at round-off through it all (the rings' pending half impulse goes with the
        // patch).
        let end_time = 45e-6;
        let mut text =
            super::wake_deck("7 km/s").replace("end_time = \"1 us\"", "end_time = \"45 us\"");
        text.push_str("[handover]\nrigid_floor = \"150 m/s\"\nrigid_tolerance = 0.05\n");
        let (sc, mut sim, r) = coupled(&text, 1);
        let mut h = breakup::coupling::RigidSide::new(sc.handover, r.bodies, &sim);
        let start = h.ledger_row(&sim);
        let (mut rigid, mut attached_at, mut worst) = (0, None, 0.0f64);
        let scale: f64 = start.momentum.iter().map(|x| x * x).sum::<f64>().sqrt();
        while sim.time < end_time {
            let stepped = step_with(&mut sim, &mut h, end_time).unwrap();
            if h.state.stats.attached_freezes > 0 {
                attached_at.get_or_insert(sim.time);
                if stepped.is_rigid() {
                    rigid += 1;
                }
            }
            let r = h.ledger_row(&sim);
            let dp = (0..3)
                .map(|k| (r.momentum[k] - start.momentum[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            worst = worst.max(dp / scale);
        }
        let end = h.ledger_row(&sim);
        let rel_m = (end.mass_kg - start.mass_kg).abs() / start.mass_kg;
        println!(
            "attached freezes {} (first at {:?} us), freezes {}, SPH steps {}, rigid-only \
             steps after it {rigid}, active at the end {}, mass {rel_m:.1e}, worst momentum \
             {worst:.1e}",
            h.state.stats.attached_freezes,
            attached_at.map(|t| t * 1e6),
            h.state.stats.freezes,
            h.state.stats.sph_steps,
            sim.active_particles()
        );
        assert!(
            attached_at.is_some(),
            "the quiet patch freezes onto the bus"
        );
        assert!(rigid > 0, "and time goes rigid-only");
        assert!(
            rel_m < 1e-12 && worst < 1e-12,
            "mass {rel_m:e}, momentum {worst:e}"
        );
    }

    /// The scene of a satellite deck, its simulation and its rigid side without freezing (SPH
    /// bodies tagged from 0, the satellite's components from `tag0`).
    fn coupled(
        text: &str,
        tag0: u32,
    ) -> (
        deck::Scene,
        breakup::sim::Simulation<3>,
        breakup::coupling::RigidSide<3>,
    ) {
        let sc = scene(text);
        let sim = breakup::validate::simulation::<3>(&sc).unwrap();
        let c = sc
            .satellite
            .as_ref()
            .unwrap()
            .bodies(&sc.materials, tag0)
            .unwrap();
        let r = breakup::coupling::RigidSide::new(None, Some(c), &sim);
        (sc, sim, r)
    }

    fn scene(text: &str) -> deck::Scene {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("decks/wake_test.toml");
        let v = deck::parse_value(&path, text).unwrap();
        deck::build_scene(&path, deck::from_value(&path, v).unwrap()).unwrap()
    }
}

/// A small deck: a 2 mm-lattice sphere at `speed` towards the bus's +x wall, its kernel
/// support already over the wall (gap − 2h < 0), so only the speed decides.
fn wake_deck(speed: &str) -> String {
    format!(
        r#"
[simulation]
dimension = 3
end_time = "1 us"
[materials.al6061_t6]
base = "al6061_t6"
strength = {{ model = "elastic_plastic" }}
[[bodies]]
material = "al6061_t6"
spacing = "2 mm"
shape = {{ type = "sphere", center = ["50.7 cm", "0 cm", "0 cm"], radius = "0.6 cm" }}
velocity = {{ vector = ["-{speed}", "0 m/s", "0 m/s"] }}
[satellite]
urdf = "../satellites/generic_satellite.urdf"
spacing = "2 mm"
wake_radius = "1 cm"
"#
    )
}

/// A run of a satellite deck writes the bodies into every snapshot (`rigid/…`), the XDMF
/// (`rigid_bodies`) and summary.json, and restarts bit-identically.
#[test]
fn satellite_run_writes_bodies_and_restarts_bit_identically() {
    use breakup::driver::{run_deck, RunOptions};
    use breakup::io::snapshot::{read_snapshots, FieldData};
    let dir = std::env::temp_dir().join(format!("breakup-sat-run-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("satellites/generic_satellite.urdf");
    let text = wake_deck("7 km/s")
        .replace(
            "../satellites/generic_satellite.urdf",
            &urdf.display().to_string(),
        )
        .replace("end_time = \"1 us\"", "end_time = \"0.4 us\"")
        + "[output]\ninterval = \"0.2 us\"\n";
    let deck = dir.join("sat.toml");
    std::fs::write(&deck, text).unwrap();
    let out = dir.join("run");
    let opts = RunOptions {
        out_dir: Some(out.clone()),
        write_outputs: true,
        ..Default::default()
    };
    let summary = run_deck(&deck, &opts).unwrap();
    let rigid = summary.rigid.as_ref().expect("a rigid summary");
    assert_eq!(rigid.bodies, 12);
    assert_eq!(rigid.wakes.len(), 1);
    assert!(rigid.woken_particles > 0 && rigid.boundary_particles > 0);
    let snaps = read_snapshots(&out.join("snapshots.h5")).unwrap();
    assert_eq!(snaps.frames.len(), 3);
    for f in &snaps.frames {
        match f.field("rigid/name") {
            Some(FieldData::Str(n)) => assert_eq!(n[0], "bus"),
            other => panic!("rigid/name: {other:?}"),
        }
        assert_eq!(f.field("rigid/position").unwrap().shape(), vec![12, 3]);
        assert_eq!(f.field("rigid/orientation").unwrap().shape(), vec![12, 4]);
    }
    let xdmf = std::fs::read_to_string(out.join("snapshots.xdmf")).unwrap();
    assert!(xdmf.contains("rigid_bodies") && xdmf.contains("rigid/center_of_mass"));
    // A restart (split half way) continues bit for bit: particles, rigid world, coupling state.
    let split = dir.join("split");
    let r = crate::restart::run_split(&deck, &split, summary.steps / 2, &opts);
    assert_eq!(r.steps, summary.steps);
    let a = breakup::io::checkpoint::read_checkpoint::<3>(&out.join("checkpoint.h5")).unwrap();
    let b = breakup::io::checkpoint::read_checkpoint::<3>(&split.join("checkpoint.h5")).unwrap();
    assert_eq!(a.particles, b.particles, "restarted particles differ");
    assert!(a.rigid.is_some());
    assert_eq!(
        a.rigid, b.rigid,
        "restarted rigid world or coupling state differs"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A body keeps the inertia tensor it is given, products of inertia included: L = I ω to
/// round-off in 3D and 2D. (parry's `with_inertia_matrix` swapped an in-plane principal value
/// into I_zz for this 2D fragment's tensor: I_zz came back 1.80e-11 for 2.21e-11.)
#[test]
fn explicit_inertia_is_kept() {
    use breakup::rigid::{BodyDesc, BodyKind};
    use nalgebra::{Isometry3, Point3};
    let fragment = Matrix3::new(
        1.1375542333855392e-11,
        -6.301262776418088e-12,
        0.0,
        -6.301262776418088e-12,
        1.1943600829921057e-11,
        0.0,
        0.0,
        0.0,
        2.214764750456774e-11,
    );
    // A box's principal moments turned by an arbitrary rotation.
    let turn = nalgebra::Rotation3::from_euler_angles(0.3, -0.5, 1.1).into_inner();
    let tumbling = turn * Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 2.5)) * turn.transpose();
    for (two_d, inertia, w) in [
        (true, fragment, Vector3::new(0.0, 0.0, 1.17e6)),
        (false, fragment, Vector3::new(2.0e5, -1.0e5, 1.17e6)),
        (false, tumbling, Vector3::new(0.3, -1.2, 0.8)),
    ] {
        let mut world = RigidWorld::new(RigidOptions {
            two_d,
            ..Default::default()
        });
        let id = world
            .add_body(BodyDesc {
                name: "b".into(),
                kind: BodyKind::Dynamic,
                pose: Isometry3::identity(),
                linvel: Vector3::zeros(),
                angvel: w,
                mass: 5.57e-4,
                local_com: Point3::origin(),
                inertia,
                colliders: Vec::new(),
                assembly: 0,
            })
            .unwrap();
        let (_, l, _) = world.body_momenta(id).unwrap();
        let (_, w_body) = world.velocity(id).unwrap();
        let want = inertia * w_body;
        let err = (l - want).norm() / want.norm();
        println!("2D {two_d}: |L - I w| / |I w| = {err:.1e}");
        assert!(err < 1e-12, "2D {two_d}: L {l:?} against I w {want:?}");
    }
}
