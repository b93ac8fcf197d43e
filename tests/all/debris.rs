//! Debris characterisation: fragments (friends-of-friends) on synthetic clouds and against the
//! O(N²) oracle, the catalogue's masses, sizes and speeds, the NASA Standard Breakup Model
//! against numbers computed from its formulas (Johnson et al. 2001) and DebriSat (NASA NTRS
//! 20190033496), and `breakup report` on a coarse run of `decks/impact_2d.toml`.
use breakup::analysis::catalogue::{catalogue, CatalogueSettings, ParticleCloud};
use breakup::analysis::report::{write_report, ReportOptions};
use breakup::analysis::sbm::{self, Collision};
use breakup::coupling::{find_fragments, find_fragments_naive, FragmentOptions};
use breakup::io::snapshot::{read_snapshots, FieldData};
use breakup::sph::Vector;

/// SplitMix64: deterministic pseudo-random numbers in [0, 1).
struct Rng(u64);
impl Rng {
    fn f(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

const RHO: f64 = 2700.0;

/// Adds a lattice blob of spacing `dx`: the points `corner + dx k` for which `keep` holds.
fn blob<const D: usize>(
    cloud: &mut ParticleCloud<D>,
    corner: [f64; D],
    counts: [usize; D],
    dx: f64,
    v: [f64; D],
    material: u32,
    keep: impl Fn(&Vector<D>) -> bool,
) {
    let total: usize = counts.iter().product();
    for k in 0..total {
        let mut r = k;
        let mut x = Vector::<D>::zeros();
        for a in 0..D {
            x[a] = corner[a] + dx * (r % counts[a]) as f64;
            r /= counts[a];
        }
        if !keep(&x) {
            continue;
        }
        cloud.id.push(cloud.id.len() as u64);
        cloud.material.push(material);
        cloud.x.push(x);
        cloud.v.push(Vector::<D>::from_column_slice(&v));
        cloud.m.push(RHO * dx.powi(D as i32));
        cloud.rho.push(RHO);
        cloud.e.push(1000.0);
    }
}

fn settings<const D: usize>(extrusion: f64) -> CatalogueSettings {
    CatalogueSettings {
        extrusion_m: extrusion,
        min_particles: 5,
        frame_velocity_m_s: vec![0.0; D],
        material_names: vec!["al".into(), "steel".into()],
    }
}

#[test]
fn three_blobs_far_apart_give_their_count_masses_sizes_and_speeds_2d() {
    let dx = 1e-3;
    let mut c = ParticleCloud::<2>::default();
    // A 20 × 5 rectangle, a disc of radius 6 mm, a 3 × 3 square (below resolution? no: 9 ≥ 5).
    blob(&mut c, [0.0, 0.0], [20, 5], dx, [100.0, 0.0], 0, |_| true);
    let centre = Vector::<2>::new(0.1, 0.1);
    blob(&mut c, [0.09, 0.09], [21, 21], dx, [0.0, -300.0], 1, |x| {
        (x - centre).norm() <= 6e-3 + 1e-12
    });
    blob(&mut c, [-0.1, 0.05], [3, 3], dx, [-50.0, 50.0], 0, |_| true);
    // Two particles touching nothing.
    blob(&mut c, [0.2, -0.2], [1, 1], dx, [0.0, 0.0], 0, |_| true);
    blob(&mut c, [-0.2, -0.2], [1, 1], dx, [0.0, 0.0], 0, |_| true);
    let rho0 = vec![RHO; c.len()];
    let opt = FragmentOptions::default();
    let f = find_fragments(&c.x, &c.m, &c.rho, &rho0, None, &opt).unwrap();
    let disc = c.material.iter().filter(|&&k| k == 1).count();
    println!("fragments {} (disc of {disc} particles)", f.count);
    assert_eq!(f.count, 5);
    let cat = catalogue(&c, &f.label, f.count, &settings::<2>(0.01));
    let m1 = RHO * dx * dx * 0.01; // one particle's mass, kg, with a 1 cm extrusion
    let expected = [(disc, 0.1, 0.1), (100, 9.5e-3, 2e-3), (9, -0.099, 0.051)];
    for (rec, (n, cx, cy)) in cat.iter().zip(expected) {
        println!(
            "fragment {}: {} particles, m = {:.4e} kg, Lc = {:.4e} m, extents {:?}, |Δv| = {} m/s",
            rec.id, rec.particles, rec.mass_kg, rec.lc_m, rec.extents_m, rec.dv_m_s
        );
        assert_eq!(rec.particles, n);
        assert!((rec.mass_kg - n as f64 * m1).abs() < 1e-12 * rec.mass_kg);
        assert!((rec.centre_of_mass_m[0] - cx).abs() < 1e-9);
        assert!((rec.centre_of_mass_m[1] - cy).abs() < 1e-9);
    }
    // Disc: extents 2R + dx within one spacing; Lc = (2 (2R + dx) + 1 cm)/3.
    let lc_disc = (2.0 * 13e-3 + 0.01) / 3.0;
    assert!((cat[0].lc_m - lc_disc).abs() < dx, "{}", cat[0].lc_m);
    assert!((cat[0].dv_m_s - 300.0).abs() < 1e-9);
    assert!((cat[0].azimuth_deg + 90.0).abs() < 1e-9);
    let steel = cat[0].composition_kg.get("steel").copied().unwrap_or(0.0);
    assert!((steel - cat[0].mass_kg).abs() < 1e-12 * steel);
    assert_eq!(cat[0].composition_kg.len(), 1);
    // Rectangle: extents exactly 20 mm and 5 mm along its principal axes.
    assert!(
        (cat[1].extents_m[0] - 0.020).abs() < 1e-9,
        "{:?}",
        cat[1].extents_m
    );
    assert!((cat[1].extents_m[1] - 0.005).abs() < 1e-9);
    assert!((cat[1].lc_m - (0.020 + 0.005 + 0.01) / 3.0).abs() < 1e-9);
    assert!((cat[1].dv_m_s - 100.0).abs() < 1e-9);
    assert!((cat[2].dv_m_s - 50.0 * 2f64.sqrt()).abs() < 1e-9);
    assert!((cat[2].azimuth_deg - 135.0).abs() < 1e-9);
    // Singletons: below resolution, ties broken by smallest index.
    assert!(cat[3].below_resolution && cat[4].below_resolution && !cat[2].below_resolution);
    let last = c.len() - 1;
    assert_eq!(f.label[last], 4);
    assert_eq!(f.label[last - 1], 3);
}

#[test]
fn a_box_and_a_sphere_in_3d() {
    let dx = 1e-3;
    let mut c = ParticleCloud::<3>::default();
    blob(
        &mut c,
        [0.0; 3],
        [10, 6, 4],
        dx,
        [0.0, 0.0, 10.0],
        0,
        |_| true,
    );
    let centre = Vector::<3>::new(0.1, 0.0, 0.0);
    blob(
        &mut c,
        [0.094, -0.006, -0.006],
        [13, 13, 13],
        dx,
        [0.0; 3],
        0,
        |x| (x - centre).norm() <= 6e-3 + 1e-12,
    );
    let rho0 = vec![RHO; c.len()];
    let f = find_fragments(&c.x, &c.m, &c.rho, &rho0, None, &FragmentOptions::default()).unwrap();
    assert_eq!(f.count, 2);
    let cat = catalogue(&c, &f.label, f.count, &settings::<3>(1.0));
    let sphere = c.len() - 240;
    println!(
        "sphere: {} particles, Lc = {:.4e} m; box Lc = {:.4e} m",
        sphere, cat[0].lc_m, cat[1].lc_m
    );
    assert_eq!(cat[0].particles, sphere);
    assert!((cat[0].mass_kg - sphere as f64 * RHO * 1e-9).abs() < 1e-15);
    assert!((cat[0].lc_m - 13e-3).abs() < dx);
    assert!(
        (cat[1].lc_m - 20e-3 / 3.0).abs() < 1e-9,
        "{:?}",
        cat[1].extents_m
    );
    assert!((cat[1].elevation_deg - 90.0).abs() < 1e-9);
    assert!((cat[1].area_m2 - sbm::area(cat[1].lc_m)).abs() < 1e-18);
}

/// A random cloud with clumps, vapour (low density) and damaged particles.
fn random_cloud<const D: usize>(
    n: usize,
    seed: u64,
) -> (Vec<Vector<D>>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut r = Rng(seed);
    let centres: Vec<Vector<D>> = (0..6).map(|_| Vector::<D>::from_fn(|_, _| r.f())).collect();
    let mut x = Vec::new();
    let (mut m, mut rho, mut dmg) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..n {
        let c = centres[i % centres.len()];
        x.push(c + Vector::<D>::from_fn(|_, _| 0.15 * (r.f() - 0.5)));
        // Spacings around the clumps' mean lattice distance: near the percolation threshold.
        let mean = 0.15 / ((n / centres.len()) as f64).powf(1.0 / D as f64);
        let s = mean * (0.3 + 0.9 * r.f());
        let density = if r.f() < 0.1 { 50.0 } else { 1000.0 };
        rho.push(density);
        m.push(1000.0 * s.powi(D as i32));
        dmg.push(if r.f() < 0.1 { 1.0 } else { 0.3 * r.f() });
    }
    (x, m, rho, dmg)
}

fn compare<const D: usize>(n: usize, seed: u64) {
    let (x, m, rho, dmg) = random_cloud::<D>(n, seed);
    let rho0 = vec![1000.0; n];
    let opt = FragmentOptions::default();
    for damage in [None, Some(dmg.as_slice())] {
        let naive = find_fragments_naive(&x, &m, &rho, &rho0, damage, &opt).unwrap();
        let pool = |t| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap()
        };
        let one = pool(1).install(|| find_fragments(&x, &m, &rho, &rho0, damage, &opt).unwrap());
        let two = pool(2).install(|| find_fragments(&x, &m, &rho, &rho0, damage, &opt).unwrap());
        let multi = naive
            .label
            .iter()
            .filter(|&&l| naive.label.iter().filter(|&&k| k == l).count() > 1)
            .count();
        println!(
            "{D}D, {n} particles, damage {}: {} fragments ({multi} particles in multi-particle ones)",
            damage.is_some(),
            naive.count
        );
        assert!(naive.count > 6 && naive.count < n, "a trivial partition");
        assert_eq!(one, naive);
        assert_eq!(two, naive);
    }
}

#[test]
fn clustering_equals_the_naive_oracle_on_random_clouds() {
    compare::<1>(300, 1);
    compare::<2>(1500, 2);
    compare::<3>(2000, 3);
}

#[test]
fn bad_input_is_an_error() {
    let x = vec![Vector::<2>::zeros(); 3];
    let v = vec![1.0; 3];
    let bad = FragmentOptions {
        link_factor: -1.0,
        ..FragmentOptions::default()
    };
    assert!(find_fragments(&x, &v, &v, &v, None, &bad).is_err());
    assert!(find_fragments(&x, &v, &v[..2], &v, None, &FragmentOptions::default()).is_err());
    let nan = vec![f64::NAN; 3];
    let f = find_fragments(&x, &nan, &v, &v, None, &FragmentOptions::default()).unwrap();
    assert_eq!(f.count, 3);
}

fn close(what: &str, got: f64, want: f64) {
    let rel = (got - want).abs() / want;
    println!("{what}: {got:.1} vs reference {want} (rel {rel:.2e})");
    assert!(rel < 1e-3, "{what}: {got} vs {want}");
}

#[test]
fn sbm_matches_the_reference_samples() {
    // Catastrophic collision, M = 1000 kg: N(>Lc) = 0.1 M^0.75 Lc^-1.71 (Johnson et al. 2001).
    let c = Collision::new(999.0, 1.0, 10_000.0);
    assert!(c.catastrophic && (c.mass_m_kg - 1000.0).abs() < 1e-9);
    close("N(>10 cm), 1000 kg", c.n_greater(0.1), 912.0);
    close("N(>1 cm), 1000 kg", c.n_greater(0.01), 46774.0);
    close("N(>1 mm), 1000 kg", c.n_greater(0.001), 2398833.0);
    // Explosion with S = 1: N(>Lc) = 6 S Lc^-1.6.
    close("explosion N(>10 cm)", sbm::n_explosion(1.0, 0.1), 238.9);
    close("explosion N(>1 cm)", sbm::n_explosion(1.0, 0.01), 9509.0);
    close("explosion N(>1 mm)", sbm::n_explosion(1.0, 0.001), 378574.0);
    // DebriSat (NASA NTRS 20190033496; 56 kg target, 570 g at 6.8 km/s): M = 56.57 kg
    // ⇒ N(Lc ≥ 2 mm) ≈ 85051, EMR ≈ 235 J/g.
    let d = Collision::new(56.0, 0.570, 6800.0);
    println!("DebriSat EMR {:.1} J/g", d.energy_to_mass_j_per_g);
    assert!(d.catastrophic && (d.energy_to_mass_j_per_g - 235.0).abs() < 1.0);
    close("DebriSat N(>2 mm)", d.n_greater(0.002), 85051.0);
    // Non-catastrophic: M = m_p v[km/s]².
    let n = Collision::new(1000.0, 0.01, 1000.0);
    assert!(!n.catastrophic && (n.mass_m_kg - 0.01).abs() < 1e-12);
    // A/m densities integrate to one.
    for lc in [1e-3, 0.05, 0.09, 0.5] {
        let dchi = 1e-3;
        let total: f64 = (0..8000)
            .map(|k| sbm::am_pdf(sbm::ParentKind::Spacecraft, lc, -5.0 + k as f64 * dchi) * dchi)
            .sum();
        assert!((total - 1.0).abs() < 1e-3, "Lc {lc}: {total}");
    }
}

#[test]
fn sbm_command_prints_json() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_breakup"))
        .args([
            "sbm",
            "--target-mass",
            "56 kg",
            "--projectile-mass",
            "570 g",
            "--speed",
            "6.8 km/s",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["catastrophic"], serde_json::Value::Bool(true));
    for key in [
        "energy_to_mass_j_per_g",
        "n_gt_1mm",
        "n_gt_1cm",
        "n_gt_10cm",
    ] {
        assert!(j[key].as_f64().is_some(), "no `{key}`");
    }
    let bad = std::process::Command::new(env!("CARGO_BIN_EXE_breakup"))
        .args([
            "sbm",
            "--target-mass",
            "56 m",
            "--projectile-mass",
            "1 g",
            "--speed",
            "1 km/s",
        ])
        .output()
        .unwrap();
    assert!(!bad.status.success());
}

#[test]
fn report_of_a_coarse_impact_2d_run_covers_all_its_mass() {
    let dir = std::env::temp_dir().join(format!("breakup-debris-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = std::path::Path::new("decks/impact_2d.toml");
    let mut value =
        breakup::deck::parse_value(path, include_str!("../../decks/impact_2d.toml")).unwrap();
    for key in ["bodies[0].spacing", "bodies[1].spacing"] {
        breakup::deck::set_key(&mut value, key, toml::Value::from("0.5 mm")).unwrap();
    }
    let deck = dir.join("impact_2d_coarse.toml");
    std::fs::write(&deck, toml::to_string(&value).unwrap()).unwrap();
    let out = dir.join("run");
    let opts = breakup::driver::RunOptions {
        out_dir: Some(out.clone()),
        write_outputs: true,
        progress: false,
        ..Default::default()
    };
    breakup::driver::run_deck(&deck, &opts).unwrap();
    let report = write_report(&out, &ReportOptions::default()).unwrap();
    for file in [
        "report.json",
        "debris.csv",
        "plots/debris_nlc.png",
        "plots/debris_angle.png",
    ] {
        assert!(out.join(file).is_file(), "no {file}");
    }
    let t = &report.totals;
    println!(
        "t = {:.2e} s: {} fragments, {} resolved, largest {:.4e} kg ({:.1} %), ejecta mean |Δv| {:.0} m/s, mass {:.6e} vs {:.6e} kg, extrusion {:?} ({})",
        report.event.time_s,
        t.fragments,
        t.resolved_fragments,
        t.largest_fragment_kg,
        100.0 * t.largest_fragment_fraction,
        t.ejecta_mean_dv_m_s,
        t.fragment_mass_kg,
        t.particle_mass_kg,
        report.event.extrusion_m,
        report.event.extrusion_source
    );
    assert!((t.fragment_mass_kg - t.particle_mass_kg).abs() <= 1e-12 * t.particle_mass_kg);
    assert_eq!(report.event.target, "plate");
    assert_eq!(report.event.projectile.as_deref(), Some("projectile"));
    assert!((report.event.sbm.collision.speed_m_s - 7000.0).abs() < 1e-6);
    // The extrusion defaults to the projectile's diameter (6 mm within a spacing).
    assert!((report.event.extrusion_m.unwrap() - 6e-3).abs() <= 5e-4);
    // Every snapshot holds the fragment ids, and the last one's are the report's.
    let snap = read_snapshots(&out.join("snapshots.h5")).unwrap();
    for f in &snap.frames {
        assert!(matches!(f.field("fragment"), Some(FieldData::U32(v)) if v.len() == t.particles));
    }
    let Some(FieldData::U32(stored)) = snap.frames.last().unwrap().field("fragment") else {
        panic!("no fragment field");
    };
    let per_fragment = stored.iter().filter(|&&l| l == 0).count();
    assert_eq!(per_fragment, report.fragments[0].particles);
    std::fs::remove_dir_all(&dir).ok();
}
