//! Object representations of lecture 10 on one solid: the CSG representation (basic shapes
//! combined by union, difference and intersection), the grid model (voxels) made from it, and
//! the hierarchical representation (an octree of EMPTY / MIXED / FULL nodes); then the sweep
//! representation (a 2-D shape extruded along a straight path, a profile turned about an axis).
//!
//! The notes' CSG slide shows the three operators as pictures only, so the solid is the
//! textbook CSG tree: (cube ∩ ball) − (three cylinders along x, y and z). With a cube of half
//! side 1, a ball of radius R = 1.3 (1 < R < √2: the ball cuts six separate caps off the cube)
//! and cylinders of radius r = 0.5 (the holes leave through the cube's faces), its volume is
//! exact: 4/3 π R³ − 6 · π h² (3R − h) / 3 (h = R − 1) − [6 π r² − 16 r³ + 8 (2 − √2) r³]
//! (three cylinders of length 2, less the three bicylinders, plus the tricylinder).
//!
//! Checks: at every octree depth the FULL and FULL + MIXED volumes bracket the exact volume and
//! nest; the bracket narrows about twice per level; the centre-filled voxel volume lies in the
//! bracket of the same resolution and converges; the conservative voxels are exactly the
//! octree's cover; the sweeps' exact volumes (area × length, Pappus) are bracketed too.
#![allow(clippy::print_stdout)]

use std::f64::consts::PI;
use std::time::Instant;

use linkwork_geometry::Pose;
use linkwork_geometry::nalgebra::{Point2, Point3, Vector3};
use linkwork_planning::bounding::Aabb;
use linkwork_planning::csg::{Csg, Profile};
use linkwork_planning::voxel::{Fill, Octree, VoxelGrid};

fn check(ok: bool, what: &str) -> Result<(), Box<dyn std::error::Error>> {
    if ok { Ok(()) } else { Err(format!("check failed: {what}").into()) }
}

/// Prints and checks the octree of `csg` to `depth`, returns the bracket widths.
fn octree_table(
    csg: &Csg,
    bounds: &Aabb,
    depth: u32,
    exact: f64,
) -> Result<Vec<f64>, Box<dyn std::error::Error>> {
    let tree = Octree::from_csg(csg, bounds, depth)?;
    println!("  depth   EMPTY   MIXED    FULL   FULL vol   FULL+MIXED vol   width");
    let mut widths = Vec::new();
    let mut last = (0.0, f64::INFINITY);
    for d in 0..=depth {
        let c = tree.counts(d);
        let (lo, hi) = tree.volume_bounds(d);
        println!(
            "  {d:5} {:7} {:7} {:7} {lo:10.5} {hi:16.5} {:7.4}",
            c.empty,
            c.mixed,
            c.full,
            hi - lo
        );
        check(lo <= exact + 1e-12 && exact <= hi + 1e-12, "the bracket holds the exact volume")?;
        check(lo >= last.0 - 1e-12 && hi <= last.1 + 1e-12, "the brackets nest")?;
        last = (lo, hi);
        widths.push(hi - lo);
    }
    let d = depth as usize;
    let mean = (widths[d - 3] / widths[d]).powf(1.0 / 3.0);
    println!("  bracket narrows ×{mean:.2} per level over the last three");
    check((1.6..=2.6).contains(&mean), "about ×2 per level")?;
    Ok(widths)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (big_r, r) = (1.3_f64, 0.5_f64);
    let axis = |rpy: [f64; 3]| Pose::from_xyz_rpy([0.0; 3], rpy);
    let cylinders = Csg::cylinder(r, 1.5, &axis([0.0, PI / 2.0, 0.0])?)?
        .union(Csg::cylinder(r, 1.5, &axis([PI / 2.0, 0.0, 0.0])?)?)
        .union(Csg::cylinder(r, 1.5, &Pose::identity())?);
    let solid = Csg::cuboid(Vector3::repeat(1.0), &Pose::identity())?
        .intersection(Csg::sphere(big_r, Point3::origin())?)
        .difference(cylinders);
    let h = big_r - 1.0;
    let exact = 4.0 / 3.0 * PI * big_r.powi(3)
        - 6.0 * PI * h * h * (3.0 * big_r - h) / 3.0
        - (6.0 * PI * r * r - 16.0 * r.powi(3) + 8.0 * (2.0 - 2f64.sqrt()) * r.powi(3));
    println!("CSG: (cube ∩ ball) − (cylinder_x ∪ cylinder_y ∪ cylinder_z)");
    println!(
        "  {} primitives, {} nodes; exact volume {exact:.6} m³",
        solid.primitive_count(),
        solid.node_count()
    );
    // Membership at a few telling points: the centre is drilled out, a cube corner is cut
    // off by the ball, a point between the holes is solid.
    for (p, inside) in [
        (Point3::new(0.0, 0.0, 0.0), false),
        (Point3::new(0.95, 0.95, 0.95), false),
        (Point3::new(0.7, 0.7, 0.0), true),
        (Point3::new(0.9, 0.0, 0.6), true),
    ] {
        println!("  contains {p:?}: {}", solid.contains(&p));
        check(solid.contains(&p) == inside, "membership")?;
    }

    // Bounds a little larger than the solid's box, not aligned with its faces.
    let bb = solid.bounding_box().ok_or("the solid's box is empty")?;
    println!("  bounding box {:?} – {:?}", bb.lo(), bb.hi());
    let bounds = Aabb::new(Point3::new(-1.07, -1.05, -1.03), Point3::new(1.09, 1.11, 1.13))?;
    check(bounds.contains(bb.lo()) && bounds.contains(bb.hi()), "the bounds hold the solid")?;

    println!("Octree (hierarchical representation):");
    octree_table(&solid, &bounds, 7, exact)?;
    let tree = Octree::from_csg(&solid, &bounds, 7)?;

    println!("Voxel grid (spatial occupancy enumeration):");
    println!("  cells/axis   centre count   centre vol   error    conservative count");
    let mut first_error = 0.0_f64;
    for d in [3u32, 4, 5, 6] {
        let n = 1usize << d;
        let centre = VoxelGrid::from_csg(&solid, &bounds, [n; 3], Fill::Centre)?;
        let cover = VoxelGrid::from_csg(&solid, &bounds, [n; 3], Fill::Conservative)?;
        let error = (centre.volume() - exact) / exact;
        println!(
            "  {n:10} {:14} {:12.5} {:+7.3}% {:21}",
            centre.count(),
            centre.volume(),
            100.0 * error,
            cover.count()
        );
        let (lo, hi) = tree.volume_bounds(d);
        check(lo <= centre.volume() && centre.volume() <= hi, "centre volume in the bracket")?;
        check(cover.count() as u128 == tree.covered_cells(d), "conservative cells = octree cover")?;
        // Centre sampling errs either way; past 32 cells per axis it stays within 1 %.
        if d >= 5 {
            check(error.abs() < 0.01, "centre volume within 1 %")?;
        }
        first_error = first_error.max(error.abs());
    }
    check(first_error > 0.05, "the coarsest grid is visibly off (a positive control)")?;

    println!("Sweeps: an L extruded 0.6 m along a straight path, a trapezoid turned about z");
    let l = Profile::new(
        [(0.0, 0.0), (1.0, 0.0), (1.0, 0.3), (0.3, 0.3), (0.3, 0.8), (0.0, 0.8)]
            .iter()
            .map(|&(x, y)| Point2::new(x, y))
            .collect(),
    )?;
    let prism_volume = l.area() * 0.6;
    let prism = Csg::extrusion(l, 0.6, &Pose::from_xyz_rpy([-0.4, -0.3, -0.3], [0.2, 0.1, 0.3])?)?;
    let shade = Profile::new(
        [(0.2, -0.4), (0.7, -0.4), (0.4, 0.4), (0.2, 0.4)]
            .iter()
            .map(|&(x, y)| Point2::new(x, y))
            .collect(),
    )?;
    let shade_volume = 2.0 * PI * shade.first_moment_x();
    let turned = Csg::revolution(shade, &Pose::translation_xyz(0.01, -0.02, 0.03))?;
    let sweep_bounds = Aabb::new(Point3::from([-1.01; 3]), Point3::from([1.03; 3]))?;
    for (name, csg, exact) in [("prism", prism, prism_volume), ("revolution", turned, shade_volume)]
    {
        println!("  {name}: exact volume {exact:.6} m³");
        let bb = csg.bounding_box().ok_or("empty sweep")?;
        check(sweep_bounds.contains(bb.lo()) && sweep_bounds.contains(bb.hi()), "sweep bounds")?;
        octree_table(&csg, &sweep_bounds, 6, exact)?;
    }

    println!("Octree build time of the CSG solid (wall clock, best of 3, this machine):");
    for depth in 3..=7 {
        let mut best = f64::INFINITY;
        let mut nodes = 0;
        for _ in 0..3 {
            let start = Instant::now();
            let t = Octree::from_csg(&solid, &bounds, depth)?;
            best = best.min(start.elapsed().as_secs_f64() * 1e3);
            nodes = t.nodes().len();
        }
        println!(
            "  depth {depth}: {nodes:8} nodes, {best:9.3} ms, {:6.1} ns/node",
            best * 1e6 / nodes as f64
        );
    }
    Ok(())
}
