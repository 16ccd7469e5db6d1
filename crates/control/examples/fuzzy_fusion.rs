//! The notes' hierarchical fuzzy control of a robot: a local-collision-avoidance (LCA) rule
//! base on five proximity sensors (SL85, SL45, SLR0, SR45, SR85: left 85°, left 45°, ahead,
//! right 45°, right 85°), a subgoal-approach (SA) rule base on the goal's bearing and distance,
//! and a situation rule base whose priority `K` blends them:
//! `Speed = Speed_LCA · K + Speed_SA · (1 − K)`, `Steer = Steer_LCA · K + Steer_SA · (1 − K)`.
//! The first LCA rule is the notes' own: "if the leftmost proximity sensor detects an obstacle
//! which is near and the other sensors detect no obstacle at all, then steer halfway to the
//! right at low speed".
//!
//! Checks: the robot drives round an obstacle in its way to the goal without touching it, and
//! `K` rises near the obstacle and falls in the open.
#![allow(clippy::print_stdout)]

#[path = "support/world.rs"]
mod world;

use linkwork_control::fuzzy::{Membership, RuleBase, Variable, blend};
use world::{Disc, Robot, World};

/// Proximity readings in [0, 1] (1: touching, 0: nothing within range).
fn proximity(name: &str) -> Result<Variable, linkwork_control::Error> {
    Variable::new(name, 0.0, 1.0)?
        .term("VL", Membership::Trapezoid(0.0, 0.0, 0.1, 0.3))?
        .term("M", Membership::Triangle(0.1, 0.4, 0.7))?
        .term("HIGH", Membership::Trapezoid(0.4, 0.7, 1.0, 1.0))
}

/// Speed (m/s).
fn speed() -> Result<Variable, linkwork_control::Error> {
    Variable::new("Speed", 0.0, 0.6)?
        .term("ZERO", Membership::Triangle(0.0, 0.0, 0.1))?
        .term("LOW", Membership::Triangle(0.0, 0.15, 0.3))?
        .term("HIGH", Membership::Trapezoid(0.25, 0.5, 0.6, 0.6))
}

/// Steering (rad/s, positive: to the right, as the notes' PM "halfway to the right").
fn steer() -> Result<Variable, linkwork_control::Error> {
    Variable::new("Steer", -1.5, 1.5)?
        .term("NB", Membership::Trapezoid(-1.5, -1.5, -1.2, -0.6))?
        .term("NM", Membership::Triangle(-1.2, -0.6, 0.0))?
        .term("Z", Membership::Triangle(-0.4, 0.0, 0.4))?
        .term("PM", Membership::Triangle(0.0, 0.6, 1.2))?
        .term("PB", Membership::Trapezoid(0.6, 1.2, 1.5, 1.5))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let sensors = ["SL85", "SL45", "SLR0", "SR45", "SR85"];
    let angles = [85f64, 45.0, 0.0, -45.0, -85.0].map(f64::to_radians);
    let inputs = sensors.iter().map(|s| proximity(s)).collect::<Result<Vec<_>, _>>()?;
    let mut lca = RuleBase::new("LCA", inputs, vec![speed()?, steer()?])?
        .rule("IF (SL85 IS HIGH) AND (SL45 IS VL) AND (SLR0 IS VL) AND (SR45 IS VL) AND (SR85 IS VL) THEN (Speed IS LOW) AND (Steer IS PM)")?
        .rule("IF (SR85 IS HIGH) AND (SL85 IS VL) AND (SL45 IS VL) AND (SLR0 IS VL) AND (SR45 IS VL) THEN (Speed IS LOW) AND (Steer IS NM)")?
        .rule("IF (SL45 IS HIGH) AND (SR45 IS NOT HIGH) THEN (Speed IS LOW) AND (Steer IS PB)")?
        .rule("IF (SR45 IS HIGH) AND (SL45 IS NOT HIGH) THEN (Speed IS LOW) AND (Steer IS NB)")?
        .rule("IF (SL45 IS M) AND (SR45 IS VL) THEN (Speed IS LOW) AND (Steer IS PM)")?
        .rule("IF (SR45 IS M) AND (SL45 IS VL) THEN (Speed IS LOW) AND (Steer IS NM)")?
        .rule("IF (SLR0 IS HIGH) AND (SL45 IS NOT HIGH) THEN (Speed IS ZERO) AND (Steer IS NB)")?
        .rule("IF (SLR0 IS HIGH) AND (SL45 IS HIGH) THEN (Speed IS ZERO) AND (Steer IS PB)")?
        .rule("IF (SLR0 IS M) AND (SL45 IS VL) THEN (Speed IS LOW) AND (Steer IS NM)")?
        .rule("IF (SLR0 IS M) AND (SL45 IS NOT VL) THEN (Speed IS LOW) AND (Steer IS PM)")?
        .rule("IF (SL45 IS VL) AND (SLR0 IS VL) AND (SR45 IS VL) THEN (Speed IS HIGH) AND (Steer IS Z)")?;
    let bearing = Variable::new("Bearing", -3.2, 3.2)?
        .term("LEFT", Membership::Trapezoid(-3.2, -3.2, -0.8, -0.1))?
        .term("AHEAD", Membership::Triangle(-0.3, 0.0, 0.3))?
        .term("RIGHT", Membership::Trapezoid(0.1, 0.8, 3.2, 3.2))?;
    let goal_distance = Variable::new("Distance", 0.0, 10.0)?
        .term("NEAR", Membership::Trapezoid(0.0, 0.0, 0.3, 1.0))?
        .term("FAR", Membership::Trapezoid(0.3, 1.0, 10.0, 10.0))?;
    let mut sa = RuleBase::new("SA", vec![bearing, goal_distance], vec![speed()?, steer()?])?
        .rule("IF Bearing IS LEFT THEN Steer IS NB AND Speed IS LOW")?
        .rule("IF Bearing IS RIGHT THEN Steer IS PB AND Speed IS LOW")?
        .rule("IF Bearing IS AHEAD AND Distance IS FAR THEN Steer IS Z AND Speed IS HIGH")?
        .rule("IF Bearing IS AHEAD AND Distance IS NEAR THEN Steer IS Z AND Speed IS LOW")?;
    let nearest = Variable::new("Nearest", 0.0, 1.0)?
        .term("VL", Membership::Trapezoid(0.0, 0.0, 0.15, 0.35))?
        .term("M", Membership::Triangle(0.15, 0.4, 0.65))?
        .term("HIGH", Membership::Trapezoid(0.45, 0.7, 1.0, 1.0))?;
    let k_var = Variable::new("K", 0.0, 1.0)?
        .term("LOW", Membership::Triangle(0.0, 0.0, 0.4))?
        .term("MED", Membership::Triangle(0.2, 0.5, 0.8))?
        .term("HIGH", Membership::Triangle(0.6, 1.0, 1.0))?;
    let mut situation = RuleBase::new("situation", vec![nearest], vec![k_var])?
        .rule("IF Nearest IS VL THEN K IS LOW")?
        .rule("IF Nearest IS M THEN K IS MED")?
        .rule("IF Nearest IS HIGH THEN K IS HIGH")?;

    let world = World { size: 8.0, discs: vec![Disc { x: 4.0, y: 4.1, r: 0.7 }] };
    let goal = (7.0, 4.0);
    let mut robot = Robot { x: 1.0, y: 4.0, heading: 0.0, radius: 0.2 };
    let range = 1.5;
    let dt = 0.02;
    let (mut min_clearance, mut k_max, mut k_open, mut reached) =
        (f64::INFINITY, 0.0f64, 1.0f64, None);
    let (mut lca_out, mut sa_out, mut k, mut fused) = ([0.0; 2], [0.0; 2], [0.0], [0.0; 2]);
    let mut prox = [0.0; 5];
    for step in 0..3000 {
        let t = step as f64 * dt;
        for (p, a) in prox.iter_mut().zip(angles) {
            let d =
                world.ray(robot.x, robot.y, robot.heading + a, range + robot.radius) - robot.radius;
            *p = (1.0 - d / range).clamp(0.0, 1.0);
        }
        let (gx, gy) = (goal.0 - robot.x, goal.1 - robot.y);
        let distance = gx.hypot(gy);
        if distance < 0.2 {
            reached = Some(t);
            break;
        }
        // Bearing: positive when the goal is to the right, as Steer.
        let bearing = -((gy.atan2(gx) - robot.heading + std::f64::consts::PI)
            .rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI);
        lca.evaluate(&prox, &mut lca_out)?;
        sa.evaluate(&[bearing, distance], &mut sa_out)?;
        situation.evaluate(&[prox.iter().copied().fold(0.0, f64::max)], &mut k)?;
        blend(&lca_out, &sa_out, k[0], &mut fused)?;
        k_max = k_max.max(k[0]);
        if robot.x > 6.0 {
            k_open = k_open.min(k[0]);
        }
        robot.drive(fused[0], -fused[1], dt);
        min_clearance = min_clearance.min(world.clearance(&robot));
    }
    let reached = reached.ok_or("the robot did not reach the goal within 60 s")?;
    println!(
        "fuzzy behaviour fusion: goal reached in {reached:.2} s, closest approach to the obstacle \
         {min_clearance:.3} m; K up to {k_max:.2} beside the obstacle, {k_open:.2} in the open"
    );
    assert!(min_clearance > 0.0, "the robot touched the obstacle");
    assert!(k_max > 0.6 && k_open < 0.3, "K {k_max} near, {k_open} in the open");
    Ok(())
}
