//! The lanes' distances: spheres to boxes and solids, and between the spheres of two links.

// `!(x > y)` throughout: a NaN distance must count as near, never as apart.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::{
    LANES, Lane, LaneModel, LaneWork, Shape, abs, add, max0, min, mul, norm3, splat, sqrt, sub,
};

/// The squared distance from the points `p` to the box `[lo, hi]` (0 inside).
#[inline(always)]
pub(super) fn box_distance2(p: &[Lane; 3], lo: &[f32; 3], hi: &[f32; 3]) -> Lane {
    let d: [Lane; 3] = build!(3, |a| {
        build!(LANES, |j| {
            let x = (lo[a] - p[a][j]).max(p[a][j] - hi[a]);
            if x > 0.0 { x } else { 0.0 }
        })
    });
    add(add(mul(d[0], d[0]), mul(d[1], d[1])), mul(d[2], d[2]))
}

/// The smallest distance of link `k`'s spheres to obstacle `o` (negative when they overlap);
/// spheres of a box with the world's axes farther than `limit` (per lane) in every lane are
/// left out (∞ when all are: every sphere is then beyond `limit`).
#[inline(always)]
pub(super) fn obstacle_distance(
    lanes: &LaneModel,
    work: &LaneWork,
    k: usize,
    o: usize,
    limit: Lane,
) -> Lane {
    let link = &lanes.links[k];
    let ob = &lanes.obstacles[o];
    let mut d = splat(f32::INFINITY);
    for (c, r) in work.centres[k].iter().zip(&link.radii) {
        let this = match ob.shape {
            Shape::WorldBox => {
                // A sphere farther than `limit` in every lane cannot matter: no root for it.
                let d2 = box_distance2(c, &ob.lo, &ob.hi);
                let mut close = false;
                for j in 0..LANES {
                    let to = r + limit[j];
                    close |= !(d2[j] > to * to);
                }
                if !close {
                    continue;
                }
                sqrt(d2)
            }
            shape => {
                let local: [Lane; 3] = build!(3, |row| {
                    let (r0, r1, r2) = (ob.r[3 * row], ob.r[3 * row + 1], ob.r[3 * row + 2]);
                    build!(LANES, |j| r0 * c[0][j] + r1 * c[1][j] + r2 * c[2][j] + ob.t[row])
                });
                solid_distance(shape, &local)
            }
        };
        d = min(d, sub(this, splat(*r)));
    }
    d
}

/// The signed distance from the points `p` (in the solid's frame) to `shape`.
#[inline(always)]
fn solid_distance(shape: Shape, p: &[Lane; 3]) -> Lane {
    match shape {
        Shape::Box(h) => {
            let q: [Lane; 3] = build!(3, |a| sub(abs(p[a]), splat(h[a])));
            let outside = norm3(max0(q[0]), max0(q[1]), max0(q[2]));
            let inside: Lane = build!(LANES, |j| {
                let m = q[0][j].max(q[1][j]).max(q[2][j]);
                if m < 0.0 { m } else { 0.0 }
            });
            add(outside, inside)
        }
        Shape::Ball(r) => sub(norm3(p[0], p[1], p[2]), splat(r)),
        Shape::Cylinder(r, h) => {
            let radial = sub(sqrt(add(mul(p[0], p[0]), mul(p[1], p[1]))), splat(r));
            let axial = sub(abs(p[2]), splat(h));
            let (a, b) = (max0(radial), max0(axial));
            let outside = sqrt(add(mul(a, a), mul(b, b)));
            let inside: Lane = build!(LANES, |j| {
                let m = radial[j].max(axial[j]);
                if m < 0.0 { m } else { 0.0 }
            });
            add(outside, inside)
        }
        Shape::Capsule(r, h) => {
            let z: Lane = build!(LANES, |j| p[2][j].clamp(-h, h));
            sub(norm3(p[0], p[1], sub(p[2], z)), splat(r))
        }
        // Not reached (handled by the caller); the box is a lower bound anyway.
        Shape::WorldBox => splat(f32::NEG_INFINITY),
    }
}

/// The indices of the spheres `of` (centres, radii) that come within `limit` of the sphere
/// about `centre` of radius `reach` in some lane.
#[inline(always)]
fn near(
    of: &[[Lane; 3]],
    radii: &[f32],
    centre: &[Lane; 3],
    reach: f32,
    limit: &Lane,
    out: &mut Vec<usize>,
) {
    out.clear();
    for (i, (c, r)) in of.iter().zip(radii).enumerate() {
        let (dx, dy, dz) = (sub(c[0], centre[0]), sub(c[1], centre[1]), sub(c[2], centre[2]));
        let gap2 = add(add(mul(dx, dx), mul(dy, dy)), mul(dz, dz));
        let mut close = false;
        for j in 0..LANES {
            // `gap − (r + reach) > limit`, squared (`limit ≥ 0`).
            let to = r + reach + limit[j];
            close |= !(gap2[j] > to * to);
        }
        if close {
            out.push(i);
        }
    }
}

/// The smallest distance between the spheres of links `a` and `b` that come within `limit`
/// (per lane) of the other link's bounding sphere; ∞ when none does (every sphere pair is then
/// farther apart than `limit`).
#[inline(always)]
pub(super) fn pair_distance(
    lanes: &LaneModel,
    work: &mut LaneWork,
    a: usize,
    b: usize,
    limit: Lane,
) -> Lane {
    let (la, lb) = (&lanes.links[a], &lanes.links[b]);
    let LaneWork { centres, bound, near_a, near_b, .. } = work;
    let (ca, cb) = (&centres[a], &centres[b]);
    near(ca, &la.radii, &bound[b], lb.bound_radius, &limit, near_a);
    near(cb, &lb.radii, &bound[a], la.bound_radius, &limit, near_b);
    let mut d = splat(f32::INFINITY);
    for &i in near_a.iter() {
        let (p, ra) = (&ca[i], la.radii[i]);
        for &k in near_b.iter() {
            let (q, rb) = (&cb[k], lb.radii[k]);
            let gap = norm3(sub(p[0], q[0]), sub(p[1], q[1]), sub(p[2], q[2]));
            d = min(d, sub(gap, splat(ra + rb)));
        }
    }
    d
}
