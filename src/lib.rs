//! breakup: satellite breakup under hypervelocity impact (crate doc is rewritten as modules land).

pub mod io;
pub mod material;
pub mod units;
pub mod validate;
