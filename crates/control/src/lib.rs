#![doc = include_str!("../README.md")]
#![warn(missing_docs)]

pub mod actuator;
pub mod adaptive;
pub mod cartesian;
pub mod cmac;
mod error;
pub mod fuzzy;
pub mod hybrid;
pub mod identification;
mod instrumented;
pub mod interface;
pub mod joint_space;
mod joints;
pub mod lifecycle;
mod manager;
mod mock;
pub mod motor;
pub mod pid;
mod plant;
pub mod rcs;
pub mod sensor;
pub mod subsumption;
mod system;
mod trajectory_controller;

pub use actuator::{ActuatorChain, Drive};
pub use adaptive::{Adaptation, AdaptiveController};
pub use cartesian::{CartesianController, CartesianMethod, Damping, JointOutput};
pub use error::{Error, Result};
pub use hybrid::{HybridController, HybridGains, WRENCH_INTERFACES};
pub use identification::{BaseParameters, Identification, Identified, JointTerms};
pub use instrumented::Instrumented;
pub use interface::{CURRENT, EFFORT, Handle, InterfaceSet, POSITION, VELOCITY, interface_name};
pub use joint_space::{JointController, JointGains, JointLaw};
pub use lifecycle::{LifecycleState, Transition};
pub use manager::{Controller, ControllerId, ControllerManager, TickReport, Watchdog};
pub use mock::MockSystem;
pub use motor::DcMotor;
pub use pid::{AntiWindup, Pid, PidGains};
pub use plant::{ContactPlane, DynamicsSystem, Integrator};
pub use sensor::{
    AbsoluteEncoder, IncrementalEncoder, Resolver, SensorChain, Tachometer, VelocityEstimator,
};
pub use system::{Hardware, System};
pub use trajectory_controller::{Tolerances, TrajectoryController};
