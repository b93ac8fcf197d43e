//! `checkpoint.h5`: the whole state of a run, so that `breakup run DECK --restart FILE`
//! continues bit for bit.
//!
//! Layout: the snapshot layout of [`super::snapshot`] with one group `/output/000000` holding
//! every particle field in slot order (not only the physical ones: derivatives, sound speed,
//! time-step votes, strength fields), plus datasets `state_f64` = [time, last_dt, first_dt,
//! boundary_work, vote_dt], `state_u64` = [format_version, deck_hash, step, vote_particle,
//! vote_material, vote_criterion], `dt_counts` (one per criterion, in `Criterion::ALL` order),
//! `eta`, `verlet_x0` and `verlet_h0` (the positions and smoothing lengths of the Verlet list's
//! last build, [`crate::sph::verlet`]), `driver_json` (the driver's own state as UTF-8 bytes, one per u32) and, for a scene
//! with rigid bodies, `rigid_world` (u8: the opaque bytes of
//! [`RigidWorld::save`](crate::rigid::RigidWorld::save)). f64 values are stored as they are, so
//! a round trip is exact.
//!
//! Integrity (format version 2): the root attribute `format_version`, a checksum on every
//! dataset ([`super::integrity`]) verified on reading, and the range and consistency checks of
//! [`super::checkpoint_check`]; a file cut short is reported as truncated.

use super::snapshot::{encode_file_versioned, read_snapshots_verified, FieldData, Frame};
use super::{atomic::write_atomic, IoError};
use crate::material::damage::FlawSet;
use crate::sim::SimState;
use crate::sph::particles::{Particles, Vector};
use crate::sph::stress::{Matrix, StressFields};
use crate::sph::timestep::{Criterion, DtVote};
use std::path::Path;

/// The checkpoint format this build writes and reads.
/// (1: before checksums; 2: a checksum per dataset and the root attribute `format_version`.)
pub const FORMAT_VERSION: u64 = 2;

/// FNV-1a 64-bit hash of the deck text: a restart refuses a checkpoint of another deck.
pub fn deck_hash(text: &str) -> u64 {
    super::integrity::fnv1a64(text.as_bytes())
}

/// A checkpoint read back.
#[derive(Clone, Debug)]
pub struct Checkpoint<const D: usize> {
    /// The particles, every field, in slot order.
    pub particles: Particles<D>,
    /// The simulation's scalar state.
    pub state: SimState,
    /// Hash of the deck text the run started from.
    pub deck_hash: u64,
    /// The driver's own state (JSON).
    pub driver_json: String,
    /// The saved rigid world ([`RigidWorld::save`](crate::rigid::RigidWorld::save)), if the
    /// run has one: opaque bytes for [`RigidWorld::restore`](crate::rigid::RigidWorld::restore).
    pub rigid: Option<Vec<u8>>,
}

fn vectors<const D: usize>(v: &[Vector<D>]) -> FieldData {
    FieldData::F64 {
        data: v
            .iter()
            .flat_map(|x| x.iter().copied().collect::<Vec<_>>())
            .collect(),
        shape: vec![v.len(), D],
    }
}

fn matrices<const D: usize>(v: &[Matrix<D>]) -> FieldData {
    FieldData::F64 {
        data: v
            .iter()
            .flat_map(|m| m.iter().copied().collect::<Vec<_>>())
            .collect(),
        shape: vec![v.len(), D, D],
    }
}

/// Writes `checkpoint.h5` atomically; `rigid` is the saved rigid world of a run that has one
/// (stored as the u8 dataset `rigid_world`, read back as [`Checkpoint::rigid`]).
pub fn write_checkpoint<const D: usize>(
    path: &Path,
    deck: &str,
    deck_hash: u64,
    p: &Particles<D>,
    state: &SimState,
    driver_json: &str,
    rigid: Option<&[u8]>,
) -> Result<(), IoError> {
    let s = |v: &[f64]| FieldData::scalar(v.to_vec());
    let mut f: Vec<(String, FieldData)> = vec![
        ("id".into(), FieldData::U64(p.id.clone())),
        ("material".into(), FieldData::U32(p.material.clone())),
        ("body".into(), FieldData::U32(p.body.clone())),
        (
            "fixed".into(),
            FieldData::U32(p.fixed.iter().map(|&b| b as u32).collect()),
        ),
        ("x".into(), vectors(&p.x)),
        ("v".into(), vectors(&p.v)),
        ("m".into(), s(&p.m)),
        ("rho".into(), s(&p.rho)),
        ("e".into(), s(&p.e)),
        ("h".into(), s(&p.h)),
        ("p".into(), s(&p.p)),
        ("c".into(), s(&p.c)),
        ("dvdt".into(), vectors(&p.dvdt)),
        ("dedt".into(), s(&p.dedt)),
        ("drhodt".into(), s(&p.drhodt)),
        ("dhdt".into(), s(&p.dhdt)),
        ("mu_max".into(), s(&p.mu_max)),
        ("vrel_max".into(), s(&p.vrel_max)),
    ];
    if let Some(st) = &p.stress {
        f.push(("s".into(), matrices(&st.s)));
        f.push(("dsdt".into(), matrices(&st.dsdt)));
        f.push(("grad_v".into(), matrices(&st.grad_v)));
        f.push(("eps_p".into(), s(&st.eps_p)));
        f.push(("eps_dot".into(), s(&st.eps_dot)));
        f.push(("spacing".into(), s(&st.spacing)));
        f.push(("damage".into(), s(&st.damage)));
        f.push(("plastic_work".into(), s(&st.plastic_work)));
        if let Some(fl) = &st.flaws {
            f.push(("flaw_count".into(), FieldData::U32(fl.count.clone())));
            f.push(("flaw_eps_min".into(), s(&fl.eps_min)));
            f.push(("flaw_eps_max".into(), s(&fl.eps_max)));
        }
    }
    let v = &state.next_vote;
    let crit = Criterion::ALL
        .iter()
        .position(|c| *c == v.criterion)
        .unwrap_or(0) as u64;
    f.push((
        "state_f64".into(),
        FieldData::scalar(vec![
            state.time,
            state.last_dt,
            state.first_dt,
            state.boundary_work,
            v.dt,
        ]),
    ));
    f.push((
        "state_u64".into(),
        FieldData::U64(vec![
            FORMAT_VERSION,
            deck_hash,
            state.step,
            v.particle,
            u64::from(v.material),
            crit,
        ]),
    ));
    f.push((
        "dt_counts".into(),
        FieldData::U64(
            Criterion::ALL
                .iter()
                .map(|c| *state.dt_counts.get(c).unwrap_or(&0))
                .collect(),
        ),
    ));
    if !state.eta.is_empty() {
        f.push(("eta".into(), s(&state.eta)));
    }
    if !state.alpha.is_empty() {
        f.push(("visc_alpha".into(), s(&state.alpha)));
    }
    if !state.kick_rates.e0.is_empty() {
        f.push(("compat_e0".into(), s(&state.kick_rates.e0)));
        f.push(("compat_e1".into(), s(&state.kick_rates.e1)));
    }
    if !state.verlet_h0.is_empty() {
        f.push(("verlet_x0".into(), s(&state.verlet_x0)));
        f.push(("verlet_h0".into(), s(&state.verlet_h0)));
    }
    f.push((
        "driver_json".into(),
        FieldData::U32(driver_json.bytes().map(u32::from).collect()),
    ));
    if let Some(bytes) = rigid {
        f.push(("rigid_world".into(), FieldData::U8(bytes.to_vec())));
    }
    let frame = Frame {
        time: state.time,
        step: state.step,
        fields: f,
    };
    let bytes = encode_file_versioned(path, D, deck, &[frame], Some(FORMAT_VERSION))?;
    write_atomic(path, &bytes)
}

fn bad(path: &Path, reason: impl Into<String>) -> IoError {
    IoError::Read {
        path: path.to_path_buf(),
        reason: reason.into(),
    }
}

/// Reads a checkpoint written by [`write_checkpoint`] in dimension D, checking its format
/// version, the checksum of every dataset and the range and consistency of its values.
pub fn read_checkpoint<const D: usize>(path: &Path) -> Result<Checkpoint<D>, IoError> {
    let file = read_snapshots_verified(path)?;
    match file.format_version {
        Some(FORMAT_VERSION) => {}
        Some(v) => {
            return Err(bad(
                path,
                format!("checkpoint format version {v} is not the version {FORMAT_VERSION} this breakup reads"),
            ))
        }
        None => {
            return Err(bad(
                path,
                format!("no root attribute `format_version`: not a breakup checkpoint of format {FORMAT_VERSION} (format 1 had no checksums)"),
            ))
        }
    }
    if file.dimension != D {
        return Err(bad(
            path,
            format!("a {}D checkpoint, but the deck is {D}D", file.dimension),
        ));
    }
    let frame = file
        .frames
        .into_iter()
        .next()
        .ok_or_else(|| bad(path, "no state group: not a breakup checkpoint"))?;
    let (group_time, group_step) = (frame.time, frame.step);
    let mut r = Reader::<D> {
        path,
        frame: &frame,
        n: 0,
    };
    let state_u = r.u64s("state_u64")?;
    if state_u.len() != 6 {
        return Err(bad(path, "`state_u64` has the wrong length"));
    }
    if state_u[0] != FORMAT_VERSION {
        return Err(bad(
            path,
            format!(
                "checkpoint format version {} is not the version {FORMAT_VERSION} this breakup reads",
                state_u[0]
            ),
        ));
    }
    let ids = r.u64s("id")?;
    r.n = ids.len();
    let particles = r.particles(ids)?;
    let state = r.state(&state_u)?;
    let bytes: Vec<u8> = r
        .u32s("driver_json")?
        .into_iter()
        .map(|b| b as u8)
        .collect();
    let driver_json =
        String::from_utf8(bytes).map_err(|_| bad(path, "driver state is not UTF-8"))?;
    let rigid = match frame.field("rigid_world") {
        None => None,
        Some(FieldData::U8(v)) => Some(v.clone()),
        Some(_) => return Err(bad(path, "`rigid_world` is not u8")),
    };
    let ck = Checkpoint {
        particles,
        state,
        deck_hash: state_u[1],
        driver_json,
        rigid,
    };
    super::checkpoint_check::check(path, &ck, group_time, group_step)?;
    Ok(ck)
}

/// The datasets of a checkpoint's state group, read by name and type, each sized against
/// the `n` particles (an error names the file and the dataset).
struct Reader<'a, const D: usize> {
    path: &'a Path,
    frame: &'a Frame,
    n: usize,
}

impl<const D: usize> Reader<'_, D> {
    fn get(&self, name: &str) -> Result<&FieldData, IoError> {
        self.frame.field(name).ok_or_else(|| {
            bad(
                self.path,
                format!("no dataset `{name}`: not a breakup checkpoint"),
            )
        })
    }

    fn has(&self, name: &str) -> bool {
        self.frame.field(name).is_some()
    }

    fn u64s(&self, name: &str) -> Result<Vec<u64>, IoError> {
        match self.get(name)? {
            FieldData::U64(v) => Ok(v.clone()),
            _ => Err(bad(self.path, format!("`{name}` is not u64"))),
        }
    }

    fn u32s(&self, name: &str) -> Result<Vec<u32>, IoError> {
        match self.get(name)? {
            FieldData::U32(v) => Ok(v.clone()),
            _ => Err(bad(self.path, format!("`{name}` is not u32"))),
        }
    }

    fn f64s(&self, name: &str) -> Result<Vec<f64>, IoError> {
        match self.get(name)? {
            FieldData::F64 { data, .. } => Ok(data.clone()),
            _ => Err(bad(self.path, format!("`{name}` is not f64"))),
        }
    }

    /// An f64 dataset of any length that older checkpoints may lack (then empty).
    fn f64s_or_empty(&self, name: &str) -> Result<Vec<f64>, IoError> {
        if self.has(name) {
            self.f64s(name)
        } else {
            Ok(Vec::new())
        }
    }

    /// `len` values of `name`, else an error naming it.
    fn sized<T>(&self, name: &str, v: Vec<T>, len: usize) -> Result<Vec<T>, IoError> {
        if v.len() == len {
            Ok(v)
        } else {
            Err(bad(self.path, format!("`{name}` has the wrong size")))
        }
    }

    /// One f64 per particle.
    fn sc(&self, name: &str) -> Result<Vec<f64>, IoError> {
        self.sized(name, self.f64s(name)?, self.n)
    }

    /// One D-vector per particle.
    fn vecs(&self, name: &str) -> Result<Vec<Vector<D>>, IoError> {
        let d = self.sized(name, self.f64s(name)?, self.n * D)?;
        Ok(d.chunks(D).map(Vector::<D>::from_column_slice).collect())
    }

    /// One D×D matrix per particle (column-major).
    fn mats(&self, name: &str) -> Result<Vec<Matrix<D>>, IoError> {
        let d = self.sized(name, self.f64s(name)?, self.n * D * D)?;
        Ok(d.chunks(D * D)
            .map(Matrix::<D>::from_column_slice)
            .collect())
    }

    /// The strength fields, present when the run has strength.
    fn stress(&self) -> Result<Option<StressFields<D>>, IoError> {
        if !self.has("s") {
            return Ok(None);
        }
        let n = self.n;
        Ok(Some(StressFields {
            s: self.mats("s")?,
            dsdt: self.mats("dsdt")?,
            s_half: vec![Matrix::<D>::zeros(); n],
            eps_p: self.sc("eps_p")?,
            eps_dot: self.sc("eps_dot")?,
            grad_v: self.mats("grad_v")?,
            spacing: self.sc("spacing")?,
            damage: self.sc("damage")?,
            // Checkpoints written before W_p existed have none: zeros.
            plastic_work: if self.has("plastic_work") {
                self.sc("plastic_work")?
            } else {
                vec![0.0; n]
            },
            flaws: if self.has("flaw_count") {
                Some(FlawSet {
                    count: self.sized("flaw_count", self.u32s("flaw_count")?, n)?,
                    eps_min: self.sc("flaw_eps_min")?,
                    eps_max: self.sc("flaw_eps_max")?,
                })
            } else {
                None
            },
        }))
    }

    /// The particles, their ids read already.
    fn particles(&self, ids: Vec<u64>) -> Result<Particles<D>, IoError> {
        let stress = self.stress()?;
        let (material, body) = (self.u32s("material")?, self.u32s("body")?);
        let fixed = self.u32s("fixed")?;
        if let Some(i) = fixed.iter().position(|&b| b > 1) {
            return Err(bad(
                self.path,
                format!("`fixed` entry {i} = {}: expected 0 or 1", fixed[i]),
            ));
        }
        let particles = Particles {
            id: ids,
            material,
            body,
            fixed: fixed.into_iter().map(|b| b != 0).collect(),
            x: self.vecs("x")?,
            v: self.vecs("v")?,
            m: self.sc("m")?,
            rho: self.sc("rho")?,
            e: self.sc("e")?,
            h: self.sc("h")?,
            p: self.sc("p")?,
            c: self.sc("c")?,
            dvdt: self.vecs("dvdt")?,
            dedt: self.sc("dedt")?,
            drhodt: self.sc("drhodt")?,
            dhdt: self.sc("dhdt")?,
            mu_max: self.sc("mu_max")?,
            vrel_max: self.sc("vrel_max")?,
            stress,
        };
        let n = self.n;
        if particles.material.len() != n || particles.body.len() != n || particles.fixed.len() != n
        {
            return Err(bad(self.path, "particle fields of different lengths"));
        }
        Ok(particles)
    }

    /// The solver state: clock, step, last vote, limiter counts and the optional per-particle
    /// integrator fields (η, α, compatible-energy rates, Verlet reference positions).
    fn state(&self, state_u: &[u64]) -> Result<SimState, IoError> {
        let path = self.path;
        let sf = self.f64s("state_f64")?;
        if sf.len() != 5 {
            return Err(bad(path, "`state_f64` has the wrong length"));
        }
        let counts = self.u64s("dt_counts")?;
        if counts.len() != Criterion::ALL.len() {
            return Err(bad(
                path,
                format!(
                    "`dt_counts` has {} entries, expected one per criterion ({})",
                    counts.len(),
                    Criterion::ALL.len()
                ),
            ));
        }
        let dt_counts = Criterion::ALL
            .iter()
            .zip(counts)
            .filter(|(_, k)| *k > 0)
            .map(|(c, k)| (*c, k))
            .collect();
        let criterion = *Criterion::ALL
            .get(state_u[5] as usize)
            .ok_or_else(|| bad(path, "unknown time-step criterion"))?;
        Ok(SimState {
            time: sf[0],
            step: state_u[2],
            last_dt: sf[1],
            first_dt: sf[2],
            boundary_work: sf[3],
            next_vote: DtVote {
                dt: sf[4],
                criterion,
                particle: state_u[3],
                material: state_u[4] as u32,
            },
            dt_counts,
            eta: self.f64s_or_empty("eta")?,
            alpha: self.f64s_or_empty("visc_alpha")?,
            kick_rates: crate::sph::compatible::KickRates {
                e0: self.f64s_or_empty("compat_e0")?,
                e1: self.f64s_or_empty("compat_e1")?,
            },
            verlet_x0: self.f64s_or_empty("verlet_x0")?,
            verlet_h0: self.f64s_or_empty("verlet_h0")?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rigid::{BodyDesc, BodyKind, ColliderDesc, RigidOptions, RigidWorld};
    use crate::sph::particles::NewParticle;
    use nalgebra::{Isometry3, Matrix3, Point3, Vector3};
    use rapier3d_f64::prelude::SharedShape;

    fn particles() -> Particles<2> {
        let mut p = Particles::<2>::default();
        for k in 0..5 {
            p.push(NewParticle {
                material: 0,
                body: 1,
                fixed: k == 0,
                x: Vector::<2>::new(0.1 * k as f64, 0.0),
                v: Vector::<2>::new(1.0, -0.5),
                m: 1e-3,
                rho: 2700.0,
                e: 1e3,
                h: 0.2,
            });
        }
        p
    }

    fn state() -> SimState {
        SimState {
            time: 1.25e-6,
            step: 17,
            last_dt: 1e-8,
            first_dt: 1e-9,
            boundary_work: 0.5,
            next_vote: DtVote::unlimited(Criterion::Cfl),
            dt_counts: [(Criterion::Cfl, 17)].into_iter().collect(),
            eta: Vec::new(),
            alpha: Vec::new(),
            kick_rates: Default::default(),
            verlet_x0: Vec::new(),
            verlet_h0: Vec::new(),
        }
    }

    /// A small rigid world, stepped so that its state is not the initial one.
    fn world() -> RigidWorld {
        let mut w = RigidWorld::new(RigidOptions::default());
        for k in 0..3 {
            w.add_body(BodyDesc {
                name: format!("b{k}"),
                kind: BodyKind::Dynamic,
                pose: Isometry3::translation(0.15 * k as f64, 0.0, 0.0),
                linvel: Vector3::new(1.0 - k as f64, 0.0, 0.0),
                angvel: Vector3::new(0.0, 0.0, 1.0),
                mass: 1.0,
                local_com: Point3::origin(),
                inertia: Matrix3::identity() * (1.0 / 150.0),
                colliders: vec![ColliderDesc::new(
                    SharedShape::cuboid(0.1, 0.1, 0.1),
                    Isometry3::identity(),
                )],
                assembly: 0,
            })
            .unwrap();
        }
        for _ in 0..10 {
            w.step(1e-3);
        }
        w
    }

    #[test]
    fn rigid_world_blob_round_trips() {
        let dir = std::env::temp_dir().join(format!("breakup-ck-rigid-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("checkpoint.h5");
        let (p, s) = (particles(), state());
        // Every byte value, then a real saved world.
        let all: Vec<u8> = (0..=255u8).cycle().take(1000).collect();
        let w = world();
        let saved = w.save().unwrap();
        for blob in [
            Some(all.as_slice()),
            Some(saved.as_slice()),
            Some(&[][..]),
            None,
        ] {
            write_checkpoint(&path, "deck.toml", 42, &p, &s, "{}", blob).unwrap();
            let ck = read_checkpoint::<2>(&path).unwrap();
            assert_eq!(ck.rigid.as_deref(), blob);
            assert_eq!(ck.particles, p);
            assert_eq!(ck.state, s);
            assert_eq!((ck.deck_hash, ck.driver_json.as_str()), (42, "{}"));
        }
        write_checkpoint(&path, "deck.toml", 42, &p, &s, "{}", Some(&saved)).unwrap();
        let back = read_checkpoint::<2>(&path).unwrap().rigid.unwrap();
        let mut r = RigidWorld::restore(&back).unwrap();
        let mut w = w;
        let (a, b) = (w.step(1e-3), r.step(1e-3));
        assert_eq!(a.collisions.len(), b.collisions.len());
        for k in 0..3 {
            let id = w.body_id(&format!("b{k}")).unwrap();
            assert_eq!(w.pose(id), r.pose(id));
            assert_eq!(w.velocity(id), r.velocity(id));
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}
