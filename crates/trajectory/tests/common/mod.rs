//! Helpers shared by the integration tests (and the bench, by path). Each test binary uses one of
//! the fixtures, so the other's reader is unused there.

#[allow(dead_code)]
pub(crate) mod ruckig_cases;
#[allow(dead_code)]
pub(crate) mod toppra_cases;
