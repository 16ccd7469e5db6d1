//! Logging a run for the rerun viewer (`.rrd`): the collision geometry once, then per control
//! tick the named signals as time series, every body's pose and the contact points with their
//! forces — buffered in columns and handed, a chunk of ticks at a time, to a writer thread that
//! appends them to one RRD stream. Behind the `rerun` feature.

use std::io::Write;

use rapier3d_f64::parry::shape::TypedShape;
use rapier3d_f64::prelude::RigidBodyHandle;
use rerun::datatypes::{Quaternion, Rgba32};
use rerun::{
    Arrows3D, EntityPath, EntityPathPart, Mesh3D, Points3D, RecordingStream,
    RecordingStreamBuilder, Scalars, TimeColumn, Transform3D, ViewCoordinates,
};

use crate::contacts::{Owner, owner};
use crate::error::{Error, Result};
use crate::record::{ChunkWriter, Recorded};
use crate::system::RapierSystem;
use rerun::external::re_build_info::CrateVersion;
use rerun::external::re_log_encoding::{Encoder, EncodingOptions};
use rerun::log::LogMsg;

/// Metres of arrow per newton of contact force in the 3D view.
pub const FORCE_ARROW_SCALE: f64 = 0.01;

/// Half the side of the square that shows the ground (m).
const GROUND_HALF_SIZE: f64 = 2.0;

/// Per chunk of ticks, the columns sent to rerun at its end.
#[derive(Default)]
struct Columns {
    ticks: Vec<i64>,
    times: Vec<f64>,
    /// Per signal, its values.
    values: Vec<Vec<f64>>,
    /// Per body, its world translations (m) and orientations (x, y, z, w).
    translations: Vec<Vec<[f32; 3]>>,
    rotations: Vec<Vec<Quaternion>>,
    /// Contact points (m, world), forces scaled to arrows (m), and the number per tick.
    points: Vec<[f32; 3]>,
    arrows: Vec<[f32; 3]>,
    per_tick: Vec<usize>,
}

/// A run logged for the rerun viewer into a writer `W` (a file the caller created, a buffer):
/// one RRD stream (rerun's `.rrd` file format, compressed), its header written at once, each
/// chunk of ticks appended and flushed by a writer thread, the footer (rerun's index of the
/// chunks) at [`finish`](RerunLog::finish) or drop — a run that dies keeps every chunk handed
/// over, readable without the footer.
///
/// Entities: `world` (z up, metres) with `world/robot/<link>` per robot body and
/// `world/objects/<name>` per scene object (each a pose per tick and its collision shapes as
/// meshes, logged once), `world/ground`, `world/contacts` (the contact points and their forces
/// as arrows of [`FORCE_ARROW_SCALE`] m/N); `signals/<column>` per named column of the rows
/// given to [`log`](RerunLog::log) (interface names such as `joint1/position` become
/// `signals/joint1/position`). Timelines: `tick` (the control tick) and `time` (simulated s).
pub struct RerunLog<W: Write + Send + 'static> {
    rec: RecordingStream,
    storage: rerun::sink::MemorySinkStorage,
    signals: Vec<EntityPath>,
    bodies: Vec<(EntityPath, RigidBodyHandle)>,
    chunk_ticks: usize,
    ticks: u64,
    columns: Columns,
    out: ChunkWriter<Vec<LogMsg>, W>,
}

fn rerun_error(e: impl std::fmt::Display) -> Error {
    Error::Invalid { what: "rerun log".into(), reason: e.to_string() }
}

/// `prefix/part/part…` with `name` split at `/`, every part taken literally.
fn entity(prefix: &[&str], name: &str) -> EntityPath {
    let parts = prefix.iter().copied().chain(name.split('/').filter(|p| !p.is_empty()));
    EntityPath::new(parts.map(EntityPathPart::new).collect())
}

fn f32s(v: glamx::DVec3) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

/// The triangles of a collision shape, in its body's frame, or `None` for shapes the view
/// leaves out (a half-space is drawn as the ground square).
fn mesh_of(shape: TypedShape<'_>) -> Option<(Vec<glamx::DVec3>, Vec<[u32; 3]>)> {
    Some(match shape {
        TypedShape::Cuboid(c) => c.to_trimesh(),
        TypedShape::Ball(b) => b.to_trimesh(24, 12),
        TypedShape::Cylinder(c) => c.to_trimesh(24),
        TypedShape::Capsule(c) => c.to_trimesh(24, 8),
        TypedShape::ConvexPolyhedron(c) => c.to_trimesh(),
        _ => return None,
    })
}

impl<W: Write + Send + 'static> RerunLog<W> {
    /// A log of `system`'s run into `writer`, with one time series per name of `columns` (the
    /// rows given to [`log`](RerunLog::log)), handed to the writer thread every `chunk_ticks`
    /// ticks (≥ 1). Logs the scene's geometry at once.
    ///
    /// # Errors
    /// [`Error::Invalid`] for 0 ticks per chunk, a failed rerun call or a failed write.
    pub fn new(
        writer: W,
        system: &RapierSystem,
        columns: &[String],
        chunk_ticks: usize,
    ) -> Result<Self> {
        if chunk_ticks == 0 {
            return Err(Error::Invalid {
                what: "rerun log".into(),
                reason: "chunk_ticks must be at least 1".into(),
            });
        }
        let (rec, storage) =
            RecordingStreamBuilder::new("linkwork-sim").memory().map_err(rerun_error)?;
        let encoder =
            Encoder::new_eager(CrateVersion::LOCAL, EncodingOptions::PROTOBUF_COMPRESSED, writer)
                .map_err(rerun_error)?;
        let robot_path = |i: usize| entity(&["world", "robot"], &system.robot.bodies[i].name);
        let mut bodies: Vec<(EntityPath, RigidBodyHandle)> = (0..system.robot.bodies.len())
            .map(|i| (robot_path(i), system.robot.bodies[i].handle))
            .collect();
        for (name, handle) in &system.objects {
            bodies.push((entity(&["world", "objects"], name), *handle));
        }
        rec.log_static("world", &ViewCoordinates::RIGHT_HAND_Z_UP()).map_err(rerun_error)?;
        let mut shapes = 0usize;
        for (_, c) in system.physics.colliders.iter() {
            let (path, colour) = match owner(c.user_data) {
                Owner::Robot(i) if i < system.robot.bodies.len() => {
                    (robot_path(i), Rgba32::from_rgb(170, 175, 185))
                }
                Owner::Object(i) if i < system.objects.len() => (
                    entity(&["world", "objects"], &system.objects[i].0),
                    Rgba32::from_rgb(230, 140, 50),
                ),
                Owner::Ground => {
                    let centre = c.position().translation;
                    let h = GROUND_HALF_SIZE;
                    let corners = [[-h, -h], [h, -h], [h, h], [-h, h]]
                        .map(|[x, y]| f32s(centre + glamx::DVec3::new(x, y, 0.0)));
                    let ground = Mesh3D::new(corners)
                        .with_triangle_indices([[0u32, 1, 2], [0, 2, 3]])
                        .with_albedo_factor(Rgba32::from_rgb(90, 100, 90));
                    rec.log_static("world/ground", &ground).map_err(rerun_error)?;
                    continue;
                }
                _ => continue,
            };
            let Some((vertices, triangles)) = mesh_of(c.shape().as_typed_shape()) else {
                continue;
            };
            let placement = c.position_wrt_parent().copied().unwrap_or_default();
            let vertices: Vec<[f32; 3]> =
                vertices.into_iter().map(|v| f32s(placement.transform_point(v))).collect();
            let mesh =
                Mesh3D::new(vertices).with_triangle_indices(triangles).with_albedo_factor(colour);
            let path = path
                .join(&EntityPath::from(vec![EntityPathPart::new(format!("collision{shapes}"))]));
            rec.log_static(path, &mesh).map_err(rerun_error)?;
            shapes += 1;
        }
        let signals: Vec<EntityPath> = columns.iter().map(|c| entity(&["signals"], c)).collect();
        let columns = Columns {
            values: vec![Vec::with_capacity(chunk_ticks); signals.len()],
            translations: vec![Vec::with_capacity(chunk_ticks); bodies.len()],
            rotations: vec![Vec::with_capacity(chunk_ticks); bodies.len()],
            ..Columns::default()
        };
        let mut log = RerunLog {
            rec,
            storage,
            signals,
            bodies,
            chunk_ticks,
            ticks: 0,
            columns,
            out: ChunkWriter::spawn(
                encoder,
                "rerun log",
                |encoder, messages: &mut Vec<LogMsg>| {
                    for m in messages.drain(..) {
                        encoder.append(&m).map_err(std::io::Error::other)?;
                    }
                    encoder.flush_blocking().map_err(std::io::Error::other)
                },
                |mut encoder| {
                    encoder.finish().map_err(std::io::Error::other)?;
                    encoder.into_inner().map_err(std::io::Error::other)
                },
            )?,
        };
        log.hand_over()?;
        Ok(log)
    }

    /// Ticks logged so far (handed over or pending).
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// Logs `system`'s current tick: `values` (one per column, e.g. the row a
    /// [`Recorder`](crate::Recorder) gets), the bodies' poses and the contacts of the last step.
    ///
    /// # Errors
    /// [`Error::Dimension`] for a wrong number of values; [`Error::Invalid`] for a failed rerun
    /// call or a failed write.
    pub fn log(&mut self, system: &RapierSystem, values: &[f64]) -> Result<()> {
        if values.len() != self.signals.len() {
            return Err(Error::Dimension {
                what: "logged row".into(),
                expected: self.signals.len(),
                found: values.len(),
            });
        }
        let c = &mut self.columns;
        c.ticks.push(i64::try_from(system.tick).unwrap_or(i64::MAX));
        c.times.push(system.time);
        for (column, x) in c.values.iter_mut().zip(values) {
            column.push(*x);
        }
        for (k, (_, handle)) in self.bodies.iter().enumerate() {
            let pose =
                system.physics.bodies.get(*handle).map(|b| *b.position()).unwrap_or_default();
            let q = pose.rotation;
            c.translations[k].push(f32s(pose.translation));
            c.rotations[k].push(Quaternion::from_xyzw([q.x, q.y, q.z, q.w].map(|x| x as f32)));
        }
        for p in &system.contacts {
            c.points.push(p.point.map(|x| x as f32).into());
            c.arrows.push((p.force * FORCE_ARROW_SCALE).map(|x| x as f32).into());
        }
        c.per_tick.push(system.contacts.len());
        self.ticks += 1;
        if c.ticks.len() >= self.chunk_ticks {
            self.hand_over()?;
        }
        Ok(())
    }

    /// Sends the pending columns to rerun and the encoded stream to the writer thread.
    fn hand_over(&mut self) -> Result<()> {
        let c = &mut self.columns;
        if !c.ticks.is_empty() {
            let timelines = [
                TimeColumn::new_sequence("tick", c.ticks.drain(..)),
                TimeColumn::new_duration_secs("time", c.times.drain(..)),
            ];
            for (path, values) in self.signals.iter().zip(&mut c.values) {
                let series = Scalars::new(values.drain(..)).columns_of_unit_batches();
                self.rec
                    .send_columns(path.clone(), timelines.clone(), series.map_err(rerun_error)?)
                    .map_err(rerun_error)?;
            }
            for (k, (path, _)) in self.bodies.iter().enumerate() {
                let poses = Transform3D::update_fields()
                    .with_many_translation(c.translations[k].drain(..))
                    .with_many_quaternion(c.rotations[k].drain(..))
                    .columns_of_unit_batches();
                self.rec
                    .send_columns(path.clone(), timelines.clone(), poses.map_err(rerun_error)?)
                    .map_err(rerun_error)?;
            }
            let lengths: Vec<usize> = c.per_tick.drain(..).collect();
            let points = Points3D::new(c.points.iter().copied()).columns(lengths.clone());
            self.rec
                .send_columns(
                    "world/contacts/points",
                    timelines.clone(),
                    points.map_err(rerun_error)?,
                )
                .map_err(rerun_error)?;
            let forces = Arrows3D::from_vectors(c.arrows.drain(..))
                .with_origins(c.points.drain(..))
                .columns(lengths)
                .map_err(rerun_error)?;
            self.rec
                .send_columns("world/contacts/forces", timelines, forces)
                .map_err(rerun_error)?;
        }
        // `take` flushes the recording's batcher first.
        let messages = self.storage.take();
        if messages.is_empty() { Ok(()) } else { self.out.send(messages) }
    }

    /// Writes what is pending and returns the writer.
    ///
    /// # Errors
    /// [`Error::Invalid`] for a failed rerun call or the writer's I/O error.
    pub fn finish(mut self) -> Result<Recorded<W>> {
        self.hand_over()?;
        Ok(Recorded { writer: self.out.stop()?, rows: self.ticks })
    }
}

impl<W: Write + Send + 'static> Drop for RerunLog<W> {
    /// A log dropped without [`finish`](RerunLog::finish) still hands over its last chunk.
    fn drop(&mut self) {
        let _ = self.hand_over();
    }
}
