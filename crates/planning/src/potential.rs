//! Potential fields (lecture 11): attractive and repulsive terms, local minima, escapes.
