//! `rigid` rows of the satellite wall impact (`validation/satellite_wall/README.md`): a 1 cm
//! Al 6061-T6 sphere at 7 km/s onto the 2 mm +x wall of the dormant generic satellite
//! (`decks/generic_satellite_wall_impact.toml`), against an all-SPH free plate of the patch's
//! size (a disc of the wake radius, same thickness, material and lattice).
//!
//! Metrics:
//! 1. woken / whole-satellite particles (the satellite's walls and fills at the wake spacing):
//!    only a patch wakes, tolerance 1 %.
//! 2. hole diameter, |D_sat − D_plate| / D_plate, tolerance 10 %. D is twice the median over
//!    36 angular sectors (about the impact axis) of the smallest radius of wall particles still
//!    within 1.5 wall thicknesses of the wall's mid-plane.
//! 3. momentum: the bus's gain G = ΔP_rigid + P(attached wall: bus particles in the wall
//!    outside the hole) against the loss of projectile and ejecta L = P_0 − P(all other SPH
//!    matter): |G − L| / |L|, tolerance 5 %. Also reported: |ΔP_rigid| / |L|, the share that
//!    has crossed the boundary layer into the rigid bus by the end time.

use crate::coupling::RigidSide;
use crate::deck::{self, Scene};
use crate::sim::Simulation;
use crate::sim::{stepper, Hydro};
use crate::validate::{Level, Row, ValidateError};
use nalgebra::{Point3, Vector3};
use std::path::Path;
use std::time::Instant;

/// The shipped deck the case starts from.
pub const DECK: &str = include_str!("../../../decks/generic_satellite_wall_impact.toml");
/// The satellite, by absolute path (the deck's relative path is resolved from its folder).
const URDF: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/satellites/generic_satellite.urdf"
);
/// Wall mid-plane x, thickness and impact axis (y = z = 0) of the deck, m.
const WALL_X: f64 = 0.499;
const WALL_T: f64 = 0.002;
/// Patch (and free plate) radius of the validation rows, m (the deck's).
pub const RADIUS: f64 = 0.03;

/// Tolerances (issue).
pub const HOLE_TOLERANCE: f64 = 0.10;
/// Momentum tolerance.
pub const MOMENTUM_TOLERANCE: f64 = 0.05;
/// Woken share tolerance.
pub const WOKEN_TOLERANCE: f64 = 0.01;

/// What one wall-impact run measured.
#[derive(Clone, Debug)]
pub struct WallImpact {
    /// Hole diameter, m.
    pub hole: f64,
    /// SPH particles at the end (projectile, woken patch, boundary), or the plate run's.
    pub particles: usize,
    /// Active particles woken (0 for the plate).
    pub woken: usize,
    /// Particles the whole satellite would need.
    pub whole: f64,
    /// Bus gain G, kg m/s.
    pub gain: Vector3<f64>,
    /// Projectile and ejecta loss L, kg m/s.
    pub loss: Vector3<f64>,
    /// ΔP of the rigid bodies, kg m/s.
    pub rigid: Vector3<f64>,
    /// Steps and wall time, s.
    pub steps: u64,
    /// Wall time, s.
    pub wall: f64,
}

fn scene(dx: f64, end: f64, radius: f64, satellite: bool) -> Result<Scene, ValidateError> {
    let path = Path::new("decks/generic_satellite_wall_impact.toml");
    let mut v = deck::parse_value(path, DECK)?;
    let set = |v: &mut toml::Value, k: &str, x: toml::Value| {
        deck::set_key(v, k, x).map_err(|m| ValidateError::Rigid(format!("{k}: {m}")))
    };
    set(&mut v, "bodies[0].spacing", toml::Value::Float(dx))?;
    set(&mut v, "simulation.end_time", toml::Value::Float(end))?;
    let t = v
        .as_table_mut()
        .ok_or_else(|| ValidateError::Rigid("deck is not a table".into()))?;
    t.remove("output");
    if satellite {
        set(&mut v, "satellite.spacing", toml::Value::Float(dx))?;
        set(&mut v, "satellite.wake_radius", toml::Value::Float(radius))?;
        set(&mut v, "satellite.urdf", toml::Value::String(URDF.into()))?;
    } else {
        t.remove("satellite");
        let plate = format!(
            "name = \"plate\"\nmaterial = \"al6061_t6\"\nspacing = {dx:e}\nshape = {{ type = \
             \"cylinder\", center = [{WALL_X:e}, 0.0, 0.0], radius = {radius:e}, length = \
             {WALL_T:e}, axis = \"x\" }}\n"
        );
        let body: toml::Table = plate
            .parse()
            .map_err(|e| ValidateError::Rigid(format!("plate body: {e}")))?;
        if let Some(toml::Value::Array(b)) = t.get_mut("bodies") {
            b.push(toml::Value::Table(body));
        }
    }
    let d = deck::from_value(path, v)?;
    Ok(deck::build_scene(path, d)?)
}

/// Hole diameter of the wall particles `wall` (body tags) of `sim`, m.
pub fn hole_diameter(sim: &Simulation<3>, wall: &dyn Fn(u32) -> bool) -> f64 {
    let p = &sim.particles;
    let sectors = 36;
    let mut min_r = vec![f64::INFINITY; sectors];
    for i in 0..p.len() {
        if !wall(p.body[i]) || (p.x[i][0] - WALL_X).abs() > 1.5 * WALL_T {
            continue;
        }
        let (y, z) = (p.x[i][1], p.x[i][2]);
        let r = y.hypot(z);
        let a = (z.atan2(y) + std::f64::consts::PI) / std::f64::consts::TAU;
        let s = ((a * sectors as f64) as usize).min(sectors - 1);
        min_r[s] = min_r[s].min(r);
    }
    min_r.sort_by(f64::total_cmp);
    2.0 * min_r[sectors / 2]
}

/// Runs the wall impact at spacing `dx` to `end` s with a patch of `radius`, on the satellite
/// or (`satellite = false`) on a free plate of that radius.
pub fn wall_impact(
    dx: f64,
    end: f64,
    radius: f64,
    satellite: bool,
) -> Result<WallImpact, ValidateError> {
    let scene = scene(dx, end, radius, satellite)?;
    let mut sim = crate::validate::simulation::<3>(&scene)?;
    let tag0 = scene.body_count() as u32;
    let mut side = match &scene.satellite {
        Some(s) => Some(RigidSide::new(
            None,
            Some(s.bodies(&scene.materials, tag0)?),
            &sim,
        )),
        None => None,
    };
    let origin = Point3::origin();
    let rigid0 = side
        .as_ref()
        .and_then(|r| r.bodies.as_ref())
        .map_or(Vector3::zeros(), |c| {
            c.world.totals(&origin).linear_momentum
        });
    let p0 = sim.particles.momentum();
    let start = Instant::now();
    while sim.time < end {
        match side.as_mut() {
            Some(r) => stepper::step_with(&mut sim, r, end)?,
            None => stepper::step(&mut sim, &mut [&mut Hydro], end)?,
        };
    }
    let wall = start.elapsed().as_secs_f64();
    // Wall particles: the woken bus (tag0) or the plate (deck body 1).
    let wall_tag = if satellite { tag0 } else { 1 };
    let hole = hole_diameter(&sim, &|b| b == wall_tag);
    let p = &sim.particles;
    let (mut attached, mut other) = (Vector3::zeros(), Vector3::zeros());
    for i in 0..p.len() {
        if p.fixed[i] {
            continue;
        }
        let v = Vector3::new(p.v[i][0], p.v[i][1], p.v[i][2]) * p.m[i];
        let in_wall =
            (p.x[i][0] - WALL_X).abs() <= 1.5 * WALL_T && p.x[i][1].hypot(p.x[i][2]) >= 0.5 * hole;
        if p.body[i] == wall_tag && in_wall {
            attached += v;
        } else {
            other += v;
        }
    }
    let (rigid, woken, whole, woken_p) = match side.as_ref().and_then(|r| r.bodies.as_ref()) {
        Some(c) => (
            c.world.totals(&origin).linear_momentum - rigid0,
            c.components.woken_particles(),
            c.components.whole_satellite_particles(),
            c.components.woken_momentum,
        ),
        None => (Vector3::zeros(), 0, 0.0, Vector3::zeros()),
    };
    // Conserved: P0 + P_rigid0 + P_woken = other + attached + P_rigid (the woken patch is
    // counted in the bus too, see `coupling::components`).
    let p0 = Vector3::new(p0[0], p0[1], p0[2]);
    Ok(WallImpact {
        hole,
        particles: p.len(),
        woken,
        whole,
        gain: rigid + attached - woken_p,
        loss: p0 - other,
        rigid,
        steps: sim.step,
        wall,
    })
}

fn row(res: &str, metric: &str, value: f64, tol: f64, r: &WallImpact) -> Row {
    Row {
        case: "rigid".into(),
        resolution: res.into(),
        metric: metric.into(),
        value,
        tolerance: tol,
        pass: value.is_finite() && value <= tol,
        wall_s: r.wall,
        particles: r.particles,
        steps: r.steps,
    }
}

/// Spacing (m) and end time (s) at a level: Quick 1 mm (the wall two particles thick), Full
/// 0.5 mm (four), both to 6 µs.
pub fn resolution(level: Level) -> (f64, f64) {
    match level {
        Level::Quick => (1.0e-3, 6.0e-6),
        Level::Full => (0.5e-3, 6.0e-6),
    }
}

/// The rows of the wall impact at `level`.
pub fn rows(level: Level) -> Result<Vec<Row>, ValidateError> {
    let (dx, end) = resolution(level);
    let sat = wall_impact(dx, end, RADIUS, true)?;
    let plate = wall_impact(dx, end, RADIUS, false)?;
    let res = format!("dx={:.2}mm", dx * 1e3);
    let reported = |metric: &str, value: f64, r: &WallImpact| Row {
        pass: value.is_finite(),
        ..row(&res, metric, value, f64::INFINITY, r)
    };
    let loss = sat.loss.norm().max(f64::MIN_POSITIVE);
    Ok(vec![
        row(
            &res,
            "wall impact: woken / whole-satellite particles",
            sat.woken as f64 / sat.whole,
            WOKEN_TOLERANCE,
            &sat,
        ),
        reported(
            "wall impact: woken particles (reported)",
            sat.woken as f64,
            &sat,
        ),
        reported(
            "wall impact: whole-satellite particles (reported)",
            sat.whole,
            &sat,
        ),
        row(
            &res,
            "wall impact: |D_hole - D_plate| / D_plate",
            (sat.hole - plate.hole).abs() / plate.hole,
            HOLE_TOLERANCE,
            &sat,
        ),
        reported(
            "wall impact: D_hole satellite mm (reported)",
            sat.hole * 1e3,
            &sat,
        ),
        reported(
            "wall impact: D_hole free plate mm (reported)",
            plate.hole * 1e3,
            &plate,
        ),
        row(
            &res,
            "wall impact: |bus gain - ejecta loss| / loss",
            (sat.gain - sat.loss).norm() / loss,
            MOMENTUM_TOLERANCE,
            &sat,
        ),
        reported(
            "wall impact: |dP rigid bus| / loss (reported)",
            sat.rigid.norm() / loss,
            &sat,
        ),
    ])
}
