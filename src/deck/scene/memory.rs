//! The memory a run of the scene will need, estimated from the deck before anything is
//! allocated, and checked against a limit: `breakup run --memory-limit`, else the deck's
//! `simulation.memory_limit`, else the machine's available memory (`MemAvailable` of
//! `/proc/meminfo`). A deck over it is refused at once with the estimate and the limit, instead
//! of aborting in an allocation part-way through its set-up.
//!
//! The estimate: particles (the lattice points of each body that lie in its shape, counted from
//! the lattice without laying it, sampled for large lattices; and what the satellite's wake
//! may lay, [`super::SatelliteScene::wake_points`]) × bytes per particle for the physics the
//! deck switches on (the particle fields, the half-step copies, the Verlet list's saved state,
//! the strength and flaw fields with a strength model, the neighbour and candidate lists at the
//! kernel's support and the Verlet skin, and the copies a checkpoint makes while it is
//! encoded), plus a fixed part for the program and a part per rigid link.

use super::Scene;
use crate::deck::DeckError;
use crate::geometry::{self, Lattice, Region};

/// Bytes of the program, the material tables and the thread pools, whatever the scene.
const FIXED_BYTES: f64 = 64.0 * 1024.0 * 1024.0;
/// Bytes per rigid link (its body, colliders, joints and contact state in the rigid world).
const LINK_BYTES: f64 = 64.0 * 1024.0;
/// Lattice points classified when counting a body's particles exactly; above, a stride sample
/// of this many.
const EXACT_POINTS: usize = 1 << 20;

/// The memory estimate of a scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MemoryEstimate {
    /// Particles of the bodies and of the satellite's links if they all woke.
    pub particles: f64,
    /// Bytes per particle (fields, neighbour lists, checkpoint copies).
    pub bytes_per_particle: f64,
    /// Bytes of the rigid world (links) and of the program itself.
    pub other_bytes: f64,
    /// The whole, bytes.
    pub total: f64,
}

/// Points of `lattice` inside `shape` (solid or fill): exact up to [`EXACT_POINTS`], else from
/// a stride sample.
fn points_inside(shape: &geometry::Shape, lattice: &Lattice, fill: bool) -> f64 {
    let n = lattice.len();
    let samples = n.min(EXACT_POINTS);
    let mut x = vec![0.0; lattice.dim];
    let inside = (0..samples)
        .filter(|&k| {
            // Evenly over the whole lattice (k n / samples: every point when exact).
            let at = (k as u128 * n as u128 / samples.max(1) as u128) as usize;
            lattice.point(at, &mut x);
            match geometry::classify(shape, &x) {
                Region::Outside => false,
                Region::Solid => true,
                Region::Fill => fill,
            }
        })
        .count();
    inside as f64 * n as f64 / samples.max(1) as f64
}

/// Volume of a D-ball of radius r.
fn ball(d: usize, r: f64) -> f64 {
    match d {
        1 => 2.0 * r,
        2 => std::f64::consts::PI * r * r,
        _ => 4.0 / 3.0 * std::f64::consts::PI * r.powi(3),
    }
}

impl Scene {
    /// The memory estimate of a run of this scene (module doc).
    pub fn memory_estimate(&self) -> MemoryEstimate {
        let d = self.dimension();
        let mut particles: f64 = self
            .deck
            .bodies
            .iter()
            .enumerate()
            .map(|(b, body)| {
                let lattice = Lattice::of(&body.shape, d, body.spacing);
                points_inside(&body.shape, &lattice, self.body_materials[b].1.is_some())
            })
            .sum();
        let (mut links, mut d_eff) = (0.0, d);
        if let Some(s) = &self.satellite {
            particles += s.wake_points;
            links = s.link_materials.len() as f64;
            d_eff = 3;
        }
        let strength = self.materials.iter().any(|m| m.strength.is_some());
        let damage = self.materials.iter().any(|m| m.damage.is_some());
        let bytes_per_particle = per_particle(d_eff, self.deck.sph.h_over_dx, strength, damage);
        let other_bytes = FIXED_BYTES + links * LINK_BYTES;
        MemoryEstimate {
            particles,
            bytes_per_particle,
            other_bytes,
            total: particles * bytes_per_particle + other_bytes,
        }
    }

    /// Checks the estimate against the limit (`cli`: `--memory-limit`, bytes; else the deck's
    /// `simulation.memory_limit`; else `MemAvailable`; no check when none is known).
    pub fn check_memory(&self, cli: Option<u64>) -> Result<MemoryEstimate, DeckError> {
        let e = self.memory_estimate();
        let limit = match (cli, self.deck.simulation.memory_limit) {
            (Some(l), _) => Some((l, "--memory-limit")),
            (None, Some(l)) => Some((l, "simulation.memory_limit")),
            (None, None) => available_memory().map(|l| (l, "the available memory (MemAvailable)")),
        };
        match limit {
            Some((limit, from)) if e.total > limit as f64 => Err(DeckError::TooLarge {
                file: self.file.clone(),
                estimate: format!(
                    "{} ({:.3e} particles × {:.0} B, plus {})",
                    bytes(e.total),
                    e.particles,
                    e.bytes_per_particle,
                    bytes(e.other_bytes)
                ),
                limit: format!("{} ({from})", bytes(limit as f64)),
            }),
            _ => Ok(e),
        }
    }
}

/// Bytes per particle in `d` dimensions at `h_over_dx` (module doc).
fn per_particle(d: usize, h_over_dx: f64, strength: bool, damage: bool) -> f64 {
    let df = d as f64;
    // id, material, body, fixed; x, v, dv/dt; m ρ e h p c, de/dt dρ/dt dh/dt, μ_max, v_rel.
    let fields = 8.0 + 4.0 + 4.0 + 1.0 + 3.0 * df * 8.0 + 11.0 * 8.0;
    let half = (2.0 * df + 3.0) * 8.0;
    let verlet = df * 8.0 + 16.0 + 8.0;
    // S, dS/dt, S at the half step, ∇v; ε_p, ε̇, spacing, damage, W_p; flaw count and strains.
    let stress = match strength {
        true => 4.0 * df * df * 8.0 + 5.0 * 8.0,
        false => 0.0,
    } + if damage { 20.0 } else { 0.0 };
    // Neighbours within the support 2h and candidates within 2h plus the Verlet skin, u32
    // slots, h = h_over_dx Δx: ball volume in lattice cells.
    let support = 2.0 * h_over_dx;
    let skin = crate::sph::verlet::SKIN * h_over_dx;
    let lists = 4.0 * (ball(d, support) + ball(d, support + skin)) + 4.0;
    // A checkpoint holds the fields twice while encoding (the copies and the file's bytes).
    let checkpoint = 2.0 * (fields + stress);
    fields + half + verlet + stress + lists + checkpoint
}

/// `MemAvailable` of `/proc/meminfo`, bytes (None where there is none).
pub fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kib.checked_mul(1024)
}

/// A byte count for messages: "1.50 GiB".
pub fn bytes(b: f64) -> String {
    const UNITS: [&str; 5] = ["B", "KiB", "MiB", "GiB", "TiB"];
    let mut x = b;
    let mut u = 0;
    while x >= 1024.0 && u + 1 < UNITS.len() {
        x /= 1024.0;
        u += 1;
    }
    format!("{x:.2} {}", UNITS[u])
}

/// Parses a memory size: a whole number of bytes, or a number with a unit B, kB, MB, GB, TB
/// (powers of 1000) or KiB, MiB, GiB, TiB (powers of 1024), e.g. "16 GiB".
pub fn parse_size(s: &str) -> Option<u64> {
    let s = s.trim();
    let split = s
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e' || c == 'E' || c == '+'))
        .unwrap_or(s.len());
    let (num, unit) = s.split_at(split);
    let x: f64 = num.trim().parse().ok()?;
    let scale = match unit.trim() {
        "" | "B" => 1.0,
        "kB" => 1e3,
        "MB" => 1e6,
        "GB" => 1e9,
        "TB" => 1e12,
        "KiB" => 1024.0,
        "MiB" => 1024f64.powi(2),
        "GiB" => 1024f64.powi(3),
        "TiB" => 1024f64.powi(4),
        _ => return None,
    };
    let b = x * scale;
    (1.0..1.8e19).contains(&b).then_some(b as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_with_their_units() {
        assert_eq!(parse_size("16 GiB"), Some(16 << 30));
        assert_eq!(parse_size("2.5 GB"), Some(2_500_000_000));
        assert_eq!(parse_size("1000"), Some(1000));
        assert_eq!(parse_size("1 kB"), Some(1000));
        for bad in ["", "-1 GB", "1 furlong", "NaN GB", "0", "1e30 TB"] {
            assert_eq!(parse_size(bad), None, "{bad}");
        }
        assert_eq!(bytes(1.5 * 1024f64.powi(3)), "1.50 GiB");
    }

    #[test]
    fn the_particle_count_of_a_disk_is_its_area_over_the_cell() {
        use crate::geometry::Shape;
        let disk = Shape::Circle {
            center: vec![0.0, 0.0],
            radius: 1.0,
            wall: None,
        };
        // Exact count and stride sample both within 1% of π r²/Δx².
        for dx in [0.01, 4e-4] {
            let lattice = Lattice::of(&disk, 2, dx);
            let n = points_inside(&disk, &lattice, false);
            let expected = std::f64::consts::PI / (dx * dx);
            assert!(
                (n / expected - 1.0).abs() < 0.01,
                "dx {dx}: {n} vs {expected}"
            );
        }
    }

    #[test]
    fn memory_available_is_read_on_linux() {
        if std::path::Path::new("/proc/meminfo").exists() {
            assert!(available_memory().is_some_and(|b| b > 1 << 20));
        }
    }
}
