//! Recording a run: one row per control tick — named columns of numbers (states, commands,
//! contact forces) and, in JSON lines, the tick's contact points — written in chunks by a
//! writer thread, so that the control loop formats text and never waits on the disk, and a
//! run that dies keeps every chunk handed over before it.

use std::fmt::Write as _;
use std::io::Write;
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

use crate::contacts::{ContactPoint, Owner};
use crate::error::{Error, Result};

/// The file format of a [`Recorder`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RecordFormat {
    /// A header line of column names, then one line of comma-separated numbers per tick
    /// (`NaN` and `inf` as Rust prints them).
    Csv,
    /// A first line `{"columns": [...]}`, then one JSON object per tick:
    /// `{"values": [...], "contacts": [{"on", "by", "point", "force"}, ...]}` (non-finite
    /// numbers as `null`).
    JsonLines,
}

/// The names of contact owners, for JSON lines: robot bodies by model joint index, objects by
/// scene index.
#[derive(Debug, Clone, Default)]
pub struct OwnerNames {
    /// Robot body names (index = model joint index).
    pub robot: Vec<String>,
    /// Scene object names.
    pub objects: Vec<String>,
}

impl OwnerNames {
    fn name(&self, o: Owner) -> &str {
        match o {
            Owner::Robot(i) => self.robot.get(i).map_or("?", String::as_str),
            Owner::Object(i) => self.objects.get(i).map_or("?", String::as_str),
            Owner::Ground => "ground",
        }
    }
}

/// What a finished recording wrote.
#[derive(Debug)]
pub struct Recorded<W> {
    /// The writer, flushed.
    pub writer: W,
    /// Rows written.
    pub rows: u64,
}

/// A recording in progress into a writer `W` (a file the caller created, a buffer).
pub struct Recorder<W: Write + Send + 'static> {
    format: RecordFormat,
    width: usize,
    names: OwnerNames,
    chunk_rows: usize,
    rows_in_chunk: usize,
    rows: u64,
    text: String,
    out: ChunkWriter<Vec<u8>, W>,
}

/// A writer thread: `write` takes each chunk it is handed into its state (then the chunk goes
/// back for reuse), `finish` turns the state into the result when the producer is done — two
/// chunks in flight at most, so the producer fills one while the thread writes the other.
pub(crate) struct ChunkWriter<T, R> {
    chunks: Option<SyncSender<T>>,
    recycled: Receiver<T>,
    thread: Option<JoinHandle<std::io::Result<R>>>,
    what: &'static str,
}

impl<T: Send + 'static, R: Send + 'static> ChunkWriter<T, R> {
    /// Starts the thread (named after `what`, which also names the errors) on `state`.
    pub(crate) fn spawn<S: Send + 'static>(
        mut state: S,
        what: &'static str,
        mut write: impl FnMut(&mut S, &mut T) -> std::io::Result<()> + Send + 'static,
        finish: impl FnOnce(S) -> std::io::Result<R> + Send + 'static,
    ) -> Result<Self> {
        let (chunks, inbox) = sync_channel::<T>(2);
        let (give_back, recycled) = sync_channel::<T>(4);
        let thread = std::thread::Builder::new()
            .name(format!("linkwork-sim {what}"))
            .spawn(move || {
                for mut chunk in inbox {
                    write(&mut state, &mut chunk)?;
                    let _ = give_back.try_send(chunk);
                }
                finish(state)
            })
            .map_err(|e| io_error(what, &e))?;
        Ok(ChunkWriter { chunks: Some(chunks), recycled, thread: Some(thread), what })
    }

    /// A chunk the thread gave back, if any.
    pub(crate) fn recycled(&self) -> Option<T> {
        self.recycled.try_recv().ok()
    }

    /// Hands `chunk` to the thread (waits while two are in flight).
    ///
    /// # Errors
    /// [`Error::Invalid`] with the thread's I/O error when it stopped.
    pub(crate) fn send(&mut self, chunk: T) -> Result<()> {
        let sent = self.chunks.as_ref().is_some_and(|c| c.send(chunk).is_ok());
        if sent { Ok(()) } else { Err(self.stop().err().unwrap_or_else(|| self.stopped())) }
    }

    fn stopped(&self) -> Error {
        Error::Invalid { what: self.what.into(), reason: "the writer thread stopped".into() }
    }

    /// Waits for the thread to write everything handed over and returns its result.
    ///
    /// # Errors
    /// [`Error::Invalid`] with the writer's I/O error, or when the thread is gone.
    pub(crate) fn stop(&mut self) -> Result<R> {
        self.chunks = None;
        match self.thread.take().map(JoinHandle::join) {
            Some(Ok(Ok(result))) => Ok(result),
            Some(Ok(Err(e))) => Err(io_error(self.what, &e)),
            _ => Err(self.stopped()),
        }
    }
}

impl<T, R> Drop for ChunkWriter<T, R> {
    /// Waits for the thread to write what it was handed (a run that ends in an error or a panic
    /// keeps every chunk handed over).
    fn drop(&mut self) {
        self.chunks = None;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn io_error(what: &str, e: &std::io::Error) -> Error {
    Error::Invalid { what: what.into(), reason: format!("cannot write: {e}") }
}

/// Writes `x` as JSON (non-finite as `null`).
fn json_number(out: &mut String, x: f64) {
    if x.is_finite() {
        let _ = write!(out, "{x}");
    } else {
        out.push_str("null");
    }
}

/// Writes `s` as a JSON string.
fn json_string(out: &mut String, s: &str) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

impl<W: Write + Send + 'static> Recorder<W> {
    /// A recording of `columns` into `writer`, handed to the writer thread every `chunk_rows`
    /// rows (≥ 1); writes the header.
    ///
    /// # Errors
    /// [`Error::Invalid`] for no columns, a column name with a comma or a line break (CSV), 0
    /// rows per chunk, or a failed header write.
    pub fn new(
        mut writer: W,
        format: RecordFormat,
        columns: &[String],
        names: OwnerNames,
        chunk_rows: usize,
    ) -> Result<Self> {
        let invalid = |reason: String| Error::Invalid { what: "recording".into(), reason };
        if columns.is_empty() {
            return Err(invalid("needs at least one column".into()));
        }
        if chunk_rows == 0 {
            return Err(invalid("chunk_rows must be at least 1".into()));
        }
        let mut header = String::new();
        match format {
            RecordFormat::Csv => {
                if let Some(c) = columns.iter().find(|c| c.contains([',', '\n', '\r', '"'])) {
                    return Err(invalid(format!("the column name {c:?} cannot be written as CSV")));
                }
                header.push_str(&columns.join(","));
            }
            RecordFormat::JsonLines => {
                header.push_str("{\"columns\":[");
                for (i, c) in columns.iter().enumerate() {
                    if i > 0 {
                        header.push(',');
                    }
                    json_string(&mut header, c);
                }
                header.push_str("]}");
            }
        }
        header.push('\n');
        writer
            .write_all(header.as_bytes())
            .and_then(|()| writer.flush())
            .map_err(|e| io_error("recording", &e))?;
        Ok(Recorder {
            format,
            width: columns.len(),
            names,
            chunk_rows,
            rows_in_chunk: 0,
            rows: 0,
            text: String::new(),
            out: ChunkWriter::spawn(
                writer,
                "recording",
                |w: &mut W, chunk: &mut Vec<u8>| {
                    w.write_all(chunk)?;
                    w.flush()?;
                    chunk.clear();
                    Ok(())
                },
                Ok,
            )?,
        })
    }

    /// Rows recorded so far (handed over or pending).
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Records one row: `values` (one per column) and, in JSON lines, `contacts`.
    ///
    /// # Errors
    /// [`Error::Dimension`] for a wrong number of values; [`Error::Invalid`] when the writer
    /// thread failed (its I/O error).
    pub fn record(&mut self, values: &[f64], contacts: &[ContactPoint]) -> Result<()> {
        if values.len() != self.width {
            return Err(Error::Dimension {
                what: "recorded row".into(),
                expected: self.width,
                found: values.len(),
            });
        }
        let out = &mut self.text;
        match self.format {
            RecordFormat::Csv => {
                for (i, x) in values.iter().enumerate() {
                    if i > 0 {
                        out.push(',');
                    }
                    let _ = write!(out, "{x}");
                }
            }
            RecordFormat::JsonLines => {
                out.push_str("{\"values\":[");
                for (i, x) in values.iter().enumerate() {
                    if i > 0 {
                        out.push(',');
                    }
                    json_number(out, *x);
                }
                out.push_str("],\"contacts\":[");
                for (i, c) in contacts.iter().enumerate() {
                    if i > 0 {
                        out.push(',');
                    }
                    out.push_str("{\"on\":");
                    json_string(out, self.names.name(c.on));
                    out.push_str(",\"by\":");
                    json_string(out, self.names.name(c.by));
                    for (key, v) in [("point", &c.point), ("force", &c.force)] {
                        let _ = write!(out, ",\"{key}\":[");
                        for (k, x) in v.iter().enumerate() {
                            if k > 0 {
                                out.push(',');
                            }
                            json_number(out, *x);
                        }
                        out.push(']');
                    }
                    out.push('}');
                }
                out.push_str("]}");
            }
        }
        out.push('\n');
        self.rows += 1;
        self.rows_in_chunk += 1;
        if self.rows_in_chunk >= self.chunk_rows {
            self.hand_over()?;
        }
        Ok(())
    }

    /// Hands the current chunk to the writer thread.
    fn hand_over(&mut self) -> Result<()> {
        if self.text.is_empty() {
            return Ok(());
        }
        // A given-back buffer is empty, so valid UTF-8; a fresh one has the chunk's capacity.
        let next = match self.out.recycled() {
            Some(buffer) => String::from_utf8(buffer).unwrap_or_default(),
            None => String::with_capacity(self.text.capacity()),
        };
        let chunk = std::mem::replace(&mut self.text, next);
        self.rows_in_chunk = 0;
        self.out.send(chunk.into_bytes())
    }

    /// Writes what is pending and returns the writer.
    ///
    /// # Errors
    /// [`Error::Invalid`] with the writer's I/O error.
    pub fn finish(mut self) -> Result<Recorded<W>> {
        self.hand_over()?;
        Ok(Recorded { writer: self.out.stop()?, rows: self.rows })
    }
}

impl<W: Write + Send + 'static> Drop for Recorder<W> {
    /// A recording dropped without [`finish`](Recorder::finish) (an error or a panic unwinding
    /// through the loop) still hands over its last chunk and waits for the writer.
    fn drop(&mut self) {
        let _ = self.hand_over();
    }
}
