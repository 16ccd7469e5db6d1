//! linkwork-dynamics' integration tests, one binary (one link step, and one build per feature
//! set in `cargo xtask ci`): against Pinocchio's fixtures, finite differences, properties of the
//! equations of motion, Lagrange's equations, the batched kernels and hostile inputs. The
//! allocation test stays its own binary (it installs a counting global allocator).
#![allow(missing_docs, clippy::unwrap_used)]

mod bad_input;
mod batch;
mod common;
mod derivatives;
mod lagrange;
mod pinocchio;
mod properties;
