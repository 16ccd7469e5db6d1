#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod capture;
pub mod cop;
pub mod dcm;
pub mod error;
pub mod footsteps;
pub mod keyframes;
pub mod lipm;
pub mod pattern;
pub mod pendulum;
pub mod preview;
pub mod riccati;
#[cfg(feature = "sim")]
pub mod sim_walk;
pub mod support;
pub mod walker;
pub mod wbik;
pub mod zmp;

pub use capture::CaptureRegion;
pub use cop::{center_of_pressure, center_of_pressure_of_wrench};
pub use dcm::{DcmFeedback, DcmReference, DcmSample};
pub use error::{Error, Result};
pub use footsteps::{FootstepPlan, GaitParams, Side, StepCommand};
pub use keyframes::{Keyframe, KeyframeMotion};
pub use lipm::{G, Lipm, State, State2};
pub use pattern::WalkingPattern;
pub use preview::{PreviewController, PreviewGains, PreviewParams};
pub use support::{Foot, SupportPolygon, static_margin, zmp_margin};
pub use walker::{
    Anchor, BipedConfig, Playback, Walker, multibody_zmp, play_back, play_back_targets, refine,
};
pub use wbik::{Priority, WholeBodyIk, WholeBodyOptions, WholeBodyTargets};
pub use zmp::zmp;
