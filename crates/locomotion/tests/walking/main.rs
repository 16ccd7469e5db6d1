//! Walking against outside references and the acceptance figures: the preview
//! controller's gains against scipy's Riccati solution (`tests/fixtures/preview_scipy.json`,
//! written by `cargo xtask oracle locomotion`) and against the Riccati recursion iterated to
//! convergence; the cart-table tracking a 10-step plan; the capture step and DCM feedback.
// The fixture's shape is fixed by its generator: a malformed file is a test failure.
#![allow(clippy::unwrap_used, clippy::print_stderr)]

mod capture;
mod motions;
mod no_alloc;
mod plan_tracking;
mod preview_gains;
#[cfg(feature = "sim")]
mod sim;
mod whole_body;

#[global_allocator]
static ALLOCATOR: linkwork_geometry::testing::CountingAllocator =
    linkwork_geometry::testing::CountingAllocator;
