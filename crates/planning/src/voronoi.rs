//! Voronoi retraction (lecture 11): the generalised Voronoi diagram of the obstacles as a roadmap.
