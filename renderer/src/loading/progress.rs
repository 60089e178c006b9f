//! How far a load is, and how to stop it: [`LoadProgress`] is shared between
//! the thread that loads (OBJ and scene files, tangents, upload) and the one
//! that shows a bar (the editor's status bar, `render`'s indicatif bar).
//!
//! A load runs through [`LoadStage`]s, each a fixed share of the bar: bytes
//! scanned, bytes parsed (tobj reads through [`ProgressReader`], so a cancel
//! stops the parse itself, not only the stage after it), meshes built,
//! tangent frames, and the upload. [`LoadProgress::check`] is the cancel
//! point: it returns [`RendererError::Cancelled`] once
//! [`LoadProgress::cancel`] was called.

use std::io::{BufRead, Read};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};

use crate::error::{RendererError, Result};

/// A step of a load and its share of the bar (`start..end`, in `0..=1`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoadStage {
    /// What the bar says (`"parsing"`, …).
    pub name: &'static str,
    pub start: f32,
    pub end: f32,
}

impl LoadStage {
    /// The OBJ's statements counted and checked (limits, indices).
    pub const SCAN: LoadStage = LoadStage::new("checking", 0.0, 0.1);
    /// tobj reads the file.
    pub const PARSE: LoadStage = LoadStage::new("parsing", 0.1, 0.55);
    /// tobj's models become meshes (normals, degenerate triangles).
    pub const MESHES: LoadStage = LoadStage::new("building meshes", 0.55, 0.75);
    /// Tangent frames of every mesh.
    pub const TANGENTS: LoadStage = LoadStage::new("tangent frames", 0.75, 0.9);
    /// Vertex streams and batches sent to the GPU.
    pub const UPLOAD: LoadStage = LoadStage::new("uploading", 0.9, 1.0);

    const fn new(name: &'static str, start: f32, end: f32) -> Self {
        LoadStage { name, start, end }
    }
}

/// The progress of one load, shared between threads.
#[derive(Debug, Default)]
pub struct LoadProgress {
    /// The fraction in `0..=1`, as `f32` bits.
    fraction: AtomicU32,
    stage: Mutex<&'static str>,
    cancelled: AtomicBool,
}

impl LoadProgress {
    /// A fresh progress at 0.
    pub fn new() -> Self {
        LoadProgress::default()
    }

    /// Records `done` of `total` units of `stage`; never moves backwards.
    pub fn report(&self, stage: LoadStage, done: u64, total: u64) {
        let within = if total == 0 {
            1.0
        } else {
            (done as f64 / total as f64).clamp(0.0, 1.0) as f32
        };
        let fraction = stage.start + (stage.end - stage.start) * within;
        let _ = self
            .fraction
            .fetch_update(Ordering::AcqRel, Ordering::Acquire, |bits| {
                (fraction > f32::from_bits(bits)).then_some(fraction.to_bits())
            });
        if let Ok(mut name) = self.stage.lock() {
            *name = stage.name;
        }
    }

    /// How far the load is, in `0..=1`.
    pub fn fraction(&self) -> f32 {
        f32::from_bits(self.fraction.load(Ordering::Acquire))
    }

    /// The stage the load is in (empty before the first report).
    pub fn stage(&self) -> &'static str {
        self.stage.lock().map_or("", |name| *name)
    }

    /// Asks the load to stop at its next [`LoadProgress::check`].
    pub fn cancel(&self) {
        self.cancelled.store(true, Ordering::Release);
    }

    /// Whether [`LoadProgress::cancel`] was called.
    pub fn is_cancelled(&self) -> bool {
        self.cancelled.load(Ordering::Acquire)
    }

    /// The cancel point: [`RendererError::Cancelled`] once cancelled.
    pub fn check(&self) -> Result<()> {
        if self.is_cancelled() {
            Err(RendererError::Cancelled)
        } else {
            Ok(())
        }
    }

    /// [`LoadProgress::report`] every `every` units (and at the end), and
    /// [`LoadProgress::check`] with it: for loops over many small items.
    pub fn step(&self, stage: LoadStage, done: u64, total: u64, every: u64) -> Result<()> {
        if done.is_multiple_of(every.max(1)) || done == total {
            self.report(stage, done, total);
            self.check()?;
        }
        Ok(())
    }
}

/// The kind of the read error a cancelled [`ProgressReader`] returns. Not
/// `Interrupted`: `BufRead::read_line` retries on that one, forever.
pub const CANCELLED_KIND: std::io::ErrorKind = std::io::ErrorKind::Other;

/// Bytes between two reports of a [`ProgressReader`].
const REPORT_EVERY_BYTES: usize = 1 << 20;

/// A [`BufRead`] over bytes in memory that reports how many were consumed
/// as `stage` and fails with an error of kind [`CANCELLED_KIND`] once the
/// load is cancelled (tobj then stops with a read error, and the caller
/// turns it into [`RendererError::Cancelled`]).
pub struct ProgressReader<'a> {
    bytes: &'a [u8],
    position: usize,
    next_report: usize,
    progress: &'a LoadProgress,
    stage: LoadStage,
}

impl<'a> ProgressReader<'a> {
    pub fn new(bytes: &'a [u8], progress: &'a LoadProgress, stage: LoadStage) -> Self {
        ProgressReader {
            bytes,
            position: 0,
            next_report: 0,
            progress,
            stage,
        }
    }
}

impl Read for ProgressReader<'_> {
    fn read(&mut self, out: &mut [u8]) -> std::io::Result<usize> {
        let available = self.fill_buf()?;
        let n = available.len().min(out.len());
        out[..n].copy_from_slice(&available[..n]);
        self.consume(n);
        Ok(n)
    }
}

impl BufRead for ProgressReader<'_> {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        if self.position >= self.next_report {
            self.progress
                .report(self.stage, self.position as u64, self.bytes.len() as u64);
            if self.progress.is_cancelled() {
                return Err(std::io::Error::new(CANCELLED_KIND, "cancelled"));
            }
            self.next_report = self.position + REPORT_EVERY_BYTES;
        }
        Ok(&self.bytes[self.position.min(self.bytes.len())..])
    }

    fn consume(&mut self, amount: usize) {
        self.position = (self.position + amount).min(self.bytes.len());
    }
}

#[cfg(test)]
#[path = "tests/progress.rs"]
mod tests;
