//! breakup: satellite breakup under hypervelocity impact (crate doc is rewritten as modules land).

pub mod cli;
pub mod deck;
pub mod driver;
pub mod io;
pub mod material;
pub mod sim;
pub mod sph;
pub mod units;
pub mod validate;
