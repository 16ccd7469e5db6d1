//! `Trajectory::sample_into` allocates nothing, for every generator (counting global allocator).
#![allow(missing_docs, clippy::unwrap_used)]

use linkwork_geometry::testing::{CountingAllocator, allocations_during};
use linkwork_trajectory::*;

#[global_allocator]
static ALLOCATOR: CountingAllocator = CountingAllocator;

#[test]
fn sampling_allocates_nothing() {
    let q0 = [0.0, 0.5, -1.0];
    let q1 = [1.2, -0.3, 0.4];
    let (vm, am) = ([1.0, 2.0, 1.5], [2.0, 4.0, 3.0]);
    let limits =
        JerkLimits { velocity: vm.to_vec(), acceleration: am.to_vec(), jerk: vec![10.0; 3] };
    let waypoints = vec![q0.to_vec(), vec![0.5, 0.0, 0.0], q1.to_vec()];
    let control: Vec<Vec<f64>> =
        (0..20).map(|i| vec![(i as f64).sin(), 0.1 * i as f64, 1.0]).collect();
    let trajectories: Vec<Box<dyn Trajectory>> = vec![
        Box::new(LinearInterpolation::new(&q0, &q1, &vm, 0.01).unwrap()),
        Box::new(TrapezoidMove::rest_to_rest(&q0, &q1, &vm, &am, Synchronization::Time).unwrap()),
        Box::new(JerkLimited::rest_to_rest(&q0, &q1, &limits, Synchronization::Time).unwrap()),
        Box::new(
            PolynomialSegment::quintic(
                (&q0, &[0.0; 3], &[0.0; 3]),
                (&q1, &[0.0; 3], &[0.0; 3]),
                2.0,
            )
            .unwrap(),
        ),
        Box::new(FormalTime::new(&q0, &q1, 1.5, Blend::Quintic).unwrap()),
        Box::new(
            CubicSpline::new(
                &waypoints,
                &[0.0, 1.0, 2.0],
                WaypointVelocities::continuous_at_rest(3),
            )
            .unwrap(),
        ),
        Box::new(Bezier::new(&control, 2.0).unwrap()),
        Box::new(BSpline::interpolate(&waypoints, &[0.0, 1.0, 2.0], 3).unwrap()),
        Box::new(
            Concatenation::new(
                vec![
                    Box::new(
                        TrapezoidMove::rest_to_rest(&q0, &q1, &vm, &am, Synchronization::Phase)
                            .unwrap(),
                    ),
                    Box::new(
                        TrapezoidMove::rest_to_rest(&q1, &q0, &vm, &am, Synchronization::Phase)
                            .unwrap(),
                    ),
                ],
                1e-12,
            )
            .unwrap(),
        ),
    ];
    for (i, t) in trajectories.iter().enumerate() {
        let mut s = Sample::zeros(t.dim());
        let count = allocations_during(|| {
            for k in 0..=100 {
                t.sample_into(t.duration() * k as f64 / 100.0, &mut s);
            }
        });
        assert_eq!(count, 0, "trajectory {i} allocated {count} times while sampling");
    }
}
