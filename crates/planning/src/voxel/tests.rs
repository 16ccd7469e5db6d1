use super::*;
use core::f64::consts::PI;
use linkwork_geometry::Pose;

fn cube(h: f64) -> Aabb {
    Aabb::new(Point3::from([-h; 3]), Point3::from([h; 3])).unwrap()
}

/// The three solids of the brief with their exact volumes.
fn solids() -> Vec<(&'static str, Csg, f64)> {
    let sphere = Csg::sphere(1.0, Point3::new(0.03, -0.02, 0.01)).unwrap();
    let tilt = Pose::from_xyz_rpy([-0.02, 0.01, 0.02], [-0.2, 0.35, 0.5]).unwrap();
    let box_cyl = Csg::cuboid(Vector3::new(0.8, 0.5, 0.4), &tilt)
        .unwrap()
        .union(Csg::cylinder(0.3, 0.9, &tilt).unwrap());
    // The cylinder pokes 0.5 out of both faces of the box: box + π r² · 1.0.
    let box_cyl_volume = 8.0 * 0.8 * 0.5 * 0.4 + PI * 0.09 * 1.0;
    // Turned, so that its faces do not line up with the cells.
    let turn = Pose::from_xyz_rpy([0.01, -0.02, 0.03], [0.3, 0.2, 0.1]).unwrap();
    let corner = turn.transform_point(&Point3::new(0.8, 0.8, 0.8));
    let box_ball = Csg::cuboid(Vector3::repeat(0.8), &turn)
        .unwrap()
        .difference(Csg::sphere(0.5, corner).unwrap());
    // The ball at a corner takes one eighth of itself out of the box.
    let box_ball_volume = 1.6f64.powi(3) - 4.0 / 3.0 * PI * 0.125 / 8.0;
    vec![
        ("sphere", sphere, 4.0 / 3.0 * PI),
        ("box ∪ cylinder", box_cyl, box_cyl_volume),
        ("box − sphere", box_ball, box_ball_volume),
    ]
}

#[test]
fn octree_brackets_close_in_on_the_exact_volume_about_twice_per_level() {
    let bounds = cube(1.45);
    for (name, csg, exact) in solids() {
        let tree = Octree::from_csg(&csg, &bounds, 6).unwrap();
        let mut widths = Vec::new();
        let mut last = (0.0, f64::INFINITY);
        for d in 0..=6 {
            let (lo, hi) = tree.volume_bounds(d);
            assert!(
                lo <= exact + 1e-12 && exact <= hi + 1e-12,
                "{name} depth {d}: {lo} {exact} {hi}"
            );
            // Nested: a deeper cut never loosens the bracket.
            assert!(lo >= last.0 - 1e-12 && hi <= last.1 + 1e-12, "{name} depth {d}");
            last = (lo, hi);
            widths.push(hi - lo);
            // The tree's node counts add up: the children of a level's MIXED nodes.
            if d > 0 {
                let c = tree.counts(d);
                assert_eq!(c.empty + c.mixed + c.full, 8 * tree.counts(d - 1).mixed, "{name} {d}");
            }
        }
        // Asymptotically the MIXED shell halves in thickness per level.
        for d in 5..=6 {
            let ratio = widths[d - 1] / widths[d];
            assert!((1.6..=2.6).contains(&ratio), "{name} depth {d}: ratio {ratio} ({widths:?})");
        }
        let mean = (widths[2] / widths[6]).powf(0.25);
        assert!((1.7..=2.4).contains(&mean), "{name}: mean ratio {mean} ({widths:?})");
        assert!(widths[6] < 0.5 * exact, "{name}: {widths:?}");
        // Every node's children are its octants.
        for node in tree.nodes() {
            if let Some(first) = node.children {
                let parent = tree.node_box(node);
                for c in &tree.nodes()[first as usize..first as usize + 8] {
                    assert_eq!(c.depth, node.depth + 1);
                    let b = tree.node_box(c);
                    assert!(parent.contains(b.lo()) && parent.contains(b.hi()));
                }
            }
        }
    }
}

#[test]
fn voxel_volumes_converge_and_the_conservative_grid_is_the_octrees_cover() {
    let bounds = cube(1.45);
    for (name, csg, exact) in solids() {
        // Centre sampling at 2^d cells per axis lies in the octree's bracket at depth d (a
        // cell with its centre inside and not FULL is MIXED) and gets closer.
        let deep = Octree::from_csg(&csg, &bounds, 6).unwrap();
        let mut errors = Vec::new();
        for d in [4u32, 6] {
            let n = 1usize << d;
            let grid = VoxelGrid::from_csg(&csg, &bounds, [n; 3], Fill::Centre).unwrap();
            let (lo, hi) = deep.volume_bounds(d);
            assert!(lo <= grid.volume() && grid.volume() <= hi, "{name} {d}");
            errors.push((grid.volume() - exact).abs() / exact);
        }
        assert!(errors[1] < errors[0] && errors[1] < 0.05, "{name}: {errors:?}");
        if name == "sphere" {
            assert!(errors[1] < 0.005, "{errors:?}");
        }
        // Conservative cells at 2^5 per axis are exactly the octree's FULL + MIXED cover.
        let tree = Octree::from_csg(&csg, &bounds, 5).unwrap();
        let cover = VoxelGrid::from_csg(&csg, &bounds, [32; 3], Fill::Conservative).unwrap();
        assert_eq!(cover.count() as u128, tree.covered_cells(5), "{name}");
        assert!((cover.volume() - tree.volume_bounds(5).1).abs() < 1e-9, "{name}");
        assert!(cover.volume() >= exact);
        // Centre-filled cells are a subset of the conservative ones.
        let centres = VoxelGrid::from_csg(&csg, &bounds, [32; 3], Fill::Centre).unwrap();
        for k in 0..32 {
            for j in 0..32 {
                for i in 0..32 {
                    assert!(!centres.get([i, j, k]) || cover.get([i, j, k]), "{name}");
                }
            }
        }
    }
}

#[test]
fn grid_cells_neighbours_and_bad_input() {
    let b = Aabb::new(Point3::new(0.0, 0.0, 0.0), Point3::new(4.0, 3.0, 2.0)).unwrap();
    let mut g = VoxelGrid::new(b, [4, 3, 2]).unwrap();
    assert_eq!((g.len(), g.count(), g.cell_volume()), (24, 0, 1.0));
    g.set([3, 2, 1], true).unwrap();
    g.set([0, 0, 0], true).unwrap();
    g.set([0, 0, 0], false).unwrap();
    assert_eq!((g.count(), g.volume()), (1, 1.0));
    assert!(g.get([3, 2, 1]) && !g.get([0, 0, 0]) && !g.get([9, 0, 0]));
    let e = g.set([4, 0, 0], true).unwrap_err().to_string();
    assert!(e.contains("voxel [4, 0, 0]"), "{e}");
    assert_eq!(g.cell_of(&Point3::new(3.5, 2.5, 1.5)), Some([3, 2, 1]));
    assert_eq!(g.cell_of(&Point3::new(4.0, 3.0, 2.0)), Some([3, 2, 1]));
    assert_eq!(g.cell_of(&Point3::new(4.1, 0.0, 0.0)), None);
    assert_eq!(g.cell_of(&Point3::new(f64::NAN, 0.0, 0.0)), None);
    let cb = g.cell_box([1, 1, 1]).unwrap();
    assert_eq!((*cb.lo(), *cb.hi()), (Point3::new(1.0, 1.0, 1.0), Point3::new(2.0, 2.0, 2.0)));
    // A corner has 3 face and 7 full neighbours; an inner cell of a 3³ grid 6 and 26.
    assert_eq!(g.neighbours([0, 0, 0], Connectivity::Face).count(), 3);
    assert_eq!(g.neighbours([0, 0, 0], Connectivity::Full).count(), 7);
    assert_eq!(g.occupied_neighbours([3, 1, 1], Connectivity::Face), 1);
    assert_eq!(g.occupied_neighbours([2, 1, 0], Connectivity::Full), 1);
    assert_eq!(g.occupied_neighbours([2, 1, 0], Connectivity::Face), 0);
    let g3 = VoxelGrid::new(cube(1.5), [3; 3]).unwrap();
    assert_eq!(g3.neighbours([1, 1, 1], Connectivity::Face).count(), 6);
    assert_eq!(g3.neighbours([1, 1, 1], Connectivity::Full).count(), 26);
    assert_eq!(g3.neighbours([5, 1, 1], Connectivity::Full).count(), 0);
    // Bad grids and trees.
    let flat = Aabb::new(Point3::origin(), Point3::new(1.0, 0.0, 1.0)).unwrap();
    assert!(VoxelGrid::new(flat, [2; 3]).unwrap_err().to_string().contains("axis 1"));
    assert!(VoxelGrid::new(b, [0, 1, 1]).is_err());
    assert!(VoxelGrid::new(b, [usize::MAX, 2, 2]).is_err());
    assert!(VoxelGrid::new(b, [1024, 1024, 1024]).is_err());
    let ball = Csg::sphere(1.0, Point3::origin()).unwrap();
    assert!(Octree::from_csg(&ball, &cube(1.3), 21).is_err());
    let e = Octree::from_csg(&ball, &cube(1.3), 12).unwrap_err().to_string();
    assert!(e.contains("nodes, above"), "{e}");
    assert!(Octree::from_csg(&ball, &flat, 2).is_err());
}

#[test]
fn the_same_solid_gives_the_same_tree() {
    let (_, csg, _) = solids().swap_remove(2);
    let a = Octree::from_csg(&csg, &cube(1.3), 5).unwrap();
    let b = Octree::from_csg(&csg.clone(), &cube(1.3), 5).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.level(9).len(), 0);
    assert_eq!(a.counts(0), LevelCounts { empty: 0, mixed: 1, full: 0 });
}
