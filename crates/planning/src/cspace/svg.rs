//! Pictures of a 2-D C-space map and of a chain's workspace, as SVG text (and the map as a PGM
//! image): plain strings, no dependency. The picture's x axis is joint 1 (or the workspace x),
//! its y axis points up (joint 2, the workspace y).

use std::fmt::Write;

use linkwork_geometry::nalgebra::Point2;

use super::chain::ChainWorld;
use super::grid::CSpaceMap;
use crate::error::{Error, Result};

/// The picture's longest side (px).
const SIDE: f64 = 720.0;
/// The margin round the picture (px).
const MARGIN: f64 = 30.0;

fn check_2d(map: &CSpaceMap) -> Result<(usize, usize)> {
    match map.grid().axes() {
        [a, b] => Ok((a.cells, b.cells)),
        axes => Err(Error::Dimension {
            what: "C-space map picture".into(),
            expected: 2,
            found: axes.len(),
        }),
    }
}

/// The 2-D map as SVG: free cells white, occupied ones dark grey (a row's run of occupied cells
/// is one rectangle), joint 1 to the right and joint 2 up, with `path` (states of 2 joints,
/// rad; unwrapped angles are taken back into the range, the line broken where it crosses a
/// seam) in red from a green start to a blue goal. `path` may be empty.
///
/// # Errors
/// [`Error::Dimension`] for a map that is not 2-D or a path state that has not 2 values.
pub fn map_svg(map: &CSpaceMap, path: &[Vec<f64>]) -> Result<String> {
    let (n0, n1) = check_2d(map)?;
    if let Some(q) = path.iter().find(|q| q.len() != 2) {
        return Err(Error::Dimension { what: "path state".into(), expected: 2, found: q.len() });
    }
    let s = SIDE / n0.max(n1) as f64;
    let (w, h) = (n0 as f64 * s, n1 as f64 * s);
    let mut out = String::with_capacity(64 * 1024);
    let _ = write!(
        out,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="{x0} {x0} {W} {H}">
<rect x="0" y="0" width="{w}" height="{h}" fill="#ffffff" stroke="#000000"/>
<g fill="#404040" shape-rendering="crispEdges">
"##,
        W = w + 2.0 * MARGIN,
        H = h + 2.0 * MARGIN,
        x0 = -MARGIN,
    );
    let grid = map.grid();
    for j in 0..n1 {
        let mut i = 0;
        while i < n0 {
            let occupied = |i: usize| grid.index(&[i, j]).is_some_and(|c| map.is_occupied(c));
            if !occupied(i) {
                i += 1;
                continue;
            }
            let first = i;
            while i < n0 && occupied(i) {
                i += 1;
            }
            let _ = writeln!(
                out,
                r#"<rect x="{:.3}" y="{:.3}" width="{:.3}" height="{:.3}"/>"#,
                first as f64 * s,
                (n1 - 1 - j) as f64 * s,
                (i - first) as f64 * s,
                s
            );
        }
    }
    out.push_str("</g>\n");
    let axes = grid.axes();
    let to_px = |q: &[f64]| {
        let u = |k: usize| {
            let a = &axes[k];
            let v = if a.wrap { a.lo + (q[k] - a.lo).rem_euclid(a.hi - a.lo) } else { q[k] };
            (v - a.lo) / (a.hi - a.lo)
        };
        (u(0) * w, (1.0 - u(1)) * h)
    };
    if !path.is_empty() {
        out.push_str(r##"<path fill="none" stroke="#d00000" stroke-width="2" d=""##);
        let mut last: Option<(f64, f64)> = None;
        for q in path {
            let (x, y) = to_px(q);
            let jump =
                last.is_none_or(|(lx, ly)| (x - lx).abs() > w / 2.0 || (y - ly).abs() > h / 2.0);
            let _ = write!(out, "{}{x:.2} {y:.2} ", if jump { "M" } else { "L" });
            last = Some((x, y));
        }
        out.push_str("\"/>\n");
        for (q, colour) in [(&path[0], "#00a000"), (&path[path.len() - 1], "#0000d0")] {
            let (x, y) = to_px(q);
            let _ = writeln!(out, r#"<circle cx="{x:.2}" cy="{y:.2}" r="5" fill="{colour}"/>"#);
        }
    }
    let _ = write!(
        out,
        r#"<text x="{cx:.1}" y="{below:.1}" font-size="14" text-anchor="middle">joint 1: {l0:.3} … {h0:.3} rad</text>
<text x="{left:.1}" y="{cy:.1}" font-size="14" text-anchor="middle" transform="rotate(-90 {left:.1} {cy:.1})">joint 2: {l1:.3} … {h1:.3} rad</text>
</svg>
"#,
        cx = w / 2.0,
        below = h + 20.0,
        left = -10.0,
        cy = h / 2.0,
        l0 = axes[0].lo,
        h0 = axes[0].hi,
        l1 = axes[1].lo,
        h1 = axes[1].hi,
    );
    Ok(out)
}

/// The 2-D map as a binary PGM image (P5, 8 bits): one pixel per cell, free 255, occupied 0,
/// joint 1 to the right, joint 2 up (the top row is the last cell of joint 2).
///
/// # Errors
/// [`Error::Dimension`] for a map that is not 2-D.
pub fn map_pgm(map: &CSpaceMap) -> Result<Vec<u8>> {
    let (n0, n1) = check_2d(map)?;
    let mut out = format!("P5\n{n0} {n1}\n255\n").into_bytes();
    out.reserve(n0 * n1);
    for j in (0..n1).rev() {
        for i in 0..n0 {
            let occupied = map.grid().index(&[i, j]).is_none_or(|c| map.is_occupied(c));
            out.push(if occupied { 0 } else { 255 });
        }
    }
    Ok(out)
}

/// The workspace as SVG: the obstacles (grey, named), the base, and the chain at each of
/// `configurations` (rad, each len = the chain's links) drawn from faint to solid in order.
///
/// # Errors
/// [`Error::Dimension`] / [`Error::NotFinite`] for a configuration of the wrong length or not
/// finite.
pub fn workspace_svg(world: &ChainWorld, configurations: &[Vec<f64>]) -> Result<String> {
    let chain = world.chain();
    let (b, r) = (chain.base(), chain.reach());
    let (mut lo, mut hi) = (Point2::new(b.x - r, b.y - r), Point2::new(b.x + r, b.y + r));
    for (_, o) in world.world().obstacles() {
        for v in o.vertices() {
            lo = Point2::new(lo.x.min(v.x), lo.y.min(v.y));
            hi = Point2::new(hi.x.max(v.x), hi.y.max(v.y));
        }
    }
    let s = SIDE / (hi.x - lo.x).max(hi.y - lo.y).max(1e-9);
    let px = |p: &Point2<f64>| ((p.x - lo.x) * s, (hi.y - p.y) * s);
    let (w, h) = ((hi.x - lo.x) * s, (hi.y - lo.y) * s);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{W:.1}" height="{H:.1}" viewBox="{x0} {x0} {W:.1} {H:.1}">
<rect x="0" y="0" width="{w:.1}" height="{h:.1}" fill="#ffffff" stroke="#000000"/>"##,
        W = w + 2.0 * MARGIN,
        H = h + 2.0 * MARGIN,
        x0 = -MARGIN,
    );
    let points = |vertices: &[Point2<f64>]| {
        vertices
            .iter()
            .map(&px)
            .map(|(x, y)| format!("{x:.2},{y:.2}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    for (name, o) in world.world().obstacles() {
        let _ = writeln!(
            out,
            r##"<polygon points="{}" fill="#909090"><title>{name}</title></polygon>"##,
            points(o.vertices())
        );
    }
    let n = configurations.len();
    for (i, q) in configurations.iter().enumerate() {
        let opacity = if n <= 1 { 1.0 } else { 0.25 + 0.75 * i as f64 / (n - 1) as f64 };
        let _ = writeln!(
            out,
            r##"<g opacity="{opacity:.3}" fill="#3070d0" stroke="#103060" stroke-width="1">"##
        );
        for link in chain.link_polygons(q)? {
            if link.vertices().len() < 3 {
                let _ = writeln!(
                    out,
                    r#"<polyline points="{}" stroke-width="3"/>"#,
                    points(link.vertices())
                );
            } else {
                let _ = writeln!(out, r#"<polygon points="{}"/>"#, points(link.vertices()));
            }
        }
        for p in chain.joint_positions(q)? {
            let (x, y) = px(&p);
            let _ = writeln!(out, r##"<circle cx="{x:.2}" cy="{y:.2}" r="3" fill="#ffffff"/>"##);
        }
        out.push_str("</g>\n");
    }
    let (bx, by) = px(&b);
    let _ = writeln!(
        out,
        r##"<rect x="{:.2}" y="{:.2}" width="12" height="12" fill="#000000"/>"##,
        bx - 6.0,
        by - 6.0
    );
    out.push_str("</svg>\n");
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::super::chain::PlanarChain;
    use super::super::grid::{CellTest, JointAxis, JointGrid};
    use super::*;
    use crate::polygon::ConvexPolygon;
    use crate::visibility::PolygonWorld;

    #[test]
    fn pictures_hold_the_cells_the_path_and_the_arm() {
        let grid =
            JointGrid::new(vec![JointAxis::revolute(10), JointAxis::limited(0.0, 1.0, 5)]).unwrap();
        // Cells with centre x > 1 occupied: 3 of 10 columns, in 5 rows: 5 runs.
        let map = CSpaceMap::compute(grid, CellTest::Custom, || (), |_, c, _| c[0] > 1.0);
        let path = vec![vec![-3.0, 0.1], vec![-3.3, 0.2], vec![3.0, 0.5]];
        let svg = map_svg(&map, &path).unwrap();
        assert_eq!(svg.matches("<rect").count(), 1 + 5);
        // The path crosses the seam at ±π: two pieces.
        assert_eq!(svg.matches('M').count(), 2, "{svg}");
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        let pgm = map_pgm(&map).unwrap();
        assert!(pgm.starts_with(b"P5\n10 5\n255\n"));
        assert_eq!(pgm.iter().rev().take(50).filter(|&&v| v == 0).count(), 15);
        let three = JointGrid::new(vec![JointAxis::revolute(2); 3]).unwrap();
        let map3 = CSpaceMap::compute(three, CellTest::Custom, || (), |_, _, _| false);
        assert!(map_svg(&map3, &[]).is_err() && map_pgm(&map3).is_err());
        assert!(map_svg(&map, &[vec![0.0]]).is_err());

        let square =
            ConvexPolygon::rectangle(Point2::new(1.0, 1.0), Point2::new(2.0, 2.0)).unwrap();
        let world = ChainWorld::new(
            PlanarChain::new(Point2::origin(), vec![1.0, 0.5], 0.1).unwrap(),
            PolygonWorld::new().with_obstacle("box", square).unwrap(),
        );
        let svg = workspace_svg(&world, &[vec![0.0, 0.0], vec![1.0, -1.0]]).unwrap();
        assert_eq!(svg.matches("<polygon").count(), 1 + 2 * 2);
        assert_eq!(svg.matches("<circle").count(), 2 * 3);
        assert!(svg.contains("<title>box</title>"));
        assert!(workspace_svg(&world, &[vec![0.0]]).is_err());
    }
}
