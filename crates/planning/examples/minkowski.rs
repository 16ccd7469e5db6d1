//! The Minkowski sum and difference of lecture 11, exactly as the notes compute them: the
//! square A and the triangle B, the twelve pairwise sums, their convex hull
//! conv{A ⊕ B} = {(−3,1), (1,1), (1,3), (−1,4), (−3,4)}, the difference
//! conv{A ⊖ B} = {(1,−1), (3,−2), (5,−2), (5,1), (1,1)}, and the collision test "the Minkowski
//! difference contains the origin" as B moves onto A.
//!
//! Checks: both hulls as the notes list them (up to where the list starts), no collision where
//! the notes place B, a collision once B is moved by (2.5, −0.5).
#![allow(clippy::print_stdout)]

use linkwork_geometry::nalgebra::{Point2, Vector2};
use linkwork_planning::ConvexPolygon;
use linkwork_planning::polygon::pairwise_sums;

fn show(points: &[Point2<f64>]) -> String {
    let items: Vec<String> = points.iter().map(|p| format!("({}, {})", p.x, p.y)).collect();
    format!("{{{}}}", items.join(", "))
}

/// Whether `a` is `b` up to a rotation of the list.
fn same_cycle(a: &[Point2<f64>], b: &[Point2<f64>]) -> bool {
    a.len() == b.len() && (0..a.len()).any(|k| (0..a.len()).all(|i| a[(i + k) % a.len()] == b[i]))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p = |x: f64, y: f64| Point2::new(x, y);
    let a = [p(0.0, 0.0), p(2.0, 0.0), p(2.0, 2.0), p(0.0, 2.0)];
    let b = [p(-1.0, 1.0), p(-3.0, 2.0), p(-3.0, 1.0)];
    println!("A = {}", show(&a));
    println!("B = {}", show(&b));
    println!("A ⊕ B (pairwise) = {}", show(&pairwise_sums(&a, &b)));
    let (pa, pb) = (ConvexPolygon::hull(&a)?, ConvexPolygon::hull(&b)?);
    let sum = pa.minkowski_sum(&pb);
    let difference = pa.minkowski_difference(&pb);
    println!("conv{{A ⊕ B}} = {}", show(sum.vertices()));
    println!("conv{{A ⊖ B}} = {}", show(difference.vertices()));
    let notes_sum = [p(-3.0, 1.0), p(1.0, 1.0), p(1.0, 3.0), p(-1.0, 4.0), p(-3.0, 4.0)];
    let notes_difference = [p(1.0, -1.0), p(3.0, -2.0), p(5.0, -2.0), p(5.0, 1.0), p(1.0, 1.0)];
    assert!(same_cycle(sum.vertices(), &notes_sum), "the sum differs from the notes'");
    assert!(same_cycle(difference.vertices(), &notes_difference), "the difference differs");
    println!("both as in the notes");
    // Collision: the difference contains the origin.
    println!("A and B collide: {}", pa.collides(&pb));
    assert!(!pa.collides(&pb));
    let moved = pb.translated(&Vector2::new(2.5, -0.5));
    println!(
        "B moved by (2.5, −0.5) = {}: collide {}, A ⊖ B contains the origin {}",
        show(moved.vertices()),
        pa.collides(&moved),
        pa.minkowski_difference(&moved).contains(&Point2::origin())
    );
    assert!(pa.collides(&moved));
    Ok(())
}
