use super::super::super::RigidWorld;
use crate::rigid::{
    BodyDesc, BodyId, BodyKind, ColliderDesc, JointDesc, JointId, JointKind, RigidOptions,
};
use nalgebra::{Isometry3, Matrix3, Point3, Vector3};
use rapier3d_f64::prelude::SharedShape;

/// Break threshold of the test bolt, N.
const F_MAX: f64 = 1000.0;
/// Its response time, s.
const TAU: f64 = 1e-3;

fn cube(name: &str, x: f64, kind: BodyKind) -> BodyDesc {
    BodyDesc {
        name: name.into(),
        kind,
        pose: Isometry3::translation(x, 0.0, 0.0),
        linvel: Vector3::zeros(),
        angvel: Vector3::zeros(),
        mass: 1.0,
        local_com: Point3::origin(),
        inertia: Matrix3::identity() * (0.01 / 6.0),
        colliders: vec![ColliderDesc::new(
            SharedShape::cuboid(0.05, 0.05, 0.05),
            Isometry3::identity(),
        )],
        assembly: 1,
    }
}

/// A 1 kg cube `b` bolted to a fixed cube `a` 0.2 m away: the bolt carries every force on b.
fn bolted(tau: f64) -> (RigidWorld, BodyId, JointId) {
    let mut world = RigidWorld::new(RigidOptions::default());
    let a = world.add_body(cube("a", 0.0, BodyKind::Fixed)).unwrap();
    let b = world.add_body(cube("b", 0.2, BodyKind::Dynamic)).unwrap();
    let j = world
        .add_joint(JointDesc {
            name: "bolt".into(),
            body1: a,
            body2: b,
            frame1: Isometry3::translation(0.1, 0.0, 0.0),
            frame2: Isometry3::translation(-0.1, 0.0, 0.0),
            kind: JointKind::Fixed,
            max_force: Some(F_MAX),
            max_torque: None,
        })
        .unwrap();
    world.set_joint_response_time(j, tau).unwrap();
    (world, b, j)
}

/// Pulls b along +x with `force(t)` for `steps` steps of `dt`: the applied force when the
/// bolt broke (or `None`) and the largest filtered load it carried.
fn pull(tau: f64, dt: f64, steps: usize, force: impl Fn(f64) -> f64) -> (Option<f64>, f64) {
    let (mut world, b, j) = bolted(tau);
    let mut peak: f64 = 0.0;
    for k in 0..steps {
        let f = force(k as f64 * dt);
        world.set_wrench(b, Vector3::new(f, 0.0, 0.0), Vector3::zeros());
        let ev = world.step(dt);
        if let Some(brk) = ev.joint_breaks.first() {
            assert_eq!(brk.joint, j);
            return (Some(f), peak.max(brk.force));
        }
        peak = peak.max(world.joint_effective_load(j).unwrap().0);
    }
    (None, peak)
}

#[test]
fn a_slow_pull_breaks_the_bolt_at_its_threshold() {
    // A ramp of 10⁴ N/s reaches 1 kN in 100 τ: the filter lags by τ, so the bolt breaks at
    // F_max + k τ = 1010 N (1 %), and not before the force reaches F_max.
    let k = 1e4;
    let (broke, filtered) = pull(TAU, 1e-4, 2000, |t| k * t);
    let f = broke.expect("the ramp broke the bolt");
    println!("slow ramp: broke at an applied {f:.1} N (filtered {filtered:.1} N, F_max {F_MAX} N)");
    assert!(
        f >= F_MAX && f <= F_MAX + k * TAU + k * 1e-4,
        "applied {f} N"
    );
    assert!(
        (filtered - F_MAX).abs() < 0.01 * F_MAX,
        "filtered {filtered} N"
    );
}

#[test]
fn a_microsecond_pulse_of_that_force_does_not_break_it() {
    // 1.5 F_max for 1 µs: impulse 1.5e-3 N s, 1/670 of the breaking impulse F_max τ = 1 N s.
    let pulse = |t: f64| if t < 1e-6 { 1.5 * F_MAX } else { 0.0 };
    let (broke, filtered) = pull(TAU, 1e-7, 200, pulse);
    println!(
        "1 us pulse of {} N: filtered peak {filtered:.3} N",
        1.5 * F_MAX
    );
    assert!(broke.is_none(), "a 1.5e-3 N s pulse broke the bolt");
    assert!((filtered - 1.5e-3 / TAU).abs() < 0.01 * 1.5e-3 / TAU);
    // The instantaneous criterion (τ = 0) breaks on that pulse: the test can tell them apart.
    assert!(pull(0.0, 1e-7, 200, pulse).0.is_some());
}

#[test]
fn a_pulse_with_the_breaking_impulse_breaks_it() {
    // 10 µs pulses carrying 1.1 and 0.9 × F_max τ: F̄ peaks at (I/δ)(1 − e^(−δ/τ)) ≈ 0.995 I/τ.
    let delta = 1e-5;
    let pulse = |share: f64| {
        move |t: f64| {
            if t < delta {
                share * F_MAX * TAU / delta
            } else {
                0.0
            }
        }
    };
    let (broke, over) = pull(TAU, 1e-7, 400, pulse(1.1));
    let (held, under) = pull(TAU, 1e-7, 400, pulse(0.9));
    println!("10 us pulses of 1.1 and 0.9 F_max tau: filtered {over:.1} N and {under:.1} N");
    assert!(broke.is_some(), "1.1 x the breaking impulse held");
    assert!(held.is_none(), "0.9 x the breaking impulse broke the bolt");
}

#[test]
fn a_negative_response_time_is_refused() {
    let (mut world, _, j) = bolted(0.0);
    let e = world.set_joint_response_time(j, -1.0).unwrap_err();
    assert!(e.to_string().contains("bolt"), "{e}");
    assert_eq!(world.joint_response_time(j), Some(0.0));
}
