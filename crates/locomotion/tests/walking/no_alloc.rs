//! The per-tick paths allocate nothing: a preview-control step, a DCM reference sample and its
//! feedback, a plan's lookups and a pattern's targets (counting allocator, with a positive
//! control that the counter counts).

use linkwork_geometry::nalgebra::Point2;
use linkwork_geometry::testing::allocations_during;
use linkwork_locomotion::dcm::{DcmFeedback, DcmReference};
use linkwork_locomotion::footsteps::{FootstepPlan, GaitParams};
use linkwork_locomotion::preview::{PreviewController, PreviewGains, PreviewParams};
use linkwork_locomotion::{Lipm, WalkingPattern};

#[test]
fn per_tick_paths_allocate_nothing() {
    let plan = FootstepPlan::straight(4, 0.3, GaitParams::default()).unwrap();
    let reference = plan.sample_zmp(0.005).unwrap();
    let gains = PreviewGains::new(PreviewParams::default()).unwrap();
    let mut preview = PreviewController::new(gains, reference[0]).unwrap();
    let lipm = Lipm::new(0.814).unwrap();
    let dcm = DcmReference::new(plan.clone(), lipm);
    let feedback = DcmFeedback::new(&lipm, 3.0, 0.005).unwrap();
    let support = plan.support_at(2.5).unwrap();
    let pattern = WalkingPattern::new(plan.clone(), PreviewParams::default()).unwrap();
    let mut sink = 0.0;
    let n = allocations_during(|| {
        for k in 0..reference.len() - 1 {
            let t = k as f64 * 0.005;
            sink += preview.step(&reference[k..]).unwrap().zmp.x;
            let (now, next) = (dcm.at(t), dcm.at(t + 0.005));
            let (p, _) = feedback.zmp(&now.xi, &now, &next, &support).unwrap();
            sink += p.x + plan.zmp_reference(t).y + plan.feet_at(t)[0].position[2];
            sink += pattern.targets(k).com.x + support.nearest(&Point2::new(9.0, 9.0)).unwrap().x;
        }
    });
    assert!(sink.is_finite());
    assert_eq!(n, 0, "{n} allocations");
    // A positive control: building the support polygon allocates.
    assert!(allocations_during(|| drop(plan.support_at(2.5).unwrap())) > 0);
}
