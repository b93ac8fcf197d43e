//! [`RigidWorld::save`] and [`RigidWorld::restore`]: the whole state of a rigid world as bytes,
//! for checkpoints, such that a restored world steps bit for bit like the one saved.
//!
//! **What is saved.** Everything the next step reads: the options, the integration parameters,
//! rapier's sets (bodies with poses, velocities, forces and mass properties; colliders with
//! shapes; impulse joints with their last impulses; multibody joints; soft bodies), the island
//! manager, the broad phase's BVH, the narrow phase's contact graph (manifolds with the
//! warm-start impulses of the contacts), the CCD solver, our body and joint tables (thresholds,
//! broken joints as `handle: None`), time and step count. They go through rapier's own serde
//! support (`serde-serialize`, glam's math types included) into [postcard].
//!
//! **What is rebuilt.** The physics pipeline (rapier: "only workspace data"), the event channels
//! (drained at the end of every step, so empty between steps), the pair filter (stateless) and
//! the name index (from the body table). rapier's `serde(skip)` fields come back empty or
//! default: they are per-step workspaces, or memos whose absence only forces a recomputation
//! from the saved state (the joint selection, the CCD fixed-target cache). The continued run's
//! bit identity with an uninterrupted one is asserted by `restored_world_steps_bit_identically`
//! (contacts, a breakable fixed joint, a revolute joint, a retired body).
//!
//! **Layout.** [`MAGIC`], the format version (u32 LE), the payload length (u64 LE), its CRC-32
//! (u32 LE) and the postcard payload. Bytes that are not such a blob, of another
//! version, truncated or corrupt give [`RigidError::Unreadable`], never a panic. The CRC is
//! what makes corrupt bytes an error: a payload forged with a matching header may decode (the
//! restore still does not panic, and checks our tables' references into rapier's sets), but
//! rapier trusts its own structures and may panic when such a world steps.

use super::{BodyEntry, JointEntry, RigidWorld};
use crate::rigid::{BodyId, RigidError, RigidOptions};
use rapier3d_f64::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::sync::mpsc::channel;

/// First bytes of a saved rigid world.
pub const MAGIC: &[u8; 8] = b"BRKRIGID";

/// The version of the saved layout this build writes and reads. A change of rapier's or our
/// serialised structures (a dependency update) is a new version: blobs are not portable across
/// builds that serialise differently, and the restore refuses them instead of misreading them.
/// Version 3: joints carry their response time and filtered load.
pub const VERSION: u32 = 3;

const HEADER: usize = 8 + 4 + 8 + 4;

/// The saved state, borrowed from a world.
#[derive(Serialize)]
struct StateRef<'a> {
    options: &'a RigidOptions,
    params: &'a IntegrationParameters,
    islands: &'a IslandManager,
    broad_phase: &'a DefaultBroadPhase,
    narrow_phase: &'a NarrowPhase,
    bodies: &'a RigidBodySet,
    colliders: &'a ColliderSet,
    impulse_joints: &'a ImpulseJointSet,
    multibody_joints: &'a MultibodyJointSet,
    soft_bodies: &'a SoftBodySet,
    ccd: &'a CCDSolver,
    entries: &'a [BodyEntry],
    joints: &'a [JointEntry],
    time: f64,
    steps: u64,
}

/// The saved state, owned (the fields of [`StateRef`] in the same order).
#[derive(Deserialize)]
struct State {
    options: RigidOptions,
    params: IntegrationParameters,
    islands: IslandManager,
    broad_phase: DefaultBroadPhase,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
    entries: Vec<BodyEntry>,
    joints: Vec<JointEntry>,
    time: f64,
    steps: u64,
}

/// CRC-32 of the payload: detects corrupt bytes before they are decoded (so that garbage
/// cannot decode into a world whose next step misbehaves).
fn checksum(bytes: &[u8]) -> u32 {
    crc32fast::hash(bytes)
}

fn unreadable(why: impl Into<String>) -> RigidError {
    RigidError::Unreadable(why.into())
}

impl RigidWorld {
    /// The saved state, borrowed.
    fn state_ref(&self) -> StateRef<'_> {
        StateRef {
            options: &self.options,
            params: &self.params,
            islands: &self.islands,
            broad_phase: &self.broad_phase,
            narrow_phase: &self.narrow_phase,
            bodies: &self.bodies,
            colliders: &self.colliders,
            impulse_joints: &self.impulse_joints,
            multibody_joints: &self.multibody_joints,
            soft_bodies: &self.soft_bodies,
            ccd: &self.ccd,
            entries: &self.entries,
            joints: &self.joints,
            time: self.time,
            steps: self.steps,
        }
    }

    /// The whole state of the world as bytes, for a checkpoint: [`restore`](Self::restore)
    /// gives a world whose steps are bit-identical to this one's. Call it between steps.
    pub fn save(&self) -> Result<Vec<u8>, RigidError> {
        let state = self.state_ref();
        let mut out = Vec::with_capacity(HEADER + 1024);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&VERSION.to_le_bytes());
        out.extend_from_slice(&[0; 12]);
        let mut out =
            postcard::to_extend(&state, out).map_err(|e| RigidError::Unsaveable(e.to_string()))?;
        let len = (out.len() - HEADER) as u64;
        let sum = checksum(&out[HEADER..]);
        out[12..20].copy_from_slice(&len.to_le_bytes());
        out[20..24].copy_from_slice(&sum.to_le_bytes());
        Ok(out)
    }

    /// A world from bytes written by [`save`](Self::save) (of a build with the same
    /// [`VERSION`]). The pipeline, event channels and name index are rebuilt; see the module
    /// doc for why the continued run is bit-identical.
    pub fn restore(bytes: &[u8]) -> Result<RigidWorld, RigidError> {
        if bytes.len() < HEADER || &bytes[..8] != MAGIC {
            return Err(unreadable("not a saved rigid world (no header)"));
        }
        let word = |a: usize, b: usize| {
            bytes[a..b]
                .iter()
                .rev()
                .fold(0u64, |x, &y| x << 8 | u64::from(y))
        };
        let version = word(8, 12);
        if version != u64::from(VERSION) {
            return Err(unreadable(format!(
                "format version {version}, but this build reads version {VERSION}"
            )));
        }
        let payload = &bytes[HEADER..];
        if word(12, 20) != payload.len() as u64 {
            return Err(unreadable(format!(
                "{} bytes of state, the header says {} (truncated?)",
                payload.len(),
                word(12, 20)
            )));
        }
        if word(20, 24) != u64::from(checksum(payload)) {
            return Err(unreadable("checksum mismatch (corrupt bytes)"));
        }
        let (s, rest): (State, _) =
            postcard::take_from_bytes(payload).map_err(|e| unreadable(e.to_string()))?;
        if !rest.is_empty() {
            return Err(unreadable(format!("{} bytes after the state", rest.len())));
        }
        check(&s)?;
        let by_name: BTreeMap<String, BodyId> = s
            .entries
            .iter()
            .enumerate()
            .map(|(k, e)| (e.name.clone(), BodyId(k)))
            .collect();
        if by_name.len() != s.entries.len() {
            return Err(unreadable("two bodies with one name"));
        }
        let (cs, collision_recv) = channel();
        let (fs, force_recv) = channel();
        let (ts, _) = channel();
        Ok(RigidWorld {
            options: s.options,
            params: s.params,
            pipeline: PhysicsPipeline::new(),
            islands: s.islands,
            broad_phase: s.broad_phase,
            narrow_phase: s.narrow_phase,
            bodies: s.bodies,
            colliders: s.colliders,
            impulse_joints: s.impulse_joints,
            multibody_joints: s.multibody_joints,
            soft_bodies: s.soft_bodies,
            ccd: s.ccd,
            collector: ChannelEventCollector::new(cs, fs, ts),
            collision_recv,
            force_recv,
            entries: s.entries,
            by_name,
            joints: s.joints,
            time: s.time,
            steps: s.steps,
        })
    }
}

/// The cross references the wrapper indexes without checking: every body entry's rapier body,
/// carrier (a root) and colliders, every joint's bodies and rapier joint exist.
fn check(s: &State) -> Result<(), RigidError> {
    let n = s.entries.len();
    for e in &s.entries {
        if s.bodies.get(e.handle).is_none() {
            return Err(unreadable(format!("body `{}` has no rapier body", e.name)));
        }
        if e.carrier >= n || s.entries[e.carrier].carrier != e.carrier {
            return Err(unreadable(format!("body `{}` has no weld root", e.name)));
        }
        if e.colliders.len() != e.collider_poses.len()
            || e.colliders.iter().any(|&c| s.colliders.get(c).is_none())
        {
            return Err(unreadable(format!(
                "body `{}` has a missing collider",
                e.name
            )));
        }
    }
    for j in &s.joints {
        let (a, b) = j.bodies;
        if a.0 >= s.entries.len() || b.0 >= s.entries.len() {
            return Err(unreadable(format!(
                "joint `{}` names a missing body",
                j.name
            )));
        }
        let carriers_ok = j.carriers.0 < n && j.carriers.1 < n;
        if j.handle
            .is_some_and(|h| s.impulse_joints.get(h).is_none() || !carriers_ok)
        {
            return Err(unreadable(format!(
                "joint `{}` has no rapier joint",
                j.name
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
