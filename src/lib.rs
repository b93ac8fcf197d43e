//! # breakup
//!
//! Satellite breakup under hypervelocity impact. The SPH solver for fluids and solids, decks,
//! outputs, debris reports and verification; the rigid world and the URDF satellite, coupled to
//! SPH by the wake rule (a dormant satellite component becomes SPH where it is hit, attached to
//! its rigid remainder through boundary particles); the handover of debris both ways (isolated,
//! rigidly moving fragments freeze into rapier bodies and wake back into SPH before a fast
//! contact; rigid-only, event-driven time in between) with its conservation ledger.
//!
//! `docs/architecture.md` draws the data flow (deck → scene → simulation → driver → outputs,
//! snapshots → reports, matrix decks → sweeps), the module map with what each module owns and
//! knows nothing of, the three kinds of matter (active, frozen, dormant), freeze and wake, time
//! and the outputs of a run, as built; `tests/all/architecture.rs` checks its module map
//! against `src/`. In short:
//!
//! - [`units`]: "7 km/s", "0.5 cm", "20 us" → SI `f64`, dimension-checked.
//! - [`material`]: `Material` = density + EOS + optional strength; EOS models Mie–Grüneisen
//!   ([`material::eos::MieGruneisen`]), ideal gas, stiffened gas / Tait, Tillotson; strength
//!   models elastic, elastic–plastic (von Mises, linear hardening) and Johnson–Cook
//!   ([`material::strength`]); damage models Johnson–Cook failure strain and Grady–Kipp /
//!   Benz–Asphaug tensile fracture from seeded Weibull flaws ([`material::damage`]); the built-in library
//!   `data/materials.toml`, a source on every entry.
//! - [`geometry`]: shapes and axes, where a point lies in a shape, the particle lattice of a
//!   shape; used by [`deck`] and [`coupling`] alike.
//! - [`deck`]: the TOML schema (`decks/reference.toml` documents every key), errors naming file
//!   and key path, scene assembly (the scene's deck is read elsewhere through resolved
//!   accessors).
//! - [`sph`]: `Particles<D>` (structure of arrays; strength fields only when a material has
//!   strength), kernels with support 2h, the cell list (a sparse grid of occupied cells,
//!   particles sorted by cell, CSR neighbour lists in slot order, strips of cell layers;
//!   [`sph::neighbors`]) searched out to a skin and kept over steps as a Verlet list
//!   ([`sph::verlet`], skin 0.8 h, checkpointed; the solid loop filters its candidates itself,
//!   the gather loops take the exact list filtered from them), one evaluation per
//!   pair in the solid loop ([`sph::pairs`]: even then odd strips in parallel, the same bits on
//!   any number of threads), equations (6)–(8) of the MAGI paper with continuity and variable h, Monaghan–Gingold
//!   viscosity, the deviatoric stress with the Jaumann rate and radial return ([`sph::stress`]),
//!   the solid pair loops with the corrected kernel gradient (velocity gradient, momentum and energy),
//!   artificial stress and frictionless contact between bodies
//!   ([`sph::solid`]), tensile damage growth over the particles' flaws ([`sph::fracture`]), the
//!   time-step vote, the KDK integrator. Const generic dimension D ∈ {1,2,3}.
//! - [`sim`]: `Simulation<D>`, the SPH step as named stages; only what the scene needs runs (no
//!   strength pass without a solid, no summation pass with continuity density, no viscosity
//!   terms with α = β = 0, no h update with constant h), strength and damage as packages of
//!   that step with hooks at its stages ([`sim::physics`]); its scalar state for checkpoints; the
//!   packages of a step ([`sim::Package`]: prepare, vote, hooks before and after a step; the SPH
//!   matter's [`sim::Hydro`]) and the one stepper ([`sim::stepper`]) that asks every package
//!   for its vote and takes the smallest; the typed vote and limiter of a step ([`sim::Vote`],
//!   [`sim::Limiter`]: an SPH criterion or a rigid-only one).
//! - [`driver`]: [`driver::Run`], the one step loop (start or restore, advance to a time with
//!   an observer, write an output, checkpoint, finish with the summary), used by `breakup run`,
//!   `breakup sweep`, the validation comparators and the tests; checkpoints every output / wall
//!   interval, restart, SIGINT/SIGTERM; [`io`]: atomic writes, HDF5 snapshots (pure Rust) and checkpoints, the XDMF
//!   index for ParaView, `series.csv`, PNG frames (`breakup plot`), progress.
//! - [`coupling`]: fragments by friends-of-friends on the cell list (for the reports and the
//!   freeze rule); the wake rule ([`coupling::wake`]: parry contact prediction, wake
//!   speed Y/(ρ0 c0), lattice patch of the component within the wake radius, small components
//!   whole; another patch for an arrival far from a component's patches, none for a filled
//!   one), boundary particles that move with their body and return the SPH forces as its
//!   force and torque ([`coupling::boundary`], SPHinXsys' two one-way operations), and the
//!   rigid-side package of a step ([`coupling::RigidSide`]: it owns the rapier world with its
//!   rings and a `[satellite]`'s dormant components, [`coupling::Bodies`], and the frozen
//!   store; `rigid/…` rows in every snapshot, a `rigid_bodies` grid in the XDMF, box outlines
//!   in 3D frames). A patch's body keeps its full mass and inertia (the double count is
//!   reported); scenes without a
//!   satellite or a frozen fragment build no rigid world. The handover
//!   ([`coupling::rigid_side`], settings and records in [`coupling::handover`]): groups of particles isolated from other matter (within the
//!   look-ahead) and moving rigidly for a dwell time, or bound (not spreading), or in exact
//!   equilibrium (a target at rest: no dwell), freeze into rapier bodies
//!   ([`coupling::freeze`]: rigid least-squares fit, explicit mass properties, rounded
//!   convex-hull colliders split for non-convex clouds; [`coupling::frozen`]: particles in the
//!   body frame, every field), wake back on a predicted contact above the wake speed
//!   ([`coupling::toi`] for body pairs) — whole, or with `wake_radius` a patch about the
//!   contact whose refrozen rest holds it through rings of [`coupling::boundary`] particles —
//!   a quiet held patch (a holed satellite wall) freezes onto the bodies of its rings, welded
//!   to them, and with no active particle the rigid world steps alone,
//!   event to event; [`coupling::ledger`] sums mass, momenta and energies over every
//!   representation into `ledger.csv`. Checkpoints carry the rigid world, the frozen stores and
//!   the ledger (postcard), so restart stays bit-identical.
//! - [`analysis`]: the debris report of a run (fragment catalogue, N(>Lc), N(>m), Δv, A/m and
//!   angle distributions, PNG plots) and the NASA Standard Breakup Model on its own.
//! - [`sweep`]: component-matrix studies (`breakup sweep`): matrix decks over the component
//!   templates of `decks/components/` and any deck key, cases run in parallel (one thread each,
//!   rows bit-identical whatever the job count), resumable by the hash of each case's deck,
//!   one case at a time for job arrays, or under MPI (feature `mpi`); per-case perforation,
//!   hole, crater, ejecta and fragment metrics, `sweep.csv` / `sweep.json` and plots.
//! - [`rigid`]: the rapier world (bodies, colliders, breakable joints, momentum totals, 2D
//!   prisms; bodies on intact fixed joints welded into one rapier body, joint loads from
//!   Newton–Euler, `rigid::rigid_world::weld`) and the URDF satellite loader; `satellites/generic_satellite.urdf` is the paper's
//!   Figure 1 satellite.
//! - [`validate`]: exact solutions (Riemann, Noh, Sedov, Hugoniot) and the cases of
//!   `breakup validate`; [`cli`]: the command line.
//!
//! Units are SI in `f64` throughout; `h` is the smoothing length and every kernel vanishes at 2h.

// `!(x > 0.0)` is how this crate rejects NaN along with non-positive values (deck checks, the
// time-step floor): the negated comparison is deliberate.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod analysis;
pub mod cli;
pub mod coupling;
pub mod deck;
pub mod driver;
pub mod geometry;
pub mod io;
pub mod material;
pub mod rigid;
pub mod sim;
pub mod sph;
pub mod sweep;
pub mod units;
pub mod validate;
