//! The debris report of a run: `report.json` (settings, event, totals, catalogue,
//! distributions), `debris.csv` (the catalogue) and `plots/*.png`, from any output of a run's
//! `snapshots.h5` (the library half of `breakup report`; `breakup run` calls it at the end).
//!
//! The run's deck (from `summary.json`, or given) supplies what snapshots do not hold: material
//! names and reference densities, which body each particle came from, and `[output] extrusion`.
//! The event is read from the first snapshot (t = 0): the target is the body of largest mass,
//! the projectile the other body of largest kinetic energy in the target's centre-of-mass frame,
//! and the impact speed their centre-of-mass speed difference. A deck with a `[satellite]` is an
//! impact on the satellite: the target is the satellite (its URDF mass and velocity, rigid or
//! not), the projectile the deck body of largest kinetic energy in its frame, and the intact
//! components its rigid world still carries join the catalogue ([`super::components`]). These
//! give the SBM collision ([`super::sbm::Collision`]) whose curves the distributions carry.
//!
//! Every record names its origin (a deck body, `satellite` for woken matter, or a component's
//! links); the totals give the target's mass in the catalogue, its largest piece, the fraction
//! of its mass in the other pieces, and the count of resolved fragments at or above the
//! smallest size the resolution can claim, the kernel support 2h of the coarsest lattice.
//!
//! In 1D and 2D, masses are multiplied by extrusion^(3 − D), with the extrusion thickness from
//! the deck or, by default, the projectile's largest extent (its diameter for a disk); the
//! report states which. A 2D fragment is a prism of that thickness: its count is not a 3D count,
//! which the report's notes say.

use super::catalogue::{self, CatalogueSettings, FragmentRecord, ParticleCloud};
use super::components::{components, rigid_record, satellite_target};
use super::distributions::{distributions, Distributions};
use super::sbm::{Collision, ParentKind, SbmSummary};
use super::{plots, AnalysisError};
use crate::coupling::{find_fragments, FragmentOptions};
use crate::deck::{self, Scene};
use crate::io::atomic::write_atomic;
use crate::io::snapshot::{read_snapshots, SnapshotFile};
use crate::sph::Vector;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// How to build a report.
#[derive(Clone, Debug)]
pub struct ReportOptions {
    /// Snapshot time, s: the output closest to it (default the last output).
    pub time: Option<f64>,
    /// The run's deck (default: the `deck` of the run's `summary.json`).
    pub deck: Option<PathBuf>,
    /// Friends-of-friends parameters.
    pub fragments: FragmentOptions,
    /// Smallest particle count of a resolved fragment.
    pub min_particles: usize,
    /// Parent kind of the SBM's large-fragment A/m distribution.
    pub parent: ParentKind,
    /// Draw the PNG plots.
    pub plots: bool,
}

impl Default for ReportOptions {
    fn default() -> Self {
        ReportOptions {
            time: None,
            deck: None,
            fragments: FragmentOptions::default(),
            min_particles: catalogue::DEFAULT_MIN_PARTICLES,
            parent: ParentKind::Spacecraft,
            plots: true,
        }
    }
}

/// The impact as the report reads it from the first snapshot.
#[derive(Clone, Debug, Serialize)]
pub struct Event {
    /// The deck file.
    pub deck: String,
    /// Spatial dimension of the run.
    pub dimension: usize,
    /// Time of the snapshot analysed, s.
    pub time_s: f64,
    /// Its step.
    pub step: u64,
    /// Out-of-plane thickness (1D/2D), m; None in 3D.
    pub extrusion_m: Option<f64>,
    /// Where the extrusion comes from.
    pub extrusion_source: String,
    /// Target body name (largest initial mass).
    pub target: String,
    /// Projectile body name (largest kinetic energy in the target frame), if any.
    pub projectile: Option<String>,
    /// Target's initial centre-of-mass velocity (the Δv frame), m/s.
    pub target_velocity_m_s: Vec<f64>,
    /// The SBM collision: masses, impact speed, EMR, M and N(>1 mm, 1 cm, 10 cm).
    pub sbm: SbmSummary,
}

/// Totals of the catalogue.
#[derive(Clone, Debug, Serialize)]
pub struct Totals {
    /// Particles in the snapshot.
    pub particles: usize,
    /// Σ particle mass, kg (× extrusion^(3 − D)).
    pub particle_mass_kg: f64,
    /// Σ fragment mass, kg (equals `particle_mass_kg` up to round-off).
    pub fragment_mass_kg: f64,
    /// Number of fragments (singletons included).
    pub fragments: usize,
    /// Fragments of at least `min_particles` particles.
    pub resolved_fragments: usize,
    /// Mass in fragments below resolution, kg.
    pub unresolved_mass_kg: f64,
    /// Mass of the largest fragment, kg.
    pub largest_fragment_kg: f64,
    /// Largest fragment / total mass.
    pub largest_fragment_fraction: f64,
    /// Mass-weighted mean |Δv| of every fragment but the largest (the ejecta), m/s.
    pub ejecta_mean_dv_m_s: f64,
    /// Mass-weighted mean |Δv| of all matter, m/s.
    pub mean_dv_m_s: f64,
    /// Target mass of the event (the satellite's URDF mass, or the target body's), kg.
    pub target_mass_kg: f64,
    /// Target matter in the catalogue, kg (its mass less what left the report's view).
    pub target_in_catalogue_kg: f64,
    /// The record holding the most target matter: its target mass, kg.
    pub largest_target_piece_kg: f64,
    /// That over the target mass (a complete fragmentation is well below 1/2).
    pub largest_target_piece_fraction: f64,
    /// Target matter in every other record over the target mass.
    pub target_fragment_mass_fraction: f64,
    /// Smallest size the resolution can claim: the kernel support 2h of the coarsest lattice, m.
    pub resolved_lc_m: f64,
    /// Resolved records (intact components included) with Lc ≥ `resolved_lc_m`.
    pub count_above_resolved_lc: usize,
    /// Of those, the ones whose matter is mostly the target's.
    pub target_count_above_resolved_lc: usize,
}

/// Settings the report was built with.
#[derive(Clone, Debug, Serialize)]
pub struct Settings {
    /// Friends-of-friends parameters.
    pub fragments: FragmentOptions,
    /// Smallest particle count of a resolved fragment.
    pub min_particles: usize,
    /// SBM parent kind.
    pub sbm_parent: ParentKind,
    /// Which fragments each distribution counts.
    pub distributions: String,
}

/// A whole report (`report.json`).
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// Settings.
    pub settings: Settings,
    /// The event.
    pub event: Event,
    /// Totals.
    pub totals: Totals,
    /// Caveats.
    pub notes: Vec<String>,
    /// The distributions with the SBM's curves.
    pub distributions: Distributions,
    /// The catalogue, by fragment id.
    pub fragments: Vec<FragmentRecord>,
}

/// The deck of the run in `dir`: `opts.deck`, else `summary.json`'s `deck`.
fn deck_path(dir: &Path, opts: &ReportOptions) -> Result<PathBuf, AnalysisError> {
    if let Some(d) = &opts.deck {
        return Ok(d.clone());
    }
    let file = dir.join("summary.json");
    let missing = |what: &str| AnalysisError::Missing {
        file: file.clone(),
        what: what.to_string(),
    };
    let text = std::fs::read(&file)
        .map_err(|e| missing(&format!("a readable file ({e}); give the deck with --deck")))?;
    let json: serde_json::Value =
        serde_json::from_slice(&text).map_err(|e| missing(&format!("valid JSON ({e})")))?;
    json.get("deck")
        .and_then(|d| d.as_str())
        .map(PathBuf::from)
        .ok_or_else(|| missing("the key `deck`"))
}

/// Builds the report of the run in `dir` (reads `dir/snapshots.h5` and the deck).
pub fn build_report(dir: &Path, opts: &ReportOptions) -> Result<Report, AnalysisError> {
    let file = dir.join("snapshots.h5");
    let snap = read_snapshots(&file)?;
    let deck_file = deck_path(dir, opts)?;
    let (_, parsed) = deck::load(&deck_file)?;
    let scene = deck::build_scene(&deck_file, parsed)?;
    if scene.dimension() != snap.dimension {
        return Err(AnalysisError::Inconsistent {
            file,
            reason: format!(
                "dimension {} but deck {} has {}",
                snap.dimension,
                deck_file.display(),
                scene.dimension()
            ),
        });
    }
    match snap.dimension {
        1 => build::<1>(&file, &snap, &scene, opts),
        2 => build::<2>(&file, &snap, &scene, opts),
        _ => build::<3>(&file, &snap, &scene, opts),
    }
}

/// Mass, centre-of-mass velocity and largest extent (+ spacing) of the particles `idx`.
fn body_stats<const D: usize>(c: &ParticleCloud<D>, idx: &[usize]) -> (f64, Vector<D>, f64) {
    let m: f64 = idx.iter().map(|&i| c.m[i]).sum();
    let v = idx
        .iter()
        .fold(Vector::<D>::zeros(), |a, &i| a + c.v[i] * c.m[i])
        / m;
    let s = idx.iter().map(|&i| c.spacing(i) * c.m[i]).sum::<f64>() / m;
    let extent = (0..D)
        .map(|k| {
            let (lo, hi) = idx
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &i| {
                    (a.min(c.x[i][k]), b.max(c.x[i][k]))
                });
            hi - lo + s
        })
        .fold(0.0, f64::max);
    (m, v, extent)
}

fn build<const D: usize>(
    file: &Path,
    snap: &SnapshotFile,
    scene: &Scene,
    opts: &ReportOptions,
) -> Result<Report, AnalysisError> {
    let missing = |what: &str| AnalysisError::Missing {
        file: file.to_path_buf(),
        what: what.to_string(),
    };
    let first = snap.frames.first().ok_or_else(|| missing("any output"))?;
    let frame = match opts.time {
        None => snap.frames.last(),
        Some(t) => snap
            .frames
            .iter()
            .min_by(|a, b| (a.time - t).abs().total_cmp(&(b.time - t).abs())),
    }
    .ok_or_else(|| missing("any output"))?;
    let initial = ParticleCloud::<D>::from_frame(first, file)?;
    let cloud = ParticleCloud::<D>::from_frame(frame, file)?.without_fixed();

    // Which body each particle came from: the deck's lattice, by particle id.
    let laid = scene.particles::<D>()?;
    let mut body_of = vec![u32::MAX; laid.len()];
    for (&id, &b) in laid.id.iter().zip(&laid.body) {
        body_of[id as usize] = b;
    }
    let nbodies = scene.body_count();
    let mut members = vec![Vec::new(); nbodies];
    for (i, &id) in initial.id.iter().enumerate() {
        match body_of.get(id as usize) {
            Some(&b) if (b as usize) < nbodies => members[b as usize].push(i),
            _ => {
                return Err(AnalysisError::Inconsistent {
                    file: file.to_path_buf(),
                    reason: format!(
                        "particle id {id} is not laid by deck {}",
                        scene.file.display()
                    ),
                })
            }
        }
    }
    let stats: Vec<(f64, Vector<D>, f64)> = members
        .iter()
        .map(|idx| {
            if idx.is_empty() {
                (0.0, Vector::<D>::zeros(), 0.0)
            } else {
                body_stats(&initial, idx)
            }
        })
        .collect();
    let largest = (0..nbodies)
        .max_by(|&a, &b| stats[a].0.total_cmp(&stats[b].0).then(b.cmp(&a)))
        .ok_or_else(|| missing("bodies in the deck"))?;
    let sat = if D == 3 {
        satellite_target(scene)?
    } else {
        None
    };
    // The target: the satellite (no deck body is), else the heaviest body.
    let target = sat.is_none().then_some(largest);
    let v_t = match &sat {
        Some(s) => Vector::<D>::from_iterator(s.velocity.iter().copied()),
        None => stats[largest].1,
    };
    let ke = |b: usize| 0.5 * stats[b].0 * (stats[b].1 - v_t).norm_squared();
    let projectile = (0..nbodies)
        .filter(|&b| Some(b) != target && stats[b].0 > 0.0)
        .max_by(|&a, &b| ke(a).total_cmp(&ke(b)).then(b.cmp(&a)));
    let name = |b: usize| {
        scene
            .body_name(b)
            .map_or(format!("body{b}"), str::to_string)
    };
    let (extrusion, extrusion_source) = match (D, scene.extrusion()) {
        (3, _) => (1.0, "none (3D)".to_string()),
        (_, Some(e)) => (e, "deck [output] extrusion".to_string()),
        (_, None) => {
            let b = projectile.unwrap_or(largest);
            (
                stats[b].2,
                format!("largest extent of body {:?} (default)", name(b)),
            )
        }
    };
    let scale = extrusion.powi(3 - D as i32);
    let (m_p, speed) = projectile.map_or((0.0, 0.0), |b| {
        (stats[b].0 * scale, (stats[b].1 - v_t).norm())
    });
    let target_mass = sat.as_ref().map_or(stats[largest].0 * scale, |s| s.mass_kg);
    let collision = Collision::new(target_mass, m_p, speed);

    let damage = cloud.damage.as_deref();
    let rho0: Vec<f64> = cloud
        .material
        .iter()
        .map(|&k| scene.materials.get(k as usize).map_or(0.0, |m| m.rho0))
        .collect();
    let found = find_fragments(
        &cloud.x,
        &cloud.m,
        &cloud.rho,
        &rho0,
        damage,
        &opts.fragments,
    )
    .map_err(|source| AnalysisError::Fragments {
        file: file.to_path_buf(),
        source,
    })?;
    let settings = CatalogueSettings {
        extrusion_m: extrusion,
        min_particles: opts.min_particles,
        frame_velocity_m_s: v_t.iter().copied().collect(),
        material_names: scene.material_names.clone(),
    };
    let mut fragments = catalogue::catalogue(&cloud, &found.label, found.count, &settings);
    // Origins: a deck-laid particle's body, else matter woken from the satellite.
    let origin = |i: usize| match body_of.get(cloud.id[i] as usize) {
        Some(&b) if (b as usize) < nbodies => name(b as usize),
        _ => "satellite".to_string(),
    };
    for (f, idx) in fragments
        .iter_mut()
        .zip(catalogue::members(&found.label, found.count))
    {
        for i in idx {
            *f.origin_kg.entry(origin(i)).or_insert(0.0) += cloud.m[i] * scale;
        }
        f.origin = f
            .origin_kg
            .iter()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .map_or(String::new(), |(k, _)| k.clone());
    }
    if let Some(s) = &sat {
        let dir = file.parent().unwrap_or(Path::new("."));
        let v3 = nalgebra::Vector3::from_iterator(v_t.iter().copied());
        let frame3 = components(s, &rigid_record(dir), frame, file, v3, found.count as u32)?;
        fragments.extend(frame3);
    }
    let dists = distributions(&fragments, &collision, opts.parent);

    let mass_of = |f: &[&FragmentRecord]| f.iter().map(|x| x.mass_kg).sum::<f64>();
    let mean_dv =
        |f: &[&FragmentRecord]| f.iter().map(|x| x.mass_kg * x.dv_m_s).sum::<f64>() / mass_of(f);
    let mut all: Vec<&FragmentRecord> = fragments.iter().collect();
    all.sort_by(|a, b| b.mass_kg.total_cmp(&a.mass_kg));
    let total = mass_of(&all);
    let heaviest = all.first().map_or(0.0, |f| f.mass_kg);
    let target_name = match target {
        Some(b) => name(b),
        None => "satellite".to_string(),
    };
    let of_target = |f: &FragmentRecord| match f.kind {
        catalogue::FragmentKind::Component => f.mass_kg,
        _ => f.origin_kg.get(&target_name).copied().unwrap_or(0.0),
    };
    let in_catalogue: f64 = fragments.iter().map(of_target).sum();
    let largest_piece = fragments.iter().map(of_target).fold(0.0, f64::max);
    // The coarsest lattice's h: the bodies', and the satellite's at the bodies' h/Δx.
    let bodies = 0..scene.body_count();
    let h_over_dx = bodies
        .clone()
        .map(|b| scene.body_h(b) / scene.body_spacing(b))
        .fold(0.0, f64::max);
    let h_max = bodies
        .map(|b| scene.body_h(b))
        .chain(scene.satellite.as_ref().map(|s| s.wake.spacing * h_over_dx))
        .fold(0.0, f64::max);
    let resolved_lc = 2.0 * h_max;
    let claimed: Vec<&FragmentRecord> = fragments
        .iter()
        .filter(|f| !f.below_resolution && f.lc_m >= resolved_lc)
        .collect();
    let unresolved: Vec<&FragmentRecord> =
        fragments.iter().filter(|f| f.below_resolution).collect();
    let totals = Totals {
        particles: cloud.len(),
        particle_mass_kg: cloud.m.iter().sum::<f64>() * scale,
        fragment_mass_kg: total,
        fragments: found.count,
        resolved_fragments: found.count - unresolved.len(),
        unresolved_mass_kg: mass_of(&unresolved),
        largest_fragment_kg: heaviest,
        largest_fragment_fraction: heaviest / total,
        ejecta_mean_dv_m_s: mean_dv(&all[1.min(all.len())..]),
        mean_dv_m_s: mean_dv(&all),
        target_mass_kg: target_mass,
        target_in_catalogue_kg: in_catalogue,
        largest_target_piece_kg: largest_piece,
        largest_target_piece_fraction: largest_piece / target_mass,
        target_fragment_mass_fraction: (in_catalogue - largest_piece) / target_mass,
        resolved_lc_m: resolved_lc,
        count_above_resolved_lc: claimed.len(),
        target_count_above_resolved_lc: claimed
            .iter()
            .filter(|f| of_target(f) > 0.5 * f.mass_kg)
            .count(),
    };
    let mut notes = vec![
        "NASA SBM: Johnson et al. 2001 (Adv. Space Res. 28(9)), as in esa/NASA-breakup-model-cpp"
            .to_string(),
        "Particles below the density or damage gate are singletons, counted as unresolved fragments"
            .to_string(),
    ];
    if let Some(s) = &sat {
        notes.push(format!(
            "Target: satellite `{}` ({:.6} kg, URDF), rigid or not; its woken matter is origin \
             `satellite`; intact components (links on unbroken joints, kind `component`) are \
             catalogued with their links' mass less the patch particles woken from them",
            s.name, s.mass_kg
        ));
    }
    if D < 3 {
        notes.push(format!(
            "{D}D run: masses × extrusion^{} with extrusion {extrusion:.4e} m ({extrusion_source}); \
             fragments are prisms of that thickness, so counts are not those of a 3D breakup",
            3 - D
        ));
    }
    Ok(Report {
        settings: Settings {
            fragments: opts.fragments,
            min_particles: opts.min_particles,
            sbm_parent: opts.parent,
            distributions: "sizes, speeds and A/m: resolved fragments; ejecta angles: every fragment but the largest".into(),
        },
        event: Event {
            deck: scene.file.display().to_string(),
            dimension: D,
            time_s: frame.time,
            step: frame.step,
            extrusion_m: (D < 3).then_some(extrusion),
            extrusion_source,
            target: sat.as_ref().map_or(target_name.clone(), |s| s.name.clone()),
            projectile: projectile.map(name),
            target_velocity_m_s: v_t.iter().copied().collect(),
            sbm: SbmSummary::new(collision),
        },
        totals,
        notes,
        distributions: dists,
        fragments,
    })
}

/// Builds the report of the run in `dir` and writes `report.json`, `debris.csv` and (with
/// `opts.plots`) `plots/*.png` there.
pub fn write_report(dir: &Path, opts: &ReportOptions) -> Result<Report, AnalysisError> {
    let report = build_report(dir, opts)?;
    let path = dir.join("report.json");
    let json = serde_json::to_vec_pretty(&report).map_err(|e| crate::io::IoError::Invalid {
        path: path.clone(),
        reason: e.to_string(),
    })?;
    write_atomic(&path, &json)?;
    write_atomic(
        &dir.join("debris.csv"),
        catalogue::to_csv(&report.fragments).as_bytes(),
    )?;
    if opts.plots {
        let e = &report.event;
        let caption = format!(
            "{} at t = {:.3} µs; SBM collision: M = {:.3e} kg, EMR = {:.0} J/g ({}), v = {:.2} km/s",
            Path::new(&e.deck).file_name().map_or(e.deck.clone(), |f| f.to_string_lossy().into_owned()),
            e.time_s * 1e6,
            e.sbm.collision.mass_m_kg,
            e.sbm.collision.energy_to_mass_j_per_g,
            if e.sbm.collision.catastrophic { "catastrophic" } else { "non-catastrophic" },
            e.sbm.collision.speed_m_s / 1000.0,
        );
        plots::write_plots(&dir.join("plots"), &report.distributions, &caption)?;
    }
    Ok(report)
}
