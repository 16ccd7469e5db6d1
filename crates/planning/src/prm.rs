//! Probabilistic roadmaps (lecture 12): uniform, multi-level, Gaussian and bridge-test sampling, lazy PRM.
