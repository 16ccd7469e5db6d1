//! RRT and RRT* (lecture 12): the single tree, and its asymptotically optimal rewiring variant.
