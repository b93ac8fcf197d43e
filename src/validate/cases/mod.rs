//! The verification cases of `breakup validate`, one file each.

mod elastic_plastic_piston;
mod flyer_plate;
pub mod handover;
pub mod magi;
pub mod microsat;
mod noh;
pub mod oscillating_plate;
pub mod rigid;
pub mod rubber_rings;
pub mod satellite_wall;
mod sedov;
mod sod;
mod spall;
mod taylor_bar;
mod taylor_bar_jc;

use super::{Case, Row};
use crate::sim::Simulation;

/// Every case, in run order.
pub fn all() -> Vec<Case> {
    vec![
        Case {
            name: "sod",
            about: "1D Sod shock tube against the exact Riemann solution",
            run: sod::run,
        },
        Case {
            name: "noh",
            about: "1D planar Noh implosion against the exact solution",
            run: noh::run,
        },
        Case {
            name: "sedov",
            about: "2D cylindrical Sedov-Taylor blast: shock radius against the similarity solution",
            run: sedov::run,
        },
        Case {
            name: "flyer_plate",
            about: "1D symmetric plate impacts (Al 2024 at 1 and 6.7 km/s, Ta at 1 km/s) against Rankine-Hugoniot",
            run: flyer_plate::run,
        },
        Case {
            name: "elastic_plastic_piston",
            about: "1D elastic-plastic piston against LANL ExactPack (precursor, plastic wave, plastic stress)",
            run: elastic_plastic_piston::run,
        },
        Case {
            name: "spall",
            about: "1D basalt plate-impact spall with Grady-Kipp damage: spalled thickness against acoustic theory",
            run: spall::run,
        },
        Case {
            name: "oscillating_plate",
            about: "2D elastic cantilever plate (Gray et al. 2001): period against thin-plate theory",
            run: oscillating_plate::run,
        },
        Case {
            name: "rubber_rings",
            about: "2D colliding elastic rings (Gray et al. 2001): bounce whole with artificial stress",
            run: rubber_rings::run,
        },
        Case {
            name: "taylor_bar",
            about: "3D copper Taylor bar at 227 m/s: final length against the bilinear-copper reference",
            run: taylor_bar::run,
        },
        Case {
            name: "taylor_bar_2d",
            about: "2D plane-strain steel Taylor bar of PySPH's examples at 200 m/s: final length reported",
            run: taylor_bar::run_2d,
        },
        Case {
            name: "taylor_bar_jc",
            about: "3D copper Taylor bar at 227 m/s with Johnson-Cook softening, T* from e and from Taylor-Quinney plastic work: length, foot, peak T",
            run: taylor_bar_jc::run_3d,
        },
        Case {
            name: "taylor_bar_jc_2d",
            about: "2D plane-strain copper Taylor bar with Johnson-Cook softening, T* from e and from Taylor-Quinney plastic work: length, foot, peak T",
            run: taylor_bar_jc::run_2d,
        },
        Case {
            name: "magi_figure3",
            about: "MAGI Figure 3: Ta cube through an Al frame at 60 deg; opening, splash, debris towards the second arm",
            run: magi::figure3,
        },
        Case {
            name: "magi_figure3_h13",
            about: "MAGI Figure 3 at h = 1.3 dx: the same checks",
            run: magi::figure3_h13,
        },
        Case {
            name: "magi_figure4",
            about: "MAGI Figure 4: Ta cube into an Al A-frame; debris reaches and moves the upper panel before 30 us",
            run: magi::figure4,
        },
        Case {
            name: "magi_figure5",
            about: "MAGI Figure 5: CCl4-filled steel pellet through three plates; Al perforated, plug of the thick plate, with and without damage",
            run: magi::figure5,
        },
        Case {
            name: "magi_figure5_ensemble",
            about: "MAGI Figure 5's plug over 7 runs differing in where steps land, with and without damage: the fraction of runs with a plug (full level only)",
            run: magi::figure5_ensemble,
        },
        Case {
            name: "magi_figure6",
            about: "MAGI Figure 6: water-filled Al tank at 7 km/s; shock at the rear wall, projectile deceleration",
            run: magi::figure6,
        },
        Case {
            name: "handover_two_plates",
            about: "2D Al disc at 7 km/s through a bumper, rear plate 50 cm behind: hybrid (debris frozen in flight) against all-SPH",
            run: handover::two_plates,
        },
        Case {
            name: "handover_figure4",
            about: "MAGI Figure 4 A-frame run hybrid beside all-SPH: upper panel set moving, SPH particle-steps saved",
            run: handover::figure4,
        },
        Case {
            name: "microsat_low_velocity",
            about: "15 cm, 800 g microsatellite struck by 40 g of Al at 1.5 km/s (Hanada & Liou 2008): run to the final debris field, fragmentation, mass and count against the test",
            run: microsat::low_velocity,
        },
        Case {
            name: "microsat_hypervelocity",
            about: "the same microsatellite struck by 4 g of Al at 4.4 km/s (Hanada & Liou 2008): the same comparisons",
            run: microsat::hypervelocity,
        },
        Case {
            name: "rigid",
            about: "rigid world: generic satellite tumbling conserves P and L; fixed joint breaks at its threshold; a sphere at 7 km/s wakes a patch of the satellite's wall (hole vs free plate, momentum to the bus)",
            run: rigid::run,
        },
    ]
}

/// A row of a case's table from a finished run.
pub(crate) struct RowBuilder<'a, const D: usize> {
    pub case: &'static str,
    pub resolution: String,
    pub sim: &'a Simulation<D>,
    pub wall_s: f64,
}

impl<const D: usize> RowBuilder<'_, D> {
    /// A row for `metric` whose `value` passes when `pass` holds (the tolerance is reported).
    pub fn row(&self, metric: &str, value: f64, tolerance: f64, pass: bool) -> Row {
        Row {
            case: self.case.into(),
            resolution: self.resolution.clone(),
            metric: metric.into(),
            value,
            tolerance,
            pass: pass && value.is_finite(),
            wall_s: self.wall_s,
            particles: self.sim.particles.len(),
            steps: self.sim.step,
        }
    }
}

/// Moving (non-fixed) particle slots sorted by their first coordinate.
pub(crate) fn sorted_by_x<const D: usize>(sim: &Simulation<D>) -> Vec<usize> {
    let p = &sim.particles;
    let mut idx: Vec<usize> = (0..p.len()).filter(|&i| !p.fixed[i]).collect();
    idx.sort_by(|&a, &b| p.x[a][0].total_cmp(&p.x[b][0]));
    idx
}
