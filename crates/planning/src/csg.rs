//! Constructive solid geometry (lecture 10): primitives combined by union, difference and intersection.
