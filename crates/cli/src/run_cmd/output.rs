//! What `linkwork run` writes besides its report: poses as JSON, the `--record` lines.

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result};
use linkwork::geometry::{Pose, euler::Rpy};
use linkwork::planning::program::{Cell, ProgramReport};
use serde::Serialize;

#[derive(Serialize)]
pub(super) struct PoseJson {
    xyz: [f64; 3],
    rpy: [f64; 3],
}

pub(super) fn pose_json(x: &Pose) -> PoseJson {
    let r = Rpy::from_rotation(&x.rotation).angles;
    PoseJson {
        xyz: [x.translation.x, x.translation.y, x.translation.z],
        rpy: [r.roll, r.pitch, r.yaw],
    }
}

pub(super) fn write_record(path: &Path, report: &ProgramReport, cell: &Cell) -> Result<()> {
    let file =
        std::fs::File::create(path).with_context(|| format!("cannot write {}", path.display()))?;
    let mut w = std::io::BufWriter::new(file);
    #[derive(Serialize)]
    struct Line<'a> {
        t: f64,
        statement: usize,
        q: &'a [f64],
        reference: &'a [f64],
        effort: &'a [f64],
        objects: std::collections::BTreeMap<&'a str, ObjectLine>,
    }
    /// An object's pose and its box's edge lengths (m), for `linkwork view --record`.
    #[derive(Serialize)]
    struct ObjectLine {
        pose: PoseJson,
        size: [f64; 3],
    }
    for r in &report.records {
        let objects = cell
            .objects
            .iter()
            .zip(&r.objects)
            .map(|(o, p)| (o.name.as_str(), ObjectLine { pose: pose_json(p), size: o.size }))
            .collect();
        let line = Line {
            t: r.t,
            statement: r.statement,
            q: &r.q,
            reference: &r.reference,
            effort: &r.effort,
            objects,
        };
        serde_json::to_writer(&mut w, &line)?;
        writeln!(w)?;
    }
    w.flush().with_context(|| format!("cannot write {}", path.display()))
}
