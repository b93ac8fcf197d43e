mod conservation;
mod decks;
mod hdf5_readback;
mod neighbors;
mod rigid;
mod runs;
mod validation;
