//! URDF in and out.
//!
//! Reading goes in passes, so that every finding is reported with its place: the text is read
//! into a located element tree (well-formed XML, line numbers, xacro detection); the elements are
//! checked (required elements and attributes, numbers that parse and are finite, known joint
//! types) and the tree is cleaned of what warnings drop (a repeated element after the first, a
//! shape that cannot be used); urdf-rs reads the cleaned tree; the description's meaning is
//! reviewed (one root, no cycles, existing links, limits, axes, masses and inertias, mimics); the
//! compiled model is checked for joints that move no inertia. Every finding is an error (the
//! file cannot describe a robot: [`Error::Invalid`](crate::Error::Invalid) lists them all) or a
//! [`Warning`](crate::Warning) returned with the model ([`Loaded::warnings`]); with
//! [`UrdfOptions::strict`] warnings are errors. Mesh paths are resolved with our own search roots
//! ([`UrdfOptions::package_roots`]); a missing mesh is a warning. The decisions, measured against
//! Pinocchio, are the table in the crate documentation.

mod read;
mod resolve;
mod schema;
mod write;
mod xml;

pub use crate::model::Loaded;
pub use read::{
    Report, UrdfOptions, check_urdf_file, check_urdf_str, read_urdf_file, read_urdf_str,
    read_urdf_str_at,
};
pub use write::{write_urdf, write_urdf_description};
