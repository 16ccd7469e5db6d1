//! An RCS-style hierarchy of three loops at different periods driving a mobile robot through
//! waypoints (the notes' last part): the *mission* level (1 Hz) picks the next waypoint from
//! the world model, the *path* level (10 Hz) turns it into a heading and a speed, the *servo*
//! level (100 Hz) turns those into wheel commands; odometry feeds the world model bottom-up.
//!
//! Checks: every waypoint is visited in order, and the levels ran exactly 1 : 10 : 100.
#![allow(clippy::print_stdout)]

#[path = "support/world.rs"]
mod world;

use linkwork_control::Result;
use linkwork_control::rcs::{Hierarchy, Level};
use world::Robot;

/// The shared world model.
struct Model {
    /// Estimated pose (x m, y m, heading rad), from odometry.
    pose: [f64; 3],
    waypoints: Vec<[f64; 2]>,
    /// The waypoint being approached, and those reached with their times.
    next: usize,
    reached: Vec<(usize, f64)>,
}

/// 1 Hz: the next waypoint (x, y) as the subgoal; the goal is unused (the mission is the list).
struct Mission;

impl Level<Model> for Mission {
    fn name(&self) -> &str {
        "mission"
    }
    fn plan(
        &mut self,
        _: f64,
        _: f64,
        _: &[f64],
        world: &Model,
        subgoal: &mut [f64],
    ) -> Result<()> {
        let k = world.next.min(world.waypoints.len() - 1);
        subgoal.copy_from_slice(&world.waypoints[k]);
        Ok(())
    }
}

/// 10 Hz: heading to the waypoint and a speed that slows down near it. Senses arrival.
struct Path;

impl Level<Model> for Path {
    fn name(&self) -> &str {
        "path"
    }
    fn sense(&mut self, t: f64, world: &mut Model) {
        if let Some(w) = world.waypoints.get(world.next)
            && (w[0] - world.pose[0]).hypot(w[1] - world.pose[1]) < 0.15
        {
            world.reached.push((world.next, t));
            world.next += 1;
        }
    }
    fn plan(
        &mut self,
        _: f64,
        _: f64,
        goal: &[f64],
        world: &Model,
        subgoal: &mut [f64],
    ) -> Result<()> {
        let (dx, dy) = (goal[0] - world.pose[0], goal[1] - world.pose[1]);
        let done = world.next >= world.waypoints.len();
        subgoal[0] = dy.atan2(dx);
        subgoal[1] = if done { 0.0 } else { (0.8 * dx.hypot(dy)).clamp(0.1, 0.6) };
        Ok(())
    }
}

/// 100 Hz: a heading servo.
struct Servo;

impl Level<Model> for Servo {
    fn name(&self) -> &str {
        "servo"
    }
    fn plan(
        &mut self,
        _: f64,
        _: f64,
        goal: &[f64],
        world: &Model,
        command: &mut [f64],
    ) -> Result<()> {
        let error = (goal[0] - world.pose[2] + std::f64::consts::PI)
            .rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        // Turn first, then drive.
        command[0] = goal[1] * error.cos().max(0.0);
        command[1] = 4.0 * error;
        Ok(())
    }
}

fn main() -> std::result::Result<(), Box<dyn std::error::Error>> {
    let waypoints = vec![[2.0, 1.0], [3.0, 3.0], [1.0, 4.0], [0.5, 1.5]];
    let model =
        Model { pose: [0.5, 0.5, 0.0], waypoints: waypoints.clone(), next: 0, reached: Vec::new() };
    let mut rcs = Hierarchy::new(model, 0.01, 0)?
        .level(Box::new(Mission), 100, 2)?
        .level(Box::new(Path), 10, 2)?
        .level(Box::new(Servo), 1, 2)?;
    let mut robot = Robot { x: 0.5, y: 0.5, heading: 0.0, radius: 0.2 };
    for _ in 0..6000 {
        let [v, omega] = <[f64; 2]>::try_from(rcs.step(&[])?)?;
        robot.drive(v, omega, 0.01);
        rcs.world_mut().pose = [robot.x, robot.y, robot.heading];
    }
    let runs = [rcs.runs(0), rcs.runs(1), rcs.runs(2)].map(Option::unwrap_or_default);
    println!("RCS over 60 s: mission ran {} times, path {}, servo {}", runs[0], runs[1], runs[2]);
    for (k, t) in &rcs.world().reached {
        println!("  waypoint {k} {:?} reached at {t:.2} s", waypoints[*k]);
    }
    let order: Vec<usize> = rcs.world().reached.iter().map(|(k, _)| *k).collect();
    assert_eq!(order, [0, 1, 2, 3], "waypoints visited out of order or missed");
    assert_eq!(runs, [60, 600, 6000]);
    Ok(())
}
