//! # breakup
//!
//! Satellite breakup under hypervelocity impact. This crate is the SPH half of the design in
//! `../shared/DESIGN.md` plus the rigid world, as built so far (coupling, strength, reports and
//! sweeps are later issues and do not exist yet):
//!
//! ```text
//! decks/*.toml ──> deck::load ──> deck::Scene ──> sim::Simulation<D> ──step──> driver ──> io (snapshots.h5, summary.json)
//!                   (units, schema,   (materials,     (sph: particles, kernel,
//!                    DeckError)        lattices)        neighbours, equations, dt, KDK)
//! ```
//!
//! - [`units`]: "7 km/s", "0.5 cm", "20 us" → SI `f64`, dimension-checked.
//! - [`material`]: `Material` = density + EOS; EOS models Mie–Grüneisen
//!   ([`material::eos::mie_gruneisen`]), ideal gas, stiffened gas / Tait, Tillotson; the built-in
//!   library `data/materials.toml` with a source on every entry.
//! - [`deck`]: the TOML schema (`decks/reference.toml` documents every key), errors naming file
//!   and key path, shapes and particle lattices.
//! - [`sph`]: `Particles<D>` (structure of arrays), kernels with support 2h, the cell list
//!   (particles sorted by cell, CSR neighbour lists), equations (6)–(8) of the MAGI paper with
//!   continuity and variable h, Monaghan–Gingold viscosity, the time-step vote, the KDK
//!   integrator. Const generic dimension `D` ∈ {1, 2, 3}.
//! - [`sim`]: `Simulation<D>`, the step as named stages; only what the deck needs runs (no
//!   summation pass with continuity density, no viscosity terms with α = β = 0, no h update with
//!   constant h).
//! - [`rigid`]: the rapier world (bodies, colliders, breakable joints, momentum totals, 2D
//!   prisms) and the URDF satellite loader; `satellites/generic_satellite.urdf` is the paper's
//!   Figure 1 satellite. Not yet coupled to SPH (no waking or freezing).
//! - [`driver`]: a run from deck to outputs; [`io`]: atomic writes, HDF5 snapshots (pure Rust).
//! - [`validate`]: exact solutions (Riemann, Noh, Sedov, Hugoniot) and the cases of
//!   `breakup validate`; [`cli`]: the command line.
//!
//! Units are SI in `f64` throughout; `h` is the smoothing length and every kernel vanishes at 2h.

// `!(x > 0.0)` is how this crate rejects NaN along with non-positive values (deck checks, the
// time-step floor): the negated comparison is deliberate.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod cli;
pub mod deck;
pub mod driver;
pub mod io;
pub mod material;
pub mod rigid;
pub mod sim;
pub mod sph;
pub mod units;
pub mod validate;
