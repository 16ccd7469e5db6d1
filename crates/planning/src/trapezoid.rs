//! Exact trapezoidal (vertical) and cylindrical decomposition of polygonal worlds (lecture 11).
