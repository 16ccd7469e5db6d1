//! The workspace of an arm (lecture 3) by sampling: the point cloud of tool positions, its voxel
//! occupancy and reach, and the dexterous-workspace estimate (the fraction of orientations
//! reachable at a point) along a line outwards from the base. Writes `workspace.csv` and
//! `voxels.json` to the directory given as the first argument (default: the system's temporary
//! directory).
//!
//! `cargo run --release -p linkwork-kinematics --example workspace -- [DIR]`
#![allow(clippy::print_stdout)]

use linkwork_description::{robots, urdf::UrdfOptions};
use linkwork_geometry::{Vector3, random::Rng};
use linkwork_kinematics::Data;
use linkwork_kinematics::ik::{IkOptions, IkSolver};
use linkwork_kinematics::reachable::{dexterity, sample_reachable};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = robots::load("puma560", &UrdfOptions::default())?.model;
    let wrist = model.frame_index("link6")?;
    let mut data = Data::new(&model);
    let mut rng = Rng::seed_from_u64(1);
    let cloud = sample_reachable(&model, &mut data, wrist, 50_000, &mut rng)?;
    let shoulder = data.joint_in_world[2].translation;
    let reach = cloud.reach(&shoulder);
    let (lo, hi) = cloud.bounds();
    let grid = cloud.voxels(0.1)?;
    println!("PUMA 560 wrist centre over 50,000 random configurations within the limits:");
    println!("  reach from the shoulder {:.3} m (nearest {:.3} m)", reach.max, reach.min);
    println!(
        "  bounds x [{:.2}, {:.2}], y [{:.2}, {:.2}], z [{:.2}, {:.2}] m",
        lo.x, hi.x, lo.y, hi.y, lo.z, hi.z
    );
    println!("  {} occupied 10 cm voxels, {:.3} m³", grid.occupied(), grid.volume());
    // The PUMA's wrist centre is at most √((a2 + √(a3² + d4²))² + d3²) from the shoulder.
    let bound = ((0.4318 + (0.0203f64.powi(2) + 0.4318f64.powi(2)).sqrt()).powi(2)
        + 0.15005f64.powi(2))
    .sqrt();
    assert!(reach.max <= bound + 1e-9 && reach.max > 0.97 * bound, "{} vs {bound}", reach.max);

    let dir =
        std::env::args().nth(1).map(std::path::PathBuf::from).unwrap_or_else(std::env::temp_dir);
    std::fs::write(dir.join("workspace.csv"), cloud.to_csv())?;
    std::fs::write(dir.join("voxels.json"), grid.to_json())?;
    println!(
        "  wrote {} and {}",
        dir.join("workspace.csv").display(),
        dir.join("voxels.json").display()
    );

    let mut solver = IkSolver::new(&model, IkOptions { max_attempts: 10, ..IkOptions::default() })?;
    println!(
        "dexterity (fraction of 40 random orientations reachable) along x at the shoulder height:"
    );
    for x in [0.1, 0.3, 0.5, 0.7, 0.85, 1.0] {
        let p = Vector3::new(x, 0.15, shoulder.z);
        let d = dexterity(&model, &mut solver, wrist, &p, 40, &mut rng)?;
        println!("  x = {x:.2} m: {d:.2}  (voxel reached: {})", grid.contains(&p));
    }
    Ok(())
}
