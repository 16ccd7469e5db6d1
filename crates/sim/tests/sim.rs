//! linkwork-sim's tests, in one binary (rapier is heavy to link): free motion against
//! linkwork-dynamics, the applied generalised forces against RNEA, contacts, drives, sensors,
//! determinism and the controllers of linkwork-control on the simulated hardware.
#![allow(missing_docs, clippy::unwrap_used, clippy::print_stdout)]

#[path = "sim/actuation.rs"]
mod actuation;
#[path = "sim/alloc.rs"]
mod alloc;
#[path = "sim/contacts.rs"]
mod contacts;
#[path = "sim/control.rs"]
mod control;
#[path = "sim/faults.rs"]
mod faults;
#[path = "sim/free_motion.rs"]
mod free_motion;
#[path = "sim/record.rs"]
mod record;
#[cfg(feature = "rerun")]
#[path = "sim/rerun_log.rs"]
mod rerun_log;

#[global_allocator]
static ALLOCATOR: linkwork_geometry::testing::CountingAllocator =
    linkwork_geometry::testing::CountingAllocator;
