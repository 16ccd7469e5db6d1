//! URDF in and out.
//!
//! Reading goes in three passes, so that every problem is reported with its place: the text is
//! read into a located element tree (well-formed XML, line numbers, xacro detection), the
//! elements are checked (required elements and attributes, numbers that parse and are finite,
//! known joint types), then urdf-rs reads the values and [`Model`](crate::Model)'s validation
//! checks their meaning (one root, no cycles, existing links, limits, axes, inertias, mimics).
//! Mesh paths are resolved with our own search roots ([`UrdfOptions::package_roots`]); a missing
//! mesh is a warning, not an error.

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
