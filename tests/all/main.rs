mod hdf5_readback;
