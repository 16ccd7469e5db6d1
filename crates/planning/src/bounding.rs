//! Bounding volumes and hulls (lecture 10): AABB, OBB, 3-D convex hulls.
