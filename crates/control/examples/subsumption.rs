//! Brooks' subsumption architecture on a simulated mobile robot (the notes' last part): a
//! *wander* layer, an *avoid* layer that suppresses it near obstacles, and a *halt* layer that
//! inhibits both when the bumper touches. The robot roams a 6 m room with four round obstacles
//! for 120 s at 100 Hz.
//!
//! Checks: the robot never collides, avoid decides on every tick it wants to act (100 % of
//! its active ticks), wander is subsumed on exactly the ticks a higher layer decides.
#![allow(clippy::print_stdout)]

#[path = "support/world.rs"]
mod world;

use linkwork_control::subsumption::{Behaviour, Link, Subsumption};
use world::{Disc, Robot, World};

/// What the behaviours sense: three range readings (m) at +40°, 0°, −40° of the heading, and
/// the time (s).
struct Sensed {
    left: f64,
    front: f64,
    right: f64,
    bumper: bool,
}

/// `(speed m/s, turn rate rad/s)`.
type Drive = (f64, f64);

/// Level 0: forward, meandering.
struct Wander;

impl Behaviour<Sensed, Drive> for Wander {
    fn name(&self) -> &str {
        "wander"
    }
    fn act(&mut self, t: f64, _: &Sensed) -> Option<Drive> {
        Some((0.5, 0.4 * (0.3 * t).sin()))
    }
}

/// Level 1: near an obstacle, slow down and turn towards the freer side.
struct Avoid;

impl Behaviour<Sensed, Drive> for Avoid {
    fn name(&self) -> &str {
        "avoid"
    }
    fn act(&mut self, _: f64, s: &Sensed) -> Option<Drive> {
        let near = s.front < 0.7 || s.left < 0.45 || s.right < 0.45;
        near.then(|| {
            let turn = if s.left > s.right { 1.5 } else { -1.5 };
            (if s.front < 0.35 { 0.0 } else { 0.15 }, turn)
        })
    }
}

/// Level 2: the bumper stops everything.
struct Halt;

impl Behaviour<Sensed, Drive> for Halt {
    fn name(&self) -> &str {
        "halt"
    }
    fn act(&mut self, _: f64, s: &Sensed) -> Option<Drive> {
        s.bumper.then_some((0.0, 0.0))
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let world = World {
        size: 6.0,
        discs: vec![
            Disc { x: 2.0, y: 2.0, r: 0.5 },
            Disc { x: 4.0, y: 4.2, r: 0.6 },
            Disc { x: 4.3, y: 1.5, r: 0.4 },
            Disc { x: 1.5, y: 4.5, r: 0.4 },
        ],
    };
    let mut robot = Robot { x: 0.8, y: 0.8, heading: 0.6, radius: 0.2 };
    let mut arch = Subsumption::new((0.0, 0.0))
        .layer(Box::new(Wander), Link::Suppress, 0.0)?
        .layer(Box::new(Avoid), Link::Suppress, 0.3)?
        .layer(Box::new(Halt), Link::Inhibit, 0.0)?;
    let dt = 0.01;
    let (mut min_clearance, mut distance, mut avoid_active, mut avoid_decided) =
        (f64::INFINITY, 0.0, 0u64, 0u64);
    for k in 0..12_000 {
        let t = k as f64 * dt;
        let ray = |a: f64| world.ray(robot.x, robot.y, robot.heading + a, 3.0) - robot.radius;
        let sensed = Sensed {
            left: ray(0.7),
            front: ray(0.0),
            right: ray(-0.7),
            bumper: world.clearance(&robot) < 0.02,
        };
        let before = arch.stats(1)?;
        let decision = arch.step(t, &sensed);
        let after = arch.stats(1)?;
        if after.active > before.active {
            avoid_active += 1;
            avoid_decided += u64::from(decision.layer == Some(1));
        }
        let (v, omega) = decision.command;
        robot.drive(v, omega, dt);
        distance += v * dt;
        min_clearance = min_clearance.min(world.clearance(&robot));
    }
    let names: Vec<&str> = arch.names().collect();
    println!(
        "subsumption over 120 s at 100 Hz: {distance:.1} m driven, closest approach {min_clearance:.3} m"
    );
    for (k, name) in names.iter().enumerate() {
        let s = arch.stats(k)?;
        println!(
            "  layer {k} {name:>6}: active {:>5} ticks, decided {:>5}, subsumed {:>5}",
            s.active, s.decided, s.subsumed
        );
    }
    let wander = arch.stats(0)?;
    let (avoid, halt) = (arch.stats(1)?, arch.stats(2)?);
    println!(
        "  avoid decided on {avoid_decided} of the {avoid_active} ticks it was active ({:.0} %)",
        100.0 * avoid_decided as f64 / avoid_active.max(1) as f64
    );
    assert!(min_clearance > 0.0, "the robot hit something ({min_clearance} m)");
    assert!(avoid_active > 100, "avoid never had to act ({avoid_active} ticks)");
    assert_eq!(avoid_decided, avoid_active, "avoid was overridden while active");
    // Only halt is above avoid.
    assert!(avoid.subsumed <= halt.decided);
    assert_eq!(wander.active, 12_000);
    assert_eq!(wander.decided + wander.subsumed, 12_000);
    assert!(distance > 20.0, "the robot hardly moved ({distance} m)");
    Ok(())
}
