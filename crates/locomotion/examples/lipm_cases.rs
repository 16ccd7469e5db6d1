//! The inverted pendulum of lecture 8: the notes' four kick-force laws (a)–(d), the linear
//! inverted pendulum's exact solution and orbital energy, the support leg exchanged early and
//! late, the ZMP ramp of a double support, and the counter-movement of the upper body.
//!
//! Checks: (a) falls straight down, (b) on its circle, (d) keeps its height and equals the
//! closed form; a later touchdown speeds the walk up, an earlier one slows it down; the ZMP of a
//! double support ramps between the feet; a torso torque lets the pendulum recover from a push
//! its ankle alone cannot.
#![allow(clippy::print_stdout)]

use linkwork_geometry::nalgebra::Point2;
use linkwork_locomotion::footsteps::{FootstepPlan, GaitParams, Support};
use linkwork_locomotion::pendulum::{
    LegForce, PlanarState, centroidal_moment_pivot, telescopic_pendulum,
};
use linkwork_locomotion::{Lipm, State};

fn main() -> anyhow::Result<()> {
    let g = 9.81;
    let start = PlanarState { x: 0.05, z: 0.8, vx: 0.0, vz: 0.0 };
    println!("a mass 0.8 m above and 5 cm ahead of its ankle, after 0.3 s:");
    let mut ends = Vec::new();
    for (name, force) in [
        ("(a) f = 0, free fall", LegForce::Zero),
        ("(b) constant leg length", LegForce::ConstantLength),
        ("(c) f = M g", LegForce::Weight),
        ("(d) f = M g / cos θ, constant height", LegForce::ConstantHeight),
    ] {
        let path = telescopic_pendulum(start, force, g, 1e-4, 0.3)?;
        let end = *path.last().unwrap_or(&start);
        println!(
            "  {name:40} x {:.4} m, z {:.4} m, ẋ {:.4} m/s, ż {:.4} m/s",
            end.x, end.z, end.vx, end.vz
        );
        ends.push((end, path.len()));
    }
    let t = (ends[3].1 - 1) as f64 * 1e-4;
    let lipm = Lipm::with_gravity(0.8, g)?;
    let exact = lipm.after(State { x: 0.05, v: 0.0 }, 0.0, t)?;
    println!(
        "  the linear inverted pendulum's cosh/sinh solution: x {:.4} m, ẋ {:.4} m/s",
        exact.x, exact.v
    );
    assert!(ends[0].0.x == 0.05 && ends[0].0.vx == 0.0);
    assert!((ends[1].0.x.hypot(ends[1].0.z) - 0.05f64.hypot(0.8)).abs() < 1e-9);
    assert!((ends[3].0.z - 0.8).abs() < 1e-9 && (ends[3].0.x - exact.x).abs() < 1e-9);

    // Orbital energy and the support leg exchange.
    let lipm = Lipm::new(0.8)?;
    let v0 = 0.5;
    let e = lipm.orbital_energy(State { x: 0.0, v: v0 }, 0.0)?;
    println!("\nwalking at {v0} m/s over the stance foot: orbital energy {e:.4} m²/s²");
    println!("the next foot 0.3 m ahead lands after … and the mass passes over it at:");
    let mut speeds = Vec::new();
    for t_touch in [0.30, 0.35, 0.40] {
        let v = lipm.exchange(v0, 0.3, t_touch)?;
        println!(
            "  {t_touch:.2} s: {}",
            v.map_or("never — it falls back".to_owned(), |v| format!("{v:.4} m/s"))
        );
        speeds.push(v.unwrap_or(0.0));
    }
    assert!(speeds[0] < speeds[1] && speeds[1] < speeds[2], "later touchdowns speed up");

    // Double support: the ZMP ramps from foot to foot.
    let plan = FootstepPlan::straight(2, 0.3, GaitParams::default())?;
    let ds = plan
        .phases()
        .iter()
        .find(|p| p.support == Support::Double && p.zmp[0] != p.zmp[1] && p.start > 2.5)
        .map(|p| (p.start, p.duration, p.zmp))
        .ok_or_else(|| anyhow::anyhow!("no double support"))?;
    let middle = plan.zmp_reference(ds.0 + ds.1 / 2.0);
    println!(
        "\ndouble support from {:.2} s for {:.2} s: the ZMP ramps ({:.2}, {:.2}) → ({:.2}, {:.2}), at mid-phase ({:.3}, {:.3})",
        ds.0, ds.1, ds.2[0].x, ds.2[0].y, ds.2[1].x, ds.2[1].y, middle.x, middle.y
    );
    assert!((middle - Point2::from((ds.2[0].coords + ds.2[1].coords) / 2.0)).norm() < 1e-12);

    // Counter-movement: a push whose capture point is beyond the toe (the ankle's ZMP at most at
    // the toe, 0.1 m ahead). A 30 kg robot turns its torso with 20 N·m for 0.2 s, then brakes it.
    let (mass, toe, torque) = (30.0, 0.1, 20.0);
    let pushed = State { x: 0.0, v: 0.4 };
    let xi = |s: State| s.x + s.v / lipm.omega();
    println!("\npushed to 0.4 m/s: capture point {:.3} m, beyond the toe at {toe} m", xi(pushed));
    let ankle_only = lipm.after(pushed, toe, 0.4)?;
    let turned = lipm.after(pushed, centroidal_moment_pivot(toe, -torque, mass, g)?, 0.2)?;
    let braked = lipm.after(turned, centroidal_moment_pivot(toe, torque, mass, g)?, 0.2)?;
    println!(
        "  ankle alone, 0.4 s later: capture point {:.3} m (running away); with the torso: {:.3} m, back on the foot",
        xi(ankle_only),
        xi(braked)
    );
    assert!(xi(ankle_only) > xi(pushed) && xi(braked) < toe);
    Ok(())
}
