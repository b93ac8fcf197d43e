use super::*;
use crate::rigid::{BodyDesc, BodyKind, ColliderDesc, JointDesc, JointKind};
use nalgebra::{Isometry3, Matrix3, Point3, Vector3};
use rapier3d_f64::math::{Pose, Vector};

/// A box body of half extents `h` and mass `m` at `(x, y, z)`.
fn cube(name: &str, kind: BodyKind, at: [f64; 3], h: [f64; 3], m: f64) -> BodyDesc {
    let i = |a: f64, b: f64| m / 3.0 * (a * a + b * b);
    BodyDesc {
        name: name.into(),
        kind,
        pose: Isometry3::translation(at[0], at[1], at[2]),
        linvel: Vector3::zeros(),
        angvel: Vector3::zeros(),
        mass: m,
        local_com: Point3::origin(),
        inertia: Matrix3::from_diagonal(&Vector3::new(i(h[1], h[2]), i(h[0], h[2]), i(h[0], h[1]))),
        colliders: vec![ColliderDesc::new(
            SharedShape::cuboid(h[0], h[1], h[2]),
            Isometry3::identity(),
        )],
        assembly: 0,
    }
}

/// Ground, a resting stack of three boxes, two boxes about to collide head on, a pair on a
/// breakable fixed joint (pulled apart by a ramp), a second breakable pair (breaks late) and a
/// pendulum on a revolute joint with limits.
fn scene() -> RigidWorld {
    let mut w = RigidWorld::new(RigidOptions {
        gravity: Vector3::new(0.0, -9.81, 0.0),
        ..Default::default()
    });
    let h = [0.1; 3];
    w.add_body(cube(
        "ground",
        BodyKind::Fixed,
        [0.0, -0.5, 0.0],
        [5.0, 0.5, 5.0],
        1.0,
    ))
    .unwrap();
    for k in 0..3 {
        let y = 0.1 + 0.2 * k as f64 + 1e-4 * k as f64;
        let x = 0.01 * k as f64;
        w.add_body(cube(
            &format!("stack{k}"),
            BodyKind::Dynamic,
            [x, y, 0.0],
            h,
            1.0,
        ))
        .unwrap();
    }
    // Slides into `target` around step 100 and pushes it on through the save at 120.
    let mut a = cube("bullet", BodyKind::Dynamic, [-1.2, 0.1005, 1.0], h, 0.5);
    a.linvel = Vector3::new(3.0, 0.0, 0.0);
    a.angvel = Vector3::new(0.0, 2.0, 0.0);
    w.add_body(a).unwrap();
    w.add_body(cube(
        "target",
        BodyKind::Dynamic,
        [-0.5, 0.1005, 1.05],
        h,
        1.0,
    ))
    .unwrap();
    let fixed_pair = |w: &mut RigidWorld, tag: &str, z: f64, max: f64| {
        let p = w
            .add_body(cube(
                &format!("{tag}_a"),
                BodyKind::Dynamic,
                [1.0, 1.0, z],
                h,
                1.0,
            ))
            .unwrap();
        let q = w
            .add_body(cube(
                &format!("{tag}_b"),
                BodyKind::Dynamic,
                [1.2, 1.0, z],
                h,
                1.0,
            ))
            .unwrap();
        w.add_joint(JointDesc {
            name: format!("{tag}_bolt"),
            body1: p,
            body2: q,
            frame1: Isometry3::translation(0.1, 0.0, 0.0),
            frame2: Isometry3::translation(-0.1, 0.0, 0.0),
            kind: JointKind::Fixed,
            max_force: Some(max),
            max_torque: None,
        })
        .unwrap();
    };
    fixed_pair(&mut w, "early", -1.0, 30.0);
    fixed_pair(&mut w, "late", -2.0, 90.0);
    // The shapes a satellite's links become: a convex hull, a compound (its per-part manifolds
    // are clustered for the solver), a cylinder and a ball, resting or rolling on the ground.
    let pts: Vec<_> = (0..12)
        .map(|k| {
            let a = k as f64 * std::f64::consts::PI / 6.0;
            let y = if k % 2 == 0 { -0.1 } else { 0.1 };
            Vector::new(0.15 * a.cos(), y, 0.15 * a.sin())
        })
        .collect();
    let shapes = [
        ("hull", SharedShape::convex_hull(&pts).unwrap(), -2.0),
        (
            "twin",
            SharedShape::compound(vec![
                (
                    Pose::from_translation(Vector::new(-0.1, 0.0, 0.0)),
                    SharedShape::cuboid(0.1, 0.1, 0.1),
                ),
                (
                    Pose::from_translation(Vector::new(0.1, 0.0, 0.0)),
                    SharedShape::cuboid(0.1, 0.1, 0.1),
                ),
            ]),
            -3.0,
        ),
        ("drum", SharedShape::cylinder(0.1, 0.1), 3.0),
        ("ball", SharedShape::ball(0.1), 4.0),
    ];
    for (name, shape, x) in shapes {
        let mut b = cube(name, BodyKind::Dynamic, [x, 0.1005, 0.0], h, 1.0);
        b.colliders[0].shape = shape;
        b.linvel = Vector3::new(0.3, 0.0, 0.1);
        b.angvel = Vector3::new(0.0, 0.5, 0.0);
        w.add_body(b).unwrap();
    }
    let pivot = w
        .add_body(cube("pivot", BodyKind::Fixed, [2.0, 1.0, 0.0], h, 1.0))
        .unwrap();
    let mut arm = cube(
        "arm",
        BodyKind::Dynamic,
        [2.3, 1.0, 0.0],
        [0.2, 0.05, 0.05],
        1.0,
    );
    arm.angvel = Vector3::new(0.0, 0.0, 1.0);
    let arm = w.add_body(arm).unwrap();
    w.add_joint(JointDesc {
        name: "hinge".into(),
        body1: pivot,
        body2: arm,
        frame1: Isometry3::translation(0.1, 0.0, 0.0),
        frame2: Isometry3::translation(-0.2, 0.0, 0.0),
        kind: JointKind::Revolute {
            limits: Some([-0.6, 0.6]),
        },
        max_force: None,
        max_torque: None,
    })
    .unwrap();
    w
}

/// The inputs of step `k`: ramps pulling the jointed pairs apart (against gravity, too), a
/// kick, and a body retired (woken into SPH) early on.
fn drive(w: &mut RigidWorld, k: u64) {
    let ramp = Vector3::new(0.5 * k as f64, 9.81, 0.0);
    for name in ["early_b", "late_b"] {
        let id = w.body_id(name).unwrap();
        w.set_wrench(id, ramp, Vector3::zeros());
    }
    for name in ["early_a", "late_a"] {
        let id = w.body_id(name).unwrap();
        w.set_wrench(
            id,
            Vector3::new(-0.5 * k as f64, 9.81, 0.0),
            Vector3::zeros(),
        );
    }
    if k == 30 {
        let id = w.body_id("stack1").unwrap();
        w.apply_impulse(
            id,
            Vector3::new(0.05, 0.0, 0.0),
            Vector3::new(0.0, 0.01, 0.0),
        );
    }
    if k == 12 {
        w.retire(w.body_id("stack2").unwrap());
    }
}

/// Every body's pose, linvel and angvel as bits.
fn bits(w: &RigidWorld) -> Vec<u64> {
    (0..w.body_count())
        .flat_map(|k| {
            let Some((p, (lin, ang))) = w.pose(BodyId(k)).zip(w.velocity(BodyId(k))) else {
                return Vec::new();
            };
            let q = p.rotation.quaternion();
            let mut v = p.translation.vector.as_slice().to_vec();
            v.extend([q.i, q.j, q.k, q.w]);
            v.extend(lin.iter());
            v.extend(ang.iter());
            v
        })
        .map(f64::to_bits)
        .collect()
}

const DT: f64 = 2e-3;

/// What a step did: its number, every body's state as bits, the joints broken and the
/// collision events.
type Record = (u64, Vec<u64>, Vec<String>, Vec<String>);

/// Steps `w` from its step count to `end`, recording each step.
fn run(w: &mut RigidWorld, end: u64, log: &mut Vec<Record>) {
    while w.steps() < end {
        drive(w, w.steps());
        let ev = w.step(DT);
        let broken = ev.joint_breaks.into_iter().map(|b| b.name).collect();
        let contacts = ev.collisions.iter().map(|c| format!("{c:?}")).collect();
        log.push((w.steps(), bits(w), broken, contacts));
    }
}

#[test]
fn restored_world_steps_bit_identically() {
    const N: u64 = 120;
    let mut straight = scene();
    let mut a = Vec::new();
    run(&mut straight, 2 * N, &mut a);
    let breaks: Vec<_> = a.iter().filter(|x| !x.2.is_empty()).collect();
    let at = |name: &str| {
        breaks
            .iter()
            .find(|x| x.2.iter().any(|n| n == name))
            .map(|x| x.0)
    };
    let (early, late) = (at("early_bolt"), at("late_bolt"));
    println!("joint breaks: early_bolt at step {early:?}, late_bolt at {late:?}");
    assert!(
        early.is_some_and(|k| k <= N),
        "one joint breaks before the save"
    );
    assert!(
        late.is_some_and(|k| k > N),
        "one joint breaks after the restore"
    );
    let hinge = straight.joint_id("hinge").unwrap();
    assert!(straight.joint_intact(hinge));

    let mut split = scene();
    let mut b = Vec::new();
    run(&mut split, N, &mut b);
    let touching = split
        .narrow_phase
        .contact_pairs()
        .filter(|p| p.has_any_active_contact() && p.total_impulse_magnitude() > 0.0)
        .count();
    let clustered = split
        .narrow_phase
        .contact_pairs()
        .filter(|p| p.rigid().is_some_and(|r| !r.solver_clusters.is_empty()))
        .count();
    println!("at the save: {touching} pairs in contact with impulses, {clustered} clustered");
    let (bullet, target) = (split.body_id("bullet"), split.body_id("target"));
    let hit = split.narrow_phase.contact_pairs().any(|p| {
        let b = |c| split.collider_body(c);
        p.has_any_active_contact()
            && [b(p.collider1), b(p.collider2)].contains(&bullet)
            && [b(p.collider1), b(p.collider2)].contains(&target)
    });
    assert!(hit, "bullet and target are in contact at the save");
    assert!(
        touching >= 7 && clustered >= 1,
        "the save holds warm-start impulses"
    );
    let saved = split.save().unwrap();
    drop(split);
    let mut restored = RigidWorld::restore(&saved).unwrap();
    assert_eq!(
        restored.save().unwrap(),
        saved,
        "save ∘ restore is the identity"
    );
    assert_eq!(restored.steps(), N);
    assert_eq!(restored.time().to_bits(), straight_time(N).to_bits());
    run(&mut restored, 2 * N, &mut b);
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.0, y.0);
        assert!(x.1 == y.1, "state differs after step {}", x.0);
        assert_eq!(x.2, y.2, "joint breaks differ at step {}", x.0);
        assert_eq!(x.3, y.3, "collision events differ at step {}", x.0);
    }
    assert!(restored.joint_intact(hinge));
    assert!(!restored.is_active(restored.body_id("stack2").unwrap()));
}

/// The time after `n` steps of [`DT`], summed as the world sums it.
fn straight_time(n: u64) -> f64 {
    (0..n).fold(0.0, |t, _| t + DT)
}

#[test]
fn garbage_and_truncated_bytes_are_errors() {
    let mut w = scene();
    let mut log = Vec::new();
    run(&mut w, 40, &mut log);
    let good = w.save().unwrap();
    let unreadable = |b: &[u8]| matches!(RigidWorld::restore(b), Err(RigidError::Unreadable(_)));
    assert!(unreadable(&[]));
    assert!(unreadable(b"hello world, this is not a rigid world at all"));
    assert!(unreadable(&vec![0xff; 4096]));
    for cut in [
        8,
        HEADER - 1,
        HEADER,
        HEADER + 1,
        good.len() / 2,
        good.len() - 1,
    ] {
        assert!(unreadable(&good[..cut]), "truncated at {cut}");
    }
    let mut longer = good.clone();
    longer.push(0);
    assert!(unreadable(&longer));
    let mut flipped = good.clone();
    let mid = good.len() / 2;
    flipped[mid] ^= 0x10;
    assert!(unreadable(&flipped));
    let mut version = good.clone();
    version[8] = version[8].wrapping_add(1);
    let e = RigidWorld::restore(&version).err().unwrap();
    println!("{e}");
    assert!(e.to_string().contains("version"));
    // Garbage behind a valid header (checksum made to match): a decode error, not a panic.
    let mut forged = good[..HEADER].to_vec();
    let junk: Vec<u8> = (0..5000u32)
        .map(|k| (k.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    forged[12..20].copy_from_slice(&(junk.len() as u64).to_le_bytes());
    forged[20..24].copy_from_slice(&checksum(&junk).to_le_bytes());
    forged.extend(&junk);
    assert!(unreadable(&forged));
    assert!(RigidWorld::restore(&good).is_ok());
}

/// A world of `n` dynamic boxes of 0.2 m on a cubic lattice of `spacing`, drifting, stepped a
/// little so that the narrow phase holds its contacts.
fn cloud(n: usize, spacing: f64) -> RigidWorld {
    let mut w = RigidWorld::new(RigidOptions::default());
    let side = (n as f64).cbrt().ceil() as usize;
    for k in 0..n {
        let (i, j, l) = (k % side, (k / side) % side, k / (side * side));
        let at = [i as f64, j as f64, l as f64].map(|x| spacing * x);
        let mut b = cube(&format!("b{k}"), BodyKind::Dynamic, at, [0.1; 3], 1.0);
        b.linvel = Vector3::new((k % 7) as f64 * 0.1 - 0.3, (k % 5) as f64 * 0.1 - 0.2, 0.0);
        w.add_body(b).unwrap();
    }
    for _ in 0..5 {
        w.step(1e-3);
    }
    w
}

/// Saved bytes per body (pose, velocities, forces, mass properties, collider and its
/// broad-phase leaf: about a hundred f64) and per contact pair (a manifold of up to four
/// points with local frames and warm-start impulses) that a 500-body save stays under (the
/// sizes written: `validation/rigid/README.md`), so a save that grows by a field per contact
/// point, or carries a per-step workspace, breaks the bound.
const BYTES_PER_BODY: f64 = 2000.0;
const BYTES_PER_PAIR: f64 = 2000.0;

/// A 500-body world, packed (every neighbour in contact: about ten contact pairs per body) and
/// loose (no contacts): the save is compact (under the bound above, and under half the JSON of
/// the same state, which spells every number in decimal and every field by name), and restores
/// exactly: saving the restored world gives the same bytes, and it steps bit for bit like the
/// original.
#[test]
fn a_500_body_world_saves_compactly_and_restores_exactly() {
    for (what, spacing) in [("packed", 0.19), ("loose", 0.5)] {
        let mut w = cloud(500, spacing);
        let pairs = w.narrow_phase.contact_pairs().count();
        let bytes = w.save().unwrap();
        let json = serde_json::to_string(&w.state_ref()).unwrap();
        let narrow = postcard::to_stdvec(&w.narrow_phase).unwrap().len();
        println!(
            "500 bodies {what} ({pairs} contact pairs): postcard {:.2} MB (narrow phase {:.0} %), \
             JSON {:.2} MB",
            bytes.len() as f64 / 1e6,
            100.0 * narrow as f64 / bytes.len() as f64,
            json.len() as f64 / 1e6
        );
        let bound = 500.0 * BYTES_PER_BODY + pairs as f64 * BYTES_PER_PAIR;
        assert!(
            (bytes.len() as f64) < bound,
            "{what}: {} bytes, bound {bound}",
            bytes.len()
        );
        assert!(
            2 * bytes.len() < json.len(),
            "{what}: postcard against JSON"
        );
        if what == "packed" {
            assert!(
                pairs > 2000,
                "the packed lattice is in contact: {pairs} pairs"
            );
        }
        let mut restored = RigidWorld::restore(&bytes).unwrap();
        assert!(restored.save().unwrap() == bytes, "{what}: save ∘ restore");
        assert!(bits(&restored) == bits(&w), "{what}: state restored");
        w.step(1e-3);
        restored.step(1e-3);
        assert!(bits(&restored) == bits(&w), "{what}: next step differs");
    }
}

/// Payloads with random bytes changed or cut short, their header made to match (as a forger
/// would): the restore decodes them or says why, it never panics.
#[test]
fn forged_payloads_never_panic_the_restore() {
    let mut w = scene();
    run(&mut w, 130, &mut Vec::new());
    let good = w.save().unwrap();
    let mut seed = 0x1234_5678_9abc_def0_u64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed as usize
    };
    let (mut decoded, mut refused) = (0, 0);
    for it in 0..400 {
        let mut b = good.clone();
        for _ in 0..1 + rnd() % 4 {
            let k = HEADER + rnd() % (b.len() - HEADER);
            b[k] = rnd() as u8;
        }
        if it % 3 == 0 {
            b.truncate(HEADER + rnd() % (b.len() - HEADER));
        }
        let len = (b.len() - HEADER) as u64;
        b[12..20].copy_from_slice(&len.to_le_bytes());
        let sum = checksum(&b[HEADER..]);
        b[20..24].copy_from_slice(&sum.to_le_bytes());
        match std::panic::catch_unwind(|| RigidWorld::restore(&b)) {
            Ok(Ok(_)) => decoded += 1,
            Ok(Err(RigidError::Unreadable(_))) => refused += 1,
            Ok(Err(e)) => panic!("unexpected error {e}"),
            Err(_) => panic!("the restore panicked on forged payload {it}"),
        }
    }
    println!("forged payloads: {decoded} decoded, {refused} refused");
}
