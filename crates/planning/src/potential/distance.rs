//! The shortest distance `ρ(x)` from a point to each obstacle and its gradient `dρ/dx`, exact,
//! for the crate's worlds: closed axis-aligned boxes of any dimension ([`BoxWorld`]), convex
//! polygons ([`PolygonWorld`]) and the walls of the bounds ([`BoundedWorld`]).

use linkwork_geometry::nalgebra::{Point2, Vector2};

use crate::polygon::ConvexPolygon;
use crate::space::{AxisBox, BoxWorld, Discretized};
use crate::visibility::PolygonWorld;

/// A world whose obstacles a potential field can see: for every obstacle, the shortest
/// Euclidean distance `ρ(x)` from a state to it (in the C-space's units) and the gradient
/// `dρ/dx` — the unit vector from the obstacle's nearest point to `x`.
///
/// Inside an obstacle (and on its boundary) `ρ = 0`, and the gradient is the direction out of
/// it by the shortest way (the outward normal of the nearest face or edge), so a caller always
/// gets a unit vector. Implementations must be deterministic.
pub trait ObstacleDistance {
    /// The number of obstacles.
    fn obstacle_count(&self) -> usize;

    /// `ρ(x)` of obstacle `k` (`k < obstacle_count()`), with `dρ/dx` written to `gradient`
    /// (len `x.len()`). An index past the obstacles, or a state of a length the world does not
    /// have, is no obstacle: `+∞` and a zero gradient.
    fn obstacle_distance(&self, k: usize, x: &[f64], gradient: &mut [f64]) -> f64;

    /// The name of obstacle `k`, for error messages.
    fn obstacle_name(&self, k: usize) -> String;
}

/// `gradient` set to zero, the answer for "no such obstacle".
fn no_obstacle(gradient: &mut [f64]) -> f64 {
    gradient.iter_mut().for_each(|g| *g = 0.0);
    f64::INFINITY
}

/// The distance from `x` to the closed box and its gradient (into `gradient`): outside, from
/// the nearest point (`x` clamped into the box); inside or on the boundary, 0 and the outward
/// normal of the nearest face (ties: the lowest coordinate, its lower face first).
pub fn box_distance(b: &AxisBox, x: &[f64], gradient: &mut [f64]) -> f64 {
    if x.len() != b.dimension() || gradient.len() != x.len() {
        return no_obstacle(gradient);
    }
    let mut squared = 0.0;
    for (((g, xi), lo), hi) in gradient.iter_mut().zip(x).zip(b.lo()).zip(b.hi()) {
        *g = xi - xi.clamp(*lo, *hi);
        squared += *g * *g;
    }
    if squared > 0.0 {
        let rho = squared.sqrt();
        gradient.iter_mut().for_each(|g| *g /= rho);
        return rho;
    }
    // Inside (or on a face): the face of least depth.
    let mut best = (f64::INFINITY, 0usize, -1.0);
    for (i, (xi, (lo, hi))) in x.iter().zip(b.lo().iter().zip(b.hi())).enumerate() {
        for (depth, sign) in [(xi - lo, -1.0), (hi - xi, 1.0)] {
            if depth < best.0 {
                best = (depth, i, sign);
            }
        }
    }
    gradient.iter_mut().for_each(|g| *g = 0.0);
    if let Some(g) = gradient.get_mut(best.1) {
        *g = best.2;
    }
    0.0
}

/// The distance from `p` to the convex polygon (closed) and its gradient: outside, from the
/// nearest point of its edges; inside or on the boundary, 0 and the outward normal of the
/// nearest edge. A degenerate polygon (a segment or a point) has no inside.
pub fn polygon_distance(polygon: &ConvexPolygon, p: &Point2<f64>) -> (f64, Vector2<f64>) {
    let v = polygon.vertices();
    let n = v.len();
    let Some(first) = v.first() else { return (f64::INFINITY, Vector2::zeros()) };
    if n == 1 {
        let d = p - first;
        let rho = d.norm();
        return if rho > 0.0 { (rho, d / rho) } else { (0.0, Vector2::x()) };
    }
    // Nearest point over the edges (for a segment, its one edge twice).
    let (mut best, mut nearest) = (f64::INFINITY, *first);
    // The signed distance of p beyond each edge's line (positive outside), and the edge.
    let (mut least_depth, mut normal) = (f64::INFINITY, Vector2::x());
    let mut inside = n >= 3;
    for i in 0..n {
        let (a, b) = (&v[i], &v[(i + 1) % n]);
        let ab = b - a;
        let len2 = ab.norm_squared();
        let t = if len2 > 0.0 { ((p - a).dot(&ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
        let q = a + ab * t;
        let d = (p - q).norm();
        if d < best {
            best = d;
            nearest = q;
        }
        if len2 > 0.0 {
            // Counter-clockwise: the outward normal is the edge turned clockwise.
            let out = Vector2::new(ab.y, -ab.x) / len2.sqrt();
            let beyond = (p - a).dot(&out);
            if beyond > 0.0 {
                inside = false;
            }
            if -beyond < least_depth {
                least_depth = -beyond;
                normal = out;
            }
        }
    }
    if inside || best == 0.0 {
        return (0.0, normal);
    }
    (best, (p - nearest) / best)
}

impl ObstacleDistance for BoxWorld {
    fn obstacle_count(&self) -> usize {
        self.obstacles().len()
    }

    fn obstacle_distance(&self, k: usize, x: &[f64], gradient: &mut [f64]) -> f64 {
        match self.obstacles().get(k) {
            Some((_, b)) => box_distance(b, x, gradient),
            None => no_obstacle(gradient),
        }
    }

    fn obstacle_name(&self, k: usize) -> String {
        self.obstacles().get(k).map_or_else(|| format!("#{k}"), |(n, _)| format!("\"{n}\""))
    }
}

impl ObstacleDistance for PolygonWorld {
    fn obstacle_count(&self) -> usize {
        self.obstacles().len()
    }

    fn obstacle_distance(&self, k: usize, x: &[f64], gradient: &mut [f64]) -> f64 {
        match (self.obstacles().get(k), x, &mut *gradient) {
            (Some((_, polygon)), [px, py], [gx, gy]) => {
                let (rho, g) = polygon_distance(polygon, &Point2::new(*px, *py));
                (*gx, *gy) = (g.x, g.y);
                rho
            }
            _ => no_obstacle(gradient),
        }
    }

    fn obstacle_name(&self, k: usize) -> String {
        self.obstacles().get(k).map_or_else(|| format!("#{k}"), |(n, _)| format!("\"{n}\""))
    }
}

impl<V: ObstacleDistance> ObstacleDistance for Discretized<V> {
    fn obstacle_count(&self) -> usize {
        self.0.obstacle_count()
    }

    fn obstacle_distance(&self, k: usize, x: &[f64], gradient: &mut [f64]) -> f64 {
        self.0.obstacle_distance(k, x, gradient)
    }

    fn obstacle_name(&self, k: usize) -> String {
        self.0.obstacle_name(k)
    }
}

/// A world's obstacles and, if `walls` is given, the walls of those bounds as obstacles too:
/// after the world's obstacles come the half-spaces `x_i ≤ lo_i` and `x_i ≥ hi_i` of every
/// coordinate `i` (obstacle `n + 2i` and `n + 2i + 1`, `n` the world's count), whose distances
/// are `x_i − lo_i` and `hi_i − x_i` (0 outside the bounds) with gradients `+e_i` and `−e_i`.
///
/// Why walls: a robot is pushed away from the edges of its space as from any obstacle, so the
/// descent does not run along them — the usual choice for a bounded workspace. Each wall is its
/// own obstacle (the distance to the union of the walls would be the least of them, which is
/// not differentiable where two are equally near).
#[derive(Debug, Clone, Copy)]
pub struct BoundedWorld<'a, W: ?Sized> {
    /// The obstacles.
    pub world: &'a W,
    /// The bounds whose walls are obstacles too; `None`: none.
    pub walls: Option<&'a AxisBox>,
}

impl<W: ObstacleDistance + ?Sized> ObstacleDistance for BoundedWorld<'_, W> {
    fn obstacle_count(&self) -> usize {
        self.world.obstacle_count() + self.walls.map_or(0, |b| 2 * b.dimension())
    }

    fn obstacle_distance(&self, k: usize, x: &[f64], gradient: &mut [f64]) -> f64 {
        let n = self.world.obstacle_count();
        if k < n {
            return self.world.obstacle_distance(k, x, gradient);
        }
        let Some(bounds) = self.walls else { return no_obstacle(gradient) };
        let (i, upper) = ((k - n) / 2, (k - n) % 2 == 1);
        if i >= bounds.dimension() || x.len() != bounds.dimension() || gradient.len() != x.len() {
            return no_obstacle(gradient);
        }
        gradient.iter_mut().for_each(|g| *g = 0.0);
        if upper {
            gradient[i] = -1.0;
            (bounds.hi()[i] - x[i]).max(0.0)
        } else {
            gradient[i] = 1.0;
            (x[i] - bounds.lo()[i]).max(0.0)
        }
    }

    fn obstacle_name(&self, k: usize) -> String {
        let n = self.world.obstacle_count();
        if k < n {
            return self.world.obstacle_name(k);
        }
        let (i, upper) = ((k - n) / 2, (k - n) % 2 == 1);
        let value = self.walls.and_then(|b| if upper { b.hi() } else { b.lo() }.get(i).copied());
        let side = if upper { "upper" } else { "lower" };
        format!("the bounds' {side} wall x{i} = {}", value.unwrap_or(f64::NAN))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use linkwork_geometry::random::Rng;

    /// The least distance from `x` to the points of `samples`, and the unit vector from the
    /// nearest one to `x`.
    fn brute(samples: &[Vec<f64>], x: &[f64]) -> (f64, Vec<f64>) {
        let mut best = (f64::INFINITY, Vec::new());
        for s in samples {
            let d = crate::space::distance(s, x);
            if d < best.0 {
                best = (d, x.iter().zip(s).map(|(a, b)| (a - b) / d).collect());
            }
        }
        best
    }

    /// Points on the boundary of a box, `per_axis` along each axis of every face.
    fn box_boundary(b: &AxisBox, per_axis: usize) -> Vec<Vec<f64>> {
        let d = b.dimension();
        let mut out = Vec::new();
        for face in 0..2 * d {
            let (axis, upper) = (face / 2, face % 2 == 1);
            let free: Vec<usize> = (0..d).filter(|&i| i != axis).collect();
            for idx in 0..per_axis.pow(free.len() as u32) {
                let mut q = vec![0.0; d];
                q[axis] = if upper { b.hi()[axis] } else { b.lo()[axis] };
                let mut rest = idx;
                for &i in &free {
                    let t = (rest % per_axis) as f64 / (per_axis - 1) as f64;
                    rest /= per_axis;
                    q[i] = b.lo()[i] + t * (b.hi()[i] - b.lo()[i]);
                }
                out.push(q);
            }
        }
        out
    }

    #[test]
    fn box_distances_and_gradients_match_dense_boundary_sampling() {
        let mut rng = Rng::seed_from_u64(3);
        let mut outside = 0;
        for (d, per_axis) in [(2usize, 4001usize), (3, 201)] {
            let lo: Vec<f64> = (0..d).map(|_| rng.uniform_range(-1.0, 0.0)).collect();
            let hi: Vec<f64> = lo.iter().map(|l| l + rng.uniform_range(0.5, 2.0)).collect();
            let b = AxisBox::new("b", lo, hi).unwrap();
            let samples = box_boundary(&b, per_axis);
            // The samples' spacing: a sampled distance is above the exact one by at most half
            // the diagonal of a sample cell.
            let spacing =
                (0..d).map(|i| b.hi()[i] - b.lo()[i]).fold(0.0, f64::max) / (per_axis - 1) as f64;
            let slack = 0.5 * spacing * (d as f64).sqrt();
            let mut g = vec![0.0; d];
            for _ in 0..60 {
                let x: Vec<f64> = (0..d).map(|_| rng.uniform_range(-3.0, 3.0)).collect();
                let rho = box_distance(&b, &x, &mut g);
                let norm = g.iter().map(|v| v * v).sum::<f64>().sqrt();
                assert!((norm - 1.0).abs() < 1e-12, "the gradient is a unit vector: {g:?}");
                if b.contains(&x) {
                    assert_eq!(rho, 0.0);
                    continue;
                }
                outside += 1;
                let (sampled, dir) = brute(&samples, &x);
                assert!(rho <= sampled + 1e-12 && sampled - rho <= slack, "{rho} vs {sampled}");
                if rho > 0.2 {
                    // A direction to a sample within `slack` of the nearest point.
                    let err = g.iter().zip(&dir).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
                    assert!(err < 2.0 * slack / rho + 1e-9, "gradient {g:?} vs {dir:?}");
                }
            }
        }
        assert!(outside > 60, "{outside} points outside");
        // Inside: zero distance, the nearest face's outward normal.
        let b = AxisBox::new("b", vec![0.0, 0.0, 0.0], vec![4.0, 2.0, 1.0]).unwrap();
        let mut g = vec![0.0; 3];
        assert_eq!(box_distance(&b, &[1.0, 1.7, 0.4], &mut g), 0.0);
        assert_eq!(g, vec![0.0, 1.0, 0.0]);
        assert_eq!(box_distance(&b, &[3.9, 1.0, 0.5], &mut g), 0.0);
        assert_eq!(g, vec![1.0, 0.0, 0.0]);
        assert_eq!(box_distance(&b, &[1.0, 1.0, 0.0], &mut g), 0.0);
        assert_eq!(g, vec![0.0, 0.0, -1.0]);
        // Wrong lengths are no obstacle.
        assert_eq!(box_distance(&b, &[1.0, 1.0], &mut g), f64::INFINITY);
        assert_eq!(g, vec![0.0; 3]);
    }

    #[test]
    fn polygon_distances_and_gradients_match_dense_boundary_sampling() {
        let mut rng = Rng::seed_from_u64(5);
        let (mut outside, mut inside) = (0, 0);
        for _ in 0..12 {
            let pts: Vec<Point2<f64>> = (0..6)
                .map(|_| Point2::new(rng.uniform_range(-1.0, 1.0), rng.uniform_range(-1.0, 1.0)))
                .collect();
            let polygon = ConvexPolygon::hull(&pts).unwrap();
            let v = polygon.vertices();
            let per_edge = 4000;
            let samples: Vec<Vec<f64>> = (0..v.len())
                .flat_map(|i| {
                    let (a, b) = (v[i], v[(i + 1) % v.len()]);
                    (0..per_edge).map(move |k| {
                        let q = a + (b - a) * (k as f64 / per_edge as f64);
                        vec![q.x, q.y]
                    })
                })
                .collect();
            let world = PolygonWorld::new().with_obstacle("p", polygon.clone()).unwrap();
            let mut g = vec![0.0; 2];
            for _ in 0..20 {
                let x = [rng.uniform_range(-2.0, 2.0), rng.uniform_range(-2.0, 2.0)];
                let rho = world.obstacle_distance(0, &x, &mut g);
                assert!((g[0].hypot(g[1]) - 1.0).abs() < 1e-12);
                if polygon.contains(&Point2::new(x[0], x[1])) {
                    assert_eq!(rho, 0.0);
                    inside += 1;
                    continue;
                }
                outside += 1;
                let longest = (0..v.len()).map(|i| (v[(i + 1) % v.len()] - v[i]).norm());
                let slack = 0.5 * longest.fold(0.0, f64::max) / per_edge as f64;
                let (sampled, dir) = brute(&samples, &x);
                assert!(rho <= sampled + 1e-12 && sampled - rho <= slack, "{rho} vs {sampled}");
                if rho > 0.1 {
                    let err = (g[0] - dir[0]).abs().max((g[1] - dir[1]).abs());
                    assert!(err < 2.0 * slack / rho + 1e-9, "gradient {g:?} vs {dir:?}");
                }
            }
        }
        assert!(outside > 100 && inside > 5, "{outside} outside, {inside} inside");
        // Inside a square: the outward normal of the nearest edge.
        let square =
            ConvexPolygon::rectangle(Point2::new(0.0, 0.0), Point2::new(2.0, 2.0)).unwrap();
        assert_eq!(
            polygon_distance(&square, &Point2::new(1.5, 1.0)),
            (0.0, Vector2::new(1.0, 0.0))
        );
        assert_eq!(
            polygon_distance(&square, &Point2::new(1.0, 0.2)),
            (0.0, Vector2::new(0.0, -1.0))
        );
        let (rho, g) = polygon_distance(&square, &Point2::new(5.0, 6.0));
        assert!((rho - 5.0).abs() < 1e-15 && (g - Vector2::new(0.6, 0.8)).norm() < 1e-15);
    }

    #[test]
    fn the_walls_of_the_bounds_are_half_spaces() {
        let bounds = AxisBox::new("bounds", vec![0.0, -1.0], vec![10.0, 4.0]).unwrap();
        let world = BoxWorld::new(2)
            .with_obstacle("b", AxisBox::new("b", vec![4.0, 1.0], vec![5.0, 2.0]).unwrap())
            .unwrap();
        let walled = BoundedWorld { world: &world, walls: Some(&bounds) };
        assert_eq!(walled.obstacle_count(), 5);
        let mut g = vec![0.0; 2];
        let x = [3.0, 0.5];
        // The box: nearest point (4, 1).
        let rho = walled.obstacle_distance(0, &x, &mut g);
        assert!((rho - 1.25f64.sqrt()).abs() < 1e-15);
        assert!((g[0] + 1.0 / rho).abs() < 1e-15 && (g[1] + 0.5 / rho).abs() < 1e-15);
        for (k, (rho, grad)) in [
            (1, (3.0, [1.0, 0.0])),
            (2, (7.0, [-1.0, 0.0])),
            (3, (1.5, [0.0, 1.0])),
            (4, (3.5, [0.0, -1.0])),
        ] {
            assert_eq!(walled.obstacle_distance(k, &x, &mut g), rho, "wall {k}");
            assert_eq!(g, grad.to_vec(), "wall {k}");
        }
        assert_eq!(walled.obstacle_distance(5, &x, &mut g), f64::INFINITY);
        assert_eq!(walled.obstacle_name(4), "the bounds' upper wall x1 = 4");
        assert_eq!(walled.obstacle_name(0), "\"b\"");
        let open = BoundedWorld { world: &world, walls: None };
        assert_eq!(open.obstacle_count(), 1);
    }
}
