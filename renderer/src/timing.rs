//! GPU frame time from timestamp queries, where the device has
//! `TIMESTAMP_QUERY`: an empty compute pass writes a timestamp before the
//! frame's passes and another after them. The result is read back without
//! blocking, so the value shown is one or two frames old.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Timestamps per frame (start, end).
const QUERIES: u32 = 2;
/// Bytes of the resolved timestamps.
const RESOLVE_BYTES: u64 = QUERIES as u64 * 8;

/// Measures GPU time between two points of a command encoder.
pub struct GpuTimer {
    query_set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
    /// Nanoseconds per timestamp tick.
    period: f32,
    /// The readback buffer is mapped or being mapped: do not copy into it.
    in_flight: bool,
    mapped: Arc<AtomicBool>,
    /// The last measured frame, milliseconds.
    pub last_ms: Option<f32>,
    /// How many frames have been measured.
    measured: u64,
}

impl GpuTimer {
    /// A timer, or `None` when the device has no timestamp queries.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Option<Self> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let query_set = device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("frame timestamps"),
            ty: wgpu::QueryType::Timestamp,
            count: QUERIES,
        });
        let buffer = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: RESOLVE_BYTES,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(GpuTimer {
            query_set,
            resolve: buffer(
                "timestamp resolve",
                wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            ),
            readback: buffer(
                "timestamp readback",
                wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            ),
            period: queue.get_timestamp_period(),
            in_flight: false,
            mapped: Arc::new(AtomicBool::new(false)),
            last_ms: None,
            measured: 0,
        })
    }

    fn mark(&self, encoder: &mut wgpu::CommandEncoder, index: u32) {
        let _pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("timestamp"),
            timestamp_writes: Some(wgpu::ComputePassTimestampWrites {
                query_set: &self.query_set,
                beginning_of_pass_write_index: Some(index),
                end_of_pass_write_index: None,
            }),
        });
    }

    /// Writes the start timestamp (skipped while the last result is unread).
    pub fn start(&self, encoder: &mut wgpu::CommandEncoder) {
        if !self.in_flight {
            self.mark(encoder, 0);
        }
    }

    /// Writes the end timestamp and copies both to the readback buffer.
    /// Returns whether [`GpuTimer::after_submit`] must map it.
    pub fn end(&self, encoder: &mut wgpu::CommandEncoder) -> bool {
        if self.in_flight {
            return false;
        }
        self.mark(encoder, 1);
        encoder.resolve_query_set(&self.query_set, 0..QUERIES, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.readback, 0, RESOLVE_BYTES);
        true
    }

    /// Starts mapping the readback buffer (after the submit that filled it).
    pub fn after_submit(&mut self, wrote: bool) {
        if !wrote {
            return;
        }
        self.in_flight = true;
        let mapped = self.mapped.clone();
        self.readback
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |result| {
                mapped.store(result.is_ok(), Ordering::Release);
            });
    }

    /// How many frames have been measured so far.
    pub fn frames_measured(&self) -> u64 {
        self.measured
    }

    /// Reads a finished measurement, if the map completed.
    pub fn collect(&mut self, device: &wgpu::Device) {
        if !self.in_flight {
            return;
        }
        let _ = device.poll(wgpu::PollType::Poll);
        if !self.mapped.swap(false, Ordering::Acquire) {
            return;
        }
        if let Ok(view) = self.readback.slice(..).get_mapped_range() {
            let ticks: Vec<u64> = view
                .chunks_exact(8)
                .map(|c| u64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
                .collect();
            if let [start, end] = ticks[..]
                && end >= start
            {
                self.last_ms = Some((end - start) as f32 * self.period / 1e6);
                self.measured += 1;
            }
        }
        self.readback.unmap();
        self.in_flight = false;
    }
}
