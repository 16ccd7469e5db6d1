//! The robot checks on the Panda (franka_description's capsule collision model, from the
//! example-robot-data fixtures): hand-made colliding and free states, self-collision, the
//! sphere model against the shapes, batched motions against the dense check, bad input.

use super::*;
use crate::space::{Discretized, Problem, StateValidity};
use crate::{PlanOptions, rrt_connect};
use linkwork_description::urdf::{UrdfOptions, read_urdf_str};
use linkwork_geometry::random::Rng;

const PANDA: &str = include_str!(
    "../../../description/tests/fixtures/erd/panda_description/urdf/panda_collision.urdf"
);
const READY: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

fn panda_model() -> Model {
    read_urdf_str(PANDA, "panda_collision.urdf", &UrdfOptions::default()).unwrap().model
}

fn options() -> RobotOptions {
    RobotOptions {
        joints: Some((1..=7).map(|i| format!("panda_joint{i}")).collect()),
        fixed: vec![("panda_finger_joint1".into(), 0.02), ("panda_finger_joint2".into(), 0.02)],
        allowed_states: vec![READY.to_vec()],
        ..RobotOptions::default()
    }
}

fn panda(scene: Scene) -> RobotWorld {
    RobotWorld::new(panda_model(), scene, options()).unwrap()
}

/// The hand's origin in the world at `q`.
fn hand(world: &RobotWorld, q: &[f64]) -> Vector3<f64> {
    let model = &world.robot.model;
    let frame = model.link_frame("panda_hand").unwrap();
    model.frame_pose_at(&world.configuration(q).unwrap(), frame).translation
}

/// A state about the ready pose: each joint within `scale` of the way to its limits.
fn near_ready(bounds: &AxisBox, rng: &mut Rng, scale: f64) -> Vec<f64> {
    bounds
        .lo()
        .iter()
        .zip(bounds.hi())
        .zip(&READY)
        .map(|((l, h), r)| (r + scale * rng.uniform_range(l - r, h - r)).clamp(*l, *h))
        .collect()
}

/// A table in front of the robot and a shelf on it.
fn table_and_shelf() -> Scene {
    Scene::new()
        .with_box("table", [0.8, 1.2, 0.04], [0.65, 0.0, -0.02])
        .unwrap()
        .with_box("shelf board", [0.3, 0.8, 0.02], [0.6, 0.0, 0.35])
        .unwrap()
        .with_box("shelf side", [0.3, 0.02, 0.7], [0.6, 0.4, 0.35])
        .unwrap()
        .with_obstacle(
            "post",
            Solid::Cylinder { radius: 0.03, length: 0.8 },
            Pose::from_translation(Vector3::new(-0.4, 0.4, 0.4)),
        )
        .unwrap()
}

#[test]
fn the_panda_touches_a_box_at_its_hand_and_not_beside_it() {
    let free = panda(Scene::new());
    let p = hand(&free, &READY);
    assert!(free.is_valid(&READY), "{}", free.why_invalid(&READY));
    // A 10 cm cube on the hand: invalid, and the message names the link and the box.
    let at = panda(Scene::new().with_box("cube", [0.1; 3], [p.x, p.y, p.z]).unwrap());
    for model in [CollisionModel::Shapes, CollisionModel::Spheres] {
        let w = at.clone().with_collision_model(model);
        assert!(!w.is_valid(&READY));
        let why = w.why_invalid(&READY);
        assert!(why.contains("touches obstacle \"cube\"") && why.contains("panda_"), "{why}");
    }
    // The same cube 30 cm to the side of the hand (and of the arm): free.
    let side = panda(Scene::new().with_box("cube", [0.1; 3], [p.x, p.y + 0.4, p.z]).unwrap());
    for model in [CollisionModel::Shapes, CollisionModel::Spheres] {
        assert!(side.clone().with_collision_model(model).is_valid(&READY));
    }
    // A floor slab just under the robot: touched while its top is above −0.09 (link1's lowest
    // ball, radius 0.09 about the base), not 1 cm below that.
    for (z, touching) in [(-0.085 - 0.005, true), (-0.1 - 0.005, false)] {
        let floor = panda(Scene::new().with_box("floor", [2.0, 2.0, 0.01], [0.0, 0.0, z]).unwrap());
        for model in [CollisionModel::Shapes, CollisionModel::Spheres] {
            let w = floor.clone().with_collision_model(model);
            assert_eq!(
                !w.is_valid(&READY),
                touching,
                "floor at {z} ({model:?}): {}",
                w.why_invalid(&READY)
            );
        }
    }
}

#[test]
fn self_collision_is_found_when_the_arm_folds_into_itself_not_at_home() {
    let w = panda(Scene::new());
    assert!(w.acm().adjacent >= 7 && w.acm().checked > 10, "{:?}", w.acm());
    for model in [CollisionModel::Shapes, CollisionModel::Spheres] {
        let w = w.clone().with_collision_model(model);
        assert_eq!(w.violation(&READY).unwrap(), None);
        // Elbow folded shut and the wrist turned back onto the upper arm.
        let folded = [0.0, 0.0, 0.0, -3.0, 0.0, 3.7, 0.0];
        match w.violation(&folded).unwrap() {
            Some(Violation::SelfCollision { link_a, link_b }) => {
                assert!(link_a.starts_with("panda_") && link_b.starts_with("panda_"))
            }
            other => panic!("{model:?}: {other:?}"),
        }
    }
    // Without self-collision the folded arm is valid.
    let off = RobotWorld::new(
        panda_model(),
        Scene::new(),
        RobotOptions { self_collision: false, ..options() },
    )
    .unwrap();
    assert!(off.is_valid(&[0.0, 0.0, 0.0, -3.0, 0.0, 3.7, 0.0]));
    assert_eq!(off.acm().checked, 0);
}

#[test]
fn pairs_are_disabled_by_name_and_by_sampling_deterministically() {
    let base = panda(Scene::new());
    let pair = base.checked_pairs()[0];
    let (a, b) = (pair.0.to_string(), pair.1.to_string());
    let mut o = options();
    o.disabled_pairs = vec![(b.clone(), a.clone())];
    let fewer = RobotWorld::new(panda_model(), Scene::new(), o).unwrap();
    assert_eq!(fewer.acm().by_name, 1);
    assert_eq!(fewer.acm().checked + 1, base.acm().checked);
    assert!(!fewer.checked_pairs().contains(&(a.as_str(), b.as_str())));
    let sampled = |seed| {
        let o = RobotOptions { acm_samples: 300, acm_seed: seed, ..options() };
        RobotWorld::new(panda_model(), Scene::new(), o).unwrap().acm().clone()
    };
    let r = sampled(1);
    assert_eq!(r, sampled(1));
    assert_eq!(r.samples, 300);
    assert_eq!(r.never + r.always + r.checked, base.acm().checked, "{r:?}");
    assert!(r.never > 0 && r.checked > 0, "{r:?}");
    assert_eq!(
        r.pairs,
        r.rigid + r.adjacent + r.by_name + r.default_state + r.never + r.always + r.checked
    );
    assert!(r.default_state > 0, "{r:?}");
}

#[test]
fn spheres_cover_the_links_and_agree_with_the_shapes_on_99_percent_of_states() {
    let w = panda(table_and_shelf());
    assert!(w.sphere_count() >= w.link_names().len() && w.sphere_count() < 200);
    for (link, count, solid, union) in w.sphere_report(20_000, 3) {
        assert!(count > 0 && union >= solid && union <= 2.5 * solid, "{link}: {solid} {union}");
    }
    let shapes = w.clone().with_collision_model(CollisionModel::Shapes);
    let spheres = w.with_collision_model(CollisionModel::Spheres);
    let bounds = shapes.bounds().unwrap();
    let mut rng = Rng::seed_from_u64(9);
    let (mut agree, mut both_free, mut both_hit) = (0, 0, 0);
    let total = 3000;
    for _ in 0..total {
        let q: Vec<f64> =
            bounds.lo().iter().zip(bounds.hi()).map(|(l, h)| rng.uniform_range(*l, *h)).collect();
        let (a, b) = (shapes.is_valid(&q), spheres.is_valid(&q));
        // Conservative: a state the spheres accept, the shapes accept.
        assert!(a || !b, "spheres free, shapes in collision at {q:?}: {}", shapes.why_invalid(&q));
        agree += usize::from(a == b);
        both_free += usize::from(a && b);
        both_hit += usize::from(!a && !b);
    }
    assert!(agree * 100 >= 99 * total, "{agree} of {total} agree");
    assert!(both_free > 300 && both_hit > 300, "{both_free} free, {both_hit} colliding");
}

/// Motions checked by a world's batched check and by the dense one.
#[derive(Default)]
struct Tally {
    free: usize,
    blocked: usize,
    /// Free for the dense check, refused by the batched one (a motion grazing an obstacle).
    stricter: usize,
    /// The states each checked.
    fast: u64,
    slow: u64,
}

impl Tally {
    /// The motion from `a` to `b` (when both are free in `w`) by both problems: the batched
    /// check never accepts what the dense one refuses.
    fn compare(
        &mut self,
        w: &RobotWorld,
        (batched, dense): (&Problem<RobotWorld>, &Problem<Discretized<RobotWorld>>),
        a: &[f64],
        b: &[f64],
    ) {
        if !w.is_valid(a) || !w.is_valid(b) {
            return;
        }
        let mut s = vec![0.0; a.len()];
        let x = batched.motion_valid(a, b, &mut s, &mut self.fast);
        let y = dense.motion_valid(a, b, &mut s, &mut self.slow);
        assert!(
            y || !x,
            "{:?}: batched accepts, dense refuses {a:?} to {b:?}",
            w.collision_model()
        );
        self.stricter += usize::from(y && !x);
        if x { self.free += 1 } else { self.blocked += 1 }
    }
}

#[test]
fn batched_motions_never_accept_what_the_dense_check_refuses() {
    let mut rng = Rng::seed_from_u64(21);
    for model in [CollisionModel::Spheres, CollisionModel::Shapes] {
        let w = panda(table_and_shelf()).with_collision_model(model);
        let bounds = w.bounds().unwrap();
        let start = READY.to_vec();
        let goal = READY.to_vec();
        let batched =
            Problem::new(bounds.clone(), w.clone(), start.clone(), goal.clone(), 0.002).unwrap();
        let dense =
            Problem::new(bounds.clone(), Discretized(w.clone()), start, goal, 0.002).unwrap();
        let (mut tally, mut tried) = (Tally::default(), 0);
        while tally.free + tally.blocked < 150 {
            let a = near_ready(&bounds, &mut rng, 0.6);
            let b = near_ready(&bounds, &mut rng, 0.6);
            tried += 1;
            tally.compare(&w, (&batched, &dense), &a, &b);
        }
        let Tally { free, blocked, stricter, fast, slow } = tally;
        assert!(free > 20 && blocked > 20, "{model:?}: {free} free, {blocked} blocked of {tried}");
        assert!(stricter * 20 <= free + blocked, "{model:?}: {stricter} grazing motions refused");
        // The certificate saves most of the states of the free motions.
        // (The sphere model checks 8 states at a time: it may check more of them, not all.)
        let most = if model == CollisionModel::Spheres { 2 } else { 3 };
        assert!(fast * most < slow, "{model:?}: {fast} batched checks, {slow} dense");
    }
}

#[test]
fn rrt_connect_plans_for_the_panda_and_the_path_passes_the_dense_check() {
    // A pillar where the hand passes when the arm turns from one side to the other.
    let scene = table_and_shelf().with_box("pillar", [0.1, 0.1, 0.3], [0.32, 0.0, 0.5]).unwrap();
    let w = panda(scene);
    let (mut start, mut goal) = (READY.to_vec(), READY.to_vec());
    (start[0], goal[0]) = (-1.2, 1.2);
    assert!(!w.is_valid(&READY), "the pillar is in the way");
    let problem =
        Problem::new(w.bounds().unwrap(), w.clone(), start.clone(), goal.clone(), 0.002).unwrap();
    let dense =
        Problem::new(w.bounds().unwrap(), Discretized(w.clone()), start, goal, 0.002).unwrap();
    for seed in 0..5 {
        let plan = rrt_connect(&problem, &PlanOptions { seed, ..PlanOptions::default() });
        assert!(plan.solved, "seed {seed}: {plan:?}");
        assert!(dense.path_valid(&plan.path), "seed {seed}");
        assert_eq!(plan, rrt_connect(&problem, &PlanOptions { seed, ..PlanOptions::default() }));
    }
}

#[test]
fn bad_input_gets_typed_errors() {
    let w = panda(Scene::new());
    let mut q = READY.to_vec();
    q[2] = f64::NAN;
    assert!(!w.is_valid(&q));
    assert!(matches!(w.violation(&q), Err(Error::NotFinite { .. })));
    assert!(w.why_invalid(&q).contains("q[2] is not finite"));
    assert!(!w.is_valid(&READY[..5]));
    assert!(matches!(
        w.violation(&READY[..5]),
        Err(Error::Dimension { expected: 7, found: 5, .. })
    ));
    let mut out = READY.to_vec();
    out[3] = 0.5;
    assert!(w.why_invalid(&out).contains("panda_joint4") && w.why_invalid(&out).contains("limits"));
    let err =
        |o: RobotOptions| RobotWorld::new(panda_model(), Scene::new(), o).unwrap_err().to_string();
    let mut o = options();
    o.disabled_pairs = vec![("panda_link1".into(), "nonesuch".into())];
    assert!(err(o).contains("link \"nonesuch\""));
    let o = RobotOptions { joints: Some(vec!["elbow".into()]), ..options() };
    assert!(err(o).contains("joint \"elbow\""));
    let mut o = options();
    o.fixed[0].1 = f64::INFINITY;
    assert!(err(o).contains("not finite"));
    for bulge in [f64::NAN, 0.0, -0.1, 1.5, f64::INFINITY] {
        let message = err(RobotOptions { sphere_bulge: bulge, ..options() });
        assert!(message.contains("sphere_bulge") && message.contains("(0, 1]"), "{message}");
    }
    // A tighter cover: more spheres, the same answers on the ready pose.
    let tight = RobotWorld::new(
        panda_model(),
        Scene::new(),
        RobotOptions { sphere_bulge: 0.014, ..options() },
    )
    .unwrap();
    assert!(tight.sphere_count() > w.sphere_count() && tight.is_valid(&READY));
    assert!(Scene::new().with_box("b", [0.1, -1.0, 0.1], [0.0; 3]).is_err());
    assert!(Scene::new().with_box("b", [0.1; 3], [0.0, f64::NAN, 0.0]).is_err());
    let twice =
        Scene::new().with_box("b", [0.1; 3], [0.0; 3]).unwrap().with_box("b", [0.1; 3], [1.0; 3]);
    assert!(twice.unwrap_err().to_string().contains("used twice"));
}

#[test]
fn meshes_become_hulls_and_dae_files_are_skipped_with_a_warning() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../description/tests/fixtures/meshes");
    let urdf = format!(
        r#"<robot name="m">
          <link name="base"/>
          <link name="arm">
            <collision><geometry><mesh filename="{dir}/cube_binary.stl" scale="0.1 0.1 0.1"/></geometry></collision>
          </link>
          <link name="tip">
            <collision><geometry><mesh filename="{dir}/model.dae"/></geometry></collision>
            <collision><origin xyz="0 0 0.3"/><geometry><mesh filename="{dir}/wedge.obj" scale="0.1 0.1 0.1"/></geometry></collision>
          </link>
          <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
            <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
          <joint name="j2" type="revolute"><parent link="arm"/><child link="tip"/><origin xyz="0.5 0 0"/>
            <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
        </robot>"#
    );
    let model = read_urdf_str(&urdf, "m.urdf", &UrdfOptions::default()).unwrap().model;
    let scene = Scene::new().with_box("block", [0.05; 3], [0.5, 0.0, 0.3]).unwrap();
    let w = RobotWorld::new(model, scene, RobotOptions::default()).unwrap();
    assert_eq!(w.warnings().len(), 1, "{:?}", w.warnings());
    assert!(
        w.warnings()[0].contains("model.dae")
            && w.warnings()[0].contains("unsupported format, use STL/OBJ")
    );
    assert_eq!(w.link_names(), ["arm", "tip"]);
    // The wedge (a hull 0.3 above the tip joint) is in the block at q = 0, out of it turned away.
    for model in [CollisionModel::Shapes, CollisionModel::Spheres] {
        let w = w.clone().with_collision_model(model);
        assert!(!w.is_valid(&[0.0, 0.0]), "{model:?}");
        assert!(w.why_invalid(&[0.0, 0.0]).contains("\"tip\" touches obstacle \"block\""));
        assert!(w.is_valid(&[1.5, 0.0]), "{model:?}: {}", w.why_invalid(&[1.5, 0.0]));
    }
}

#[test]
fn pruned_checks_give_the_brute_force_validity_and_clearance() {
    // A rotated box and a cylinder too: obstacles whose distance is not their world box's.
    let scene = table_and_shelf()
        .with_obstacle(
            "tilted",
            Solid::Box { size: [0.2, 0.3, 0.1] },
            Pose::new(
                linkwork_geometry::Rotation3::from_euler_angles(0.3, -0.2, 0.7),
                Vector3::new(0.3, -0.4, 0.5),
            ),
        )
        .unwrap();
    let world = panda(scene);
    let reference = world.clone();
    let bounds = world.bounds().unwrap();
    let mut rng = Rng::seed_from_u64(11);
    let mut sample = || -> Vec<f64> {
        bounds.lo().iter().zip(bounds.hi()).map(|(l, h)| rng.uniform_range(*l, *h)).collect()
    };
    let (mut valid, mut invalid, mut limited) = (0, 0, 0);
    for _ in 0..400 {
        let (q, to) = (sample(), sample());
        // A motion of a tenth of the way: speeds of both small and large clearances.
        let b: Vec<f64> = q.iter().zip(&to).map(|(x, y)| x + 0.1 * (y - x)).collect();
        for moving in [false, true] {
            let mut work = world.work.borrow_mut();
            let mut brute = reference.work.borrow_mut();
            check::set_speeds(&world.robot, &mut work, &q, &b);
            check::set_speeds(&reference.robot, &mut brute, &q, &b);
            let fast = check::evaluate(&world, &mut work, &q, moving, 0.75);
            let slow = check::brute_force(&reference, &mut brute, &q, moving, 0.75);
            match (fast, slow) {
                (Ok(r), Ok(s)) => {
                    assert!((r - s).abs() <= 1e-9 * s.max(1e-3), "{q:?}: ρ {r} vs {s}");
                    valid += 1;
                    limited += usize::from(moving && s < 0.74);
                }
                (Err(_), Err(())) => invalid += 1,
                (f, s) => panic!("{q:?} (moving {moving}): pruned {f:?}, brute force {s:?}"),
            }
        }
    }
    assert!(valid >= 100 && invalid >= 100, "{valid} valid, {invalid} invalid");
    assert!(limited >= 50, "only {limited} clearances below the cap");
}

#[test]
fn clearance_speeds_bound_every_sphere_of_real_motions() {
    // Along random motions of the Panda, no sphere centre moves farther from where it was, and
    // no distance between two spheres of a checked pair changes more, than the speeds (global
    // and the state's own) allow.
    let world = panda(Scene::new());
    let robot = world.robot.clone();
    let bounds = world.bounds().unwrap();
    let mut rng = Rng::seed_from_u64(5);
    let centres = |work: &check::Work| -> Vec<Vec<Vector3<f64>>> {
        robot
            .links
            .iter()
            .map(|l| {
                let x = work.data_pose(l.body);
                l.spheres.iter().map(|(c, _)| x.rotation * c + x.translation).collect()
            })
            .collect()
    };
    let (mut compared, mut worst, mut tighter) = (0usize, 0.0f64, 0usize);
    let mut sample = || -> Vec<f64> {
        bounds.lo().iter().zip(bounds.hi()).map(|(l, h)| rng.uniform_range(*l, *h)).collect()
    };
    for n in 0..300 {
        // The first: the arm upright, swung down at the shoulder while turning about the base
        // (the hand starts near the base axis and ends far from it).
        let (q, to) = if n == 0 {
            (vec![0.0, 0.0, 0.0, -0.07, 0.0, 1.5, 0.0], vec![2.5, 1.7, 0.0, -0.07, 0.0, 1.5, 0.0])
        } else {
            (sample(), sample())
        };
        let b = to;
        let mut work = world.work.borrow_mut();
        check::set_speeds(&robot, &mut work, &q, &b);
        check::place(&world, &mut work, &q).unwrap();
        let links: Vec<check::Speed> =
            (0..robot.links.len()).map(|k| check::link_speed_here(&world, &mut work, k)).collect();
        let pairs: Vec<check::Speed> =
            (0..robot.pairs.len()).map(|p| check::pair_speed_here(&world, &mut work, p)).collect();
        tighter += links.iter().filter(|s| s.a < s.v).count();
        let at0 = centres(&work);
        for t in [-0.3, -0.1, 0.01, 0.05, 0.2, 0.5, 1.0] {
            let state: Vec<f64> = q.iter().zip(&b).map(|(x, y)| x + t * (y - x)).collect();
            if check::place(&world, &mut work, &state).is_err() {
                continue; // beyond a joint limit
            }
            let at = centres(&work);
            for (k, speed) in links.iter().enumerate() {
                let fall = speed.fall(f64::abs(t));
                for (p0, p) in at0[k].iter().zip(&at[k]) {
                    let moved = (p - p0).norm();
                    assert!(moved <= fall + 1e-12, "link {k}, t {t}: {moved} > {fall}");
                    worst = worst.max(moved / fall);
                    compared += 1;
                }
            }
            for (p, &(la, lb)) in robot.pairs.iter().enumerate() {
                let fall = pairs[p].fall(f64::abs(t));
                for (a0, a) in at0[la].iter().zip(&at[la]) {
                    for (b0, b) in at0[lb].iter().zip(&at[lb]) {
                        let change = ((a - b).norm() - (a0 - b0).norm()).abs();
                        assert!(change <= fall + 1e-12, "pair {p}, t {t}: {change} > {fall}");
                    }
                }
            }
        }
    }
    assert!(compared > 10_000, "only {compared} sphere motions compared");
    // The bounds are not vacuous: some sphere comes within half of its bound, and the state's
    // own distances are tighter than the global ones for most links.
    assert!(worst > 0.5, "every sphere moved less than {worst} of its bound");
    assert!(tighter > 300 * robot.links.len() / 2, "the local bound was tighter {tighter} times");
}

/// Every kind of obstacle the lanes handle: boxes with the world's axes and turned, a ball, a
/// cylinder, a capsule, and a hull (its world box only).
fn every_kind() -> Scene {
    let turned = linkwork_geometry::Rotation3::from_euler_angles(0.3, -0.2, 0.7);
    table_and_shelf()
        .with_obstacle(
            "tilted",
            Solid::Box { size: [0.2, 0.3, 0.1] },
            Pose::new(turned, Vector3::new(0.3, -0.4, 0.5)),
        )
        .unwrap()
        .with_obstacle(
            "ball",
            Solid::Sphere { radius: 0.1 },
            Pose::translation_xyz(-0.3, -0.3, 0.6),
        )
        .unwrap()
        .with_obstacle(
            "capsule",
            Solid::Capsule { radius: 0.05, length: 0.4 },
            Pose::new(turned, Vector3::new(0.0, 0.5, 0.8)),
        )
        .unwrap()
        .with_obstacle(
            "hull",
            Solid::Convex {
                points: vec![
                    Vector3::new(0.0, 0.0, 0.0),
                    Vector3::new(0.2, 0.0, 0.0),
                    Vector3::new(0.0, 0.2, 0.0),
                    Vector3::new(0.0, 0.0, 0.2),
                ],
            },
            Pose::translation_xyz(0.2, 0.3, 0.9),
        )
        .unwrap()
}

/// The smallest exact distance (m) of the sphere model at `q` over every link–obstacle item
/// and checked pair, by f64 forward kinematics; with `hull` false, the hull obstacles are
/// left out.
fn sphere_clearance(world: &RobotWorld, q: &[f64], hull: bool) -> f64 {
    let robot = &*world.robot;
    let full = world.configuration(q).unwrap();
    let mut data = linkwork_kinematics::Data::new(&robot.model);
    linkwork_kinematics::forward_kinematics(&robot.model, &mut data, &full);
    let spheres: Vec<Vec<(Vector3<f64>, f64)>> = robot
        .links
        .iter()
        .map(|l| {
            let x = &data.joint_in_world[l.body];
            l.spheres.iter().map(|(c, r)| (x.rotation * c + x.translation, *r)).collect()
        })
        .collect();
    let mut d = f64::INFINITY;
    for s in &spheres {
        for o in &world.scene.obstacles {
            if !hull && matches!(o.solid.solid, Solid::Convex { .. }) {
                continue;
            }
            for (c, r) in s {
                let local = o.inverse.rotation * c + o.inverse.translation;
                d = d.min(o.solid.point_distance(&local) - r);
            }
        }
    }
    for &(a, b) in &robot.pairs {
        for (ca, ra) in &spheres[a] {
            for (cb, rb) in &spheres[b] {
                d = d.min((ca - cb).norm() - ra - rb);
            }
        }
    }
    d
}

#[test]
fn lane_distances_agree_with_f64_within_their_error_bound_and_never_call_a_touching_state_free() {
    let world = panda(every_kind());
    let lanes = world.lanes.clone().expect("the Panda's scene fits f32");
    let m = f64::from(lanes.margin);
    assert!(m > 1e-6 && m < 1e-3, "error bound {m} m");
    let robot = &*world.robot;
    let nobs = world.scene.len();
    // Every item, at speed 1: a state's radius is its clearance less the bound.
    let mut items: Vec<lanes::Item> = (0..robot.links.len() * nobs)
        .map(|i| lanes::Item {
            link: (i / nobs) as u32,
            other: (i % nobs) as u32,
            pair: false,
            speed: 0,
        })
        .filter(|it| {
            !matches!(world.scene.obstacles[it.other as usize].solid.solid, Solid::Convex { .. })
        })
        .collect();
    items.extend(robot.pairs.iter().map(|&(a, b)| lanes::Item {
        link: a as u32,
        other: b as u32,
        pair: true,
        speed: 0,
    }));
    let mut work = lanes::LaneWork::new(&lanes, 7);
    let bounds = world.bounds().unwrap();
    let mut rng = Rng::seed_from_u64(5);
    // About the ready pose, where most states are free and some touch.
    let mut sample = || near_ready(&bounds, &mut rng, 0.35);
    let ts: Vec<f64> = (0..lanes::LANES).map(|j| j as f64 / 7.0).collect();
    let caps = vec![1e30; lanes::LANES];
    let (mut compared, mut largest, mut touching, mut hits) = (0, 0.0f64, 0, 0);
    for _ in 0..600 {
        let (a, b) = (sample(), sample());
        let mut inv = [[1.0; 2]];
        let mut speeds = lanes::Speeds { inv: &mut inv, rates: [&[], &[]], step: &[] };
        lanes::check(&lanes, &mut work, &items, &mut speeds, &a, &b, &ts, &caps, false);
        let states: Vec<Vec<f64>> =
            ts.iter().map(|t| a.iter().zip(&b).map(|(x, y)| x + t * (y - x)).collect()).collect();
        if let Some(j) = work.hit {
            // A certain touch is a touch.
            assert!(sphere_clearance(&world, &states[j], false) < 0.0, "{:?}", states[j]);
            hits += 1;
            continue;
        }
        for (j, q) in states.iter().enumerate() {
            let d = sphere_clearance(&world, q, false);
            if d <= 0.0 {
                touching += 1;
                assert!(work.unsure[j], "a touching state ({d} m) called free: {q:?}");
            } else if d > 2.0 * m {
                assert!(!work.unsure[j], "a free state ({d} m) called unsure");
                let error = (f64::from(work.radius[j]) + m - d).abs();
                largest = largest.max(error);
                compared += 1;
            }
        }
    }
    assert!(
        compared > 1000 && hits + touching > 50,
        "{compared} compared, {hits} hits, {touching}"
    );
    // The f32 error is real (a positive control) and well inside the bound.
    assert!(largest > 0.0 && largest < m / 4.0, "largest error {largest} m, bound {m} m");
}

#[test]
fn batched_motions_with_every_obstacle_kind_and_many_obstacles_never_accept_what_dense_refuses() {
    // 100 obstacles of every kind about the arm (more than fit any fixed-size lane table).
    let mut scene = every_kind();
    let mut rng = Rng::seed_from_u64(8);
    for i in 0..100 {
        // Around the arm, not on its base (which never moves).
        let (angle, radius) = (rng.uniform_range(-3.1, 3.1), rng.uniform_range(0.3, 0.9));
        let centre =
            Vector3::new(radius * angle.cos(), radius * angle.sin(), rng.uniform_range(0.0, 1.2));
        let solid = match i % 4 {
            0 => Solid::Box { size: [0.04, 0.06, 0.05] },
            1 => Solid::Sphere { radius: 0.03 },
            2 => Solid::Cylinder { radius: 0.02, length: 0.1 },
            _ => Solid::Capsule { radius: 0.02, length: 0.08 },
        };
        let turn = linkwork_geometry::Rotation3::from_euler_angles(0.1 * f64::from(i), 0.2, -0.3);
        scene = scene.with_obstacle(format!("o{i}"), solid, Pose::new(turn, centre)).unwrap();
    }
    let w = panda(scene);
    assert!(w.lanes.is_some());
    let bounds = w.bounds().unwrap();
    let home = (0..10_000)
        .map(|_| -> Vec<f64> {
            bounds.lo().iter().zip(bounds.hi()).map(|(l, h)| rng.uniform_range(*l, *h)).collect()
        })
        .find(|q| w.is_valid(q))
        .expect("a free state");
    let batched =
        Problem::new(bounds.clone(), w.clone(), home.clone(), home.clone(), 0.002).unwrap();
    let dense =
        Problem::new(bounds.clone(), Discretized(w.clone()), home.clone(), home, 0.002).unwrap();
    let mut tally = Tally::default();
    for _ in 0..20_000 {
        if tally.free + tally.blocked >= 120 {
            break;
        }
        let (a, b) = (near_ready(&bounds, &mut rng, 0.5), near_ready(&bounds, &mut rng, 0.5));
        tally.compare(&w, (&batched, &dense), &a, &b);
    }
    let Tally { free, blocked, stricter, .. } = tally;
    assert!(free > 10 && blocked > 10, "{free} free, {blocked} blocked");
    assert!(stricter * 10 <= free + blocked, "{stricter} grazing motions refused");
}

#[test]
fn a_scene_too_large_for_f32_is_checked_by_the_scalar_check_alone() {
    let far = table_and_shelf().with_box("far away", [1.0; 3], [2e4, 0.0, 0.0]).unwrap();
    let w = panda(far);
    assert!(w.lanes.is_none(), "coordinates beyond 1e4 m stay in f64");
    let near = panda(table_and_shelf());
    assert!(near.lanes.is_some());
    // Both answer the same motions.
    let bounds = w.bounds().unwrap();
    let mut rng = Rng::seed_from_u64(3);
    let (mut checks, mut agree) = (0u64, 0);
    for _ in 0..40 {
        let pick: Vec<f64> =
            bounds.lo().iter().zip(bounds.hi()).map(|(l, h)| rng.uniform_range(*l, *h)).collect();
        let x = w.motion_valid_at(&READY, &pick, 0.02, &mut checks);
        let y = near.motion_valid_at(&READY, &pick, 0.02, &mut checks);
        agree += usize::from(x == y);
    }
    assert!(agree >= 36, "{agree} of 40 agree");
}

#[test]
fn a_motion_to_a_state_in_collision_is_refused_whether_or_not_the_world_checks_its_end() {
    let w = panda(table_and_shelf());
    assert!(
        w.motion_checks_end()
            && !w.clone().with_collision_model(CollisionModel::Shapes).motion_checks_end()
    );
    let bounds = w.bounds().unwrap();
    let mut rng = Rng::seed_from_u64(13);
    let (mut refused, mut short) = (0, 0);
    for model in [CollisionModel::Spheres, CollisionModel::Shapes] {
        let w = w.clone().with_collision_model(model);
        let p =
            Problem::new(bounds.clone(), w.clone(), READY.to_vec(), READY.to_vec(), 0.002).unwrap();
        let mut s = vec![0.0; 7];
        for _ in 0..200 {
            let q: Vec<f64> = bounds
                .lo()
                .iter()
                .zip(bounds.hi())
                .map(|(l, h)| rng.uniform_range(*l, *h))
                .collect();
            if w.is_valid(&q) {
                continue;
            }
            assert!(!p.motion_valid(&READY, &q, &mut s, &mut 0), "{model:?}: a motion into {q:?}");
            // A step too short for any state between: its end alone decides.
            let near: Vec<f64> = q.iter().zip(&READY).map(|(x, r)| x + 1e-9 * (r - x)).collect();
            if !w.is_valid(&near) {
                assert!(
                    !p.motion_valid(&q, &near, &mut s, &mut 0),
                    "{model:?}: a step into {near:?}"
                );
                short += 1;
            }
            refused += 1;
        }
        // Outside the problem's bounds.
        let mut out = READY.to_vec();
        out[0] = bounds.hi()[0] + 0.1;
        assert!(!p.motion_valid(&READY, &out, &mut s, &mut 0));
    }
    assert!(refused > 100 && short > 100, "{refused} refused, {short} short");
}

#[test]
fn degenerate_robots_no_planned_joint_and_a_long_chain_check_motions_without_panic() {
    // No planned joint: states of length 0; every motion is its (free) end.
    let none = RobotOptions {
        joints: Some(Vec::new()),
        allowed_states: Vec::new(),
        self_collision: false,
        ..options()
    };
    let w = RobotWorld::new(panda_model(), Scene::new(), none).unwrap();
    assert_eq!(w.dimension(), 0);
    assert!(w.is_valid(&[]) && w.motion_valid_at(&[], &[], 0.01, &mut 0) == Some(true));
    assert!(w.motion_valid_at(&[0.0], &[], 0.01, &mut 0) == Some(false));
    // A chain of 400 links (each 5 cm, a ball at its end): the lanes' error bound grows with
    // the depth, states go to the scalar check, and the answers stay the dense check's.
    let n = 400;
    let mut urdf = String::from("<robot name=\"chain\"><link name=\"l0\"/>");
    for i in 1..=n {
        urdf += &format!(
            "<link name=\"l{i}\"><collision><geometry><sphere radius=\"0.01\"/></geometry>\
             </collision></link><joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/>\
             <child link=\"l{i}\"/><origin xyz=\"0.05 0 0\"/><axis xyz=\"0 0 1\"/>\
             <limit lower=\"-0.05\" upper=\"0.05\" effort=\"1\" velocity=\"1\"/></joint>",
            i - 1
        );
    }
    urdf += "</robot>";
    let model = read_urdf_str(&urdf, "chain.urdf", &UrdfOptions::default()).unwrap().model;
    let scene = Scene::new().with_box("wall", [0.2, 0.2, 0.2], [5.0, 8.0, 0.0]).unwrap();
    let options = RobotOptions { self_collision: false, ..RobotOptions::default() };
    let w = RobotWorld::new(model, scene, options).unwrap();
    let lanes = w.lanes.clone().expect("a 20 m chain fits f32");
    assert!(lanes.margin > 1e-3, "the bound grows with the depth: {} m", lanes.margin);
    let bounds = w.bounds().unwrap();
    let zero = vec![0.0; n];
    let batched =
        Problem::new(bounds.clone(), w.clone(), zero.clone(), zero.clone(), 0.01).unwrap();
    let dense =
        Problem::new(bounds.clone(), Discretized(w.clone()), zero.clone(), zero, 0.01).unwrap();
    let mut rng = Rng::seed_from_u64(2);
    let mut tally = Tally::default();
    for _ in 0..20 {
        let pick = |rng: &mut Rng| -> Vec<f64> {
            bounds.lo().iter().zip(bounds.hi()).map(|(l, h)| rng.uniform_range(*l, *h)).collect()
        };
        let (a, b) = (pick(&mut rng), pick(&mut rng));
        tally.compare(&w, (&batched, &dense), &a, &b);
    }
    assert!(tally.free + tally.blocked > 0, "no motion compared");
}
