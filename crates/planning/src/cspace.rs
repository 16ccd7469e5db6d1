//! Configuration-space maps (lecture 11): bitmaps of 2- and 3-DoF chains, rotation slices of a polygon robot in SE(2).
