mod conservation;
mod debris;
mod decks;
mod hdf5_readback;
mod neighbors;
mod runs;
mod validation;
mod xdmf;
