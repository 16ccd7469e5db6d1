//! Voxel grids and sweeps / extrusions (lecture 10).
