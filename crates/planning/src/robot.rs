//! Robots in a scene (lecture 12): collision checking of a URDF model with parry, sphere models, self-collision.
