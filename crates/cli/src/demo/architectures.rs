//! Section 16 of the demo: the architectures at the end of the notes (lectures 13–14) — a CMAC
//! that learns, Brooks' subsumption on a robot driving at a wall, and fuzzy behaviour fusion of
//! the notes' five proximity sensors.

use std::io::Write;

use anyhow::{Result, ensure};
use core::f64::consts::{PI, TAU};
use linkwork::control::cmac::{Cmac, CmacMemory};
use linkwork::control::fuzzy::{Membership, RuleBase, Variable, blend};
use linkwork::control::subsumption::{Behaviour, Link, Subsumption};

use super::report::{Pictures, section};

/// What the corridor robot senses: the distance to the wall ahead (m) and its bumper.
struct Sensed {
    ahead: f64,
    bumper: bool,
}

/// Layer 0: cruise forward at 0.5 m/s.
struct Cruise;
impl Behaviour<Sensed, f64> for Cruise {
    fn name(&self) -> &str {
        "cruise"
    }
    fn act(&mut self, _: f64, _: &Sensed) -> Option<f64> {
        Some(0.5)
    }
}

/// Layer 1: closer than 0.6 m, back away at 0.3 m/s.
struct Avoid;
impl Behaviour<Sensed, f64> for Avoid {
    fn name(&self) -> &str {
        "avoid"
    }
    fn act(&mut self, _: f64, s: &Sensed) -> Option<f64> {
        (s.ahead < 0.6).then_some(-0.3)
    }
}

/// Layer 2: the bumper stops everything.
struct Halt;
impl Behaviour<Sensed, f64> for Halt {
    fn name(&self) -> &str {
        "halt"
    }
    fn act(&mut self, _: f64, s: &Sensed) -> Option<f64> {
        s.bumper.then_some(0.0)
    }
}

fn proximity(name: &str) -> Result<Variable> {
    Ok(Variable::new(name, 0.0, 1.0)?
        .term("VL", Membership::Trapezoid(0.0, 0.0, 0.1, 0.3))?
        .term("M", Membership::Triangle(0.1, 0.4, 0.7))?
        .term("HIGH", Membership::Trapezoid(0.4, 0.7, 1.0, 1.0))?)
}

fn speed() -> Result<Variable> {
    Ok(Variable::new("Speed", 0.0, 0.6)?
        .term("ZERO", Membership::Triangle(0.0, 0.0, 0.1))?
        .term("LOW", Membership::Triangle(0.0, 0.15, 0.3))?
        .term("HIGH", Membership::Trapezoid(0.25, 0.5, 0.6, 0.6))?)
}

fn steer() -> Result<Variable> {
    Ok(Variable::new("Steer", -1.5, 1.5)?
        .term("NB", Membership::Trapezoid(-1.5, -1.5, -1.2, -0.6))?
        .term("Z", Membership::Triangle(-0.4, 0.0, 0.4))?
        .term("PB", Membership::Trapezoid(0.6, 1.2, 1.5, 1.5))?)
}

pub(super) fn architectures(out: &mut dyn Write, _: &mut Pictures) -> Result<()> {
    section(out, "16. Architectures (lectures 13–14): CMAC, subsumption, fuzzy behaviour fusion")?;
    // The CMAC learns sin over one period, 16 tilings of 512 cells, LMS.
    let mut cmac = Cmac::new(&[-PI], &[3.0 * PI], 512, 16, 1, CmacMemory::Dense, 0.5)?;
    let (n, mut y) = (256, [0.0]);
    let mut per_epoch = Vec::new();
    for _ in 0..5 {
        for k in 0..n {
            let x = ((k * 97) % n) as f64 / (n - 1) as f64 * TAU;
            cmac.train(&[x], &[x.sin()])?;
        }
        let mut sum = 0.0;
        for k in 0..1000 {
            let x = (k as f64 + 0.5) / 1000.0 * TAU;
            cmac.predict(&[x], &mut y)?;
            sum += (y[0] - x.sin()).powi(2);
        }
        per_epoch.push((sum / 1000.0).sqrt());
    }
    cmac.predict(&[-2.5], &mut y)?;
    let outside = y[0];
    let shown: Vec<String> = per_epoch.iter().map(|e| format!("{e:.4}")).collect();
    writeln!(
        out,
        "CMAC (16 tilings × 512 cells) learning sin x on [0, 2π]: RMS error after each of 5 epochs {}; at x = −2.5, never trained, it answers {outside}",
        shown.join(", ")
    )?;
    ensure!(per_epoch[4] < 0.02 && per_epoch[4] < per_epoch[0], "the CMAC did not learn");
    ensure!(outside == 0.0, "the CMAC generalised beyond its training");

    // Subsumption: cruise < avoid (suppresses, holds 1 s) < halt (inhibits), at a wall 3 m away.
    let mut layers = Subsumption::new(0.0)
        .layer(Box::new(Cruise), Link::Suppress, 0.0)?
        .layer(Box::new(Avoid), Link::Suppress, 1.0)?
        .layer(Box::new(Halt), Link::Inhibit, 0.0)?;
    let (dt, mut x, mut closest) = (0.01, 0.0f64, f64::INFINITY);
    for k in 0..2000 {
        let sensed = Sensed { ahead: 3.0 - x, bumper: 3.0 - x < 0.05 };
        let decision = layers.step(k as f64 * dt, &sensed);
        x += decision.command * dt;
        closest = closest.min(3.0 - x);
    }
    let (cruise, avoid, halt) = (layers.stats(0)?, layers.stats(1)?, layers.stats(2)?);
    writeln!(
        out,
        "Subsumption on a robot driving at a wall 3 m ahead (20 s): cruise decided {} ticks ({} subsumed), avoid {} (its 1 s hold backs it off), halt {} — closest approach {:.3} m, the bumper never touched",
        cruise.decided, cruise.subsumed, avoid.decided, halt.decided, closest
    )?;
    ensure!(closest > 0.05 && avoid.decided > 0 && cruise.subsumed > 0, "subsumption failed");

    // Fuzzy fusion: the notes' obstacle avoidance (LCA) and goal seeking (SA) blended by K.
    let sensors = ["SL85", "SL45", "SLR0", "SR45", "SR85"];
    let inputs = sensors.iter().map(|s| proximity(s)).collect::<Result<Vec<_>>>()?;
    let mut lca = RuleBase::new("LCA", inputs, vec![speed()?, steer()?])?
        .rule("IF (SL45 IS HIGH) AND (SR45 IS NOT HIGH) THEN (Speed IS LOW) AND (Steer IS PB)")?
        .rule("IF (SR45 IS HIGH) AND (SL45 IS NOT HIGH) THEN (Speed IS LOW) AND (Steer IS NB)")?
        .rule("IF (SLR0 IS HIGH) AND (SL45 IS NOT HIGH) THEN (Speed IS ZERO) AND (Steer IS NB)")?
        .rule("IF (SL45 IS VL) AND (SLR0 IS VL) AND (SR45 IS VL) THEN (Speed IS HIGH) AND (Steer IS Z)")?;
    let mut lca_out = [0.0; 2];
    // An obstacle ahead and to the right: proximities rise to the right.
    let strength = lca.evaluate(&[0.0, 0.05, 0.8, 0.9, 0.3], &mut lca_out)?;
    let seek = [0.5, 0.0];
    let mut fused = [0.0; 2];
    blend(&lca_out, &seek, 0.8, &mut fused)?;
    writeln!(
        out,
        "Fuzzy fusion of the notes' five proximity sensors (SL85 … SR85): an obstacle ahead and right fires the avoidance rules at {strength:.2} → speed {:.3} m/s, steer {:+.3} rad/s (away, left); blended with goal seeking (0.5 m/s straight) by K = 0.8 → speed {:.3}, steer {:+.3}",
        lca_out[0], -lca_out[1], fused[0], -fused[1]
    )?;
    ensure!(strength > 0.5 && lca_out[0] < 0.2, "the avoidance rules did not fire");
    ensure!(fused[0] > lca_out[0] && fused[0] < seek[0], "the blend is not between its inputs");
    writeln!(
        out,
        "  (`cargo run -p linkwork-control --example fuzzy_fusion` drives a robot past a disc with it)"
    )?;
    writeln!(out)?;
    Ok(())
}
