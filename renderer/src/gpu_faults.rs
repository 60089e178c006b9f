//! GPU faults: how the renderer learns that the GPU refused or lost its work.
//!
//! - [`error_scoped`] creates shaders and pipelines inside Validation,
//!   OutOfMemory and Internal error scopes. All three are needed: wgpu's GL
//!   backend translates WGSL to GLSL when a pipeline is created, and a
//!   translation it cannot do (or a GLSL the driver refuses to link) is an
//!   *Internal* error, which a Validation scope lets through to the
//!   uncaptured-error handler.
//! - [`DeviceWatch`] is the one device-lost callback and uncaptured-error
//!   handler of a device. wgpu keeps a single callback of each kind per
//!   device and a new one silently replaces the old, so every renderer on
//!   a device (the editor's viewport, its offscreen screenshot renderer and
//!   the Performance panel's share eframe's) shares one watch, carried with
//!   the device and queue in a [`RenderDevice`].
//!
//! wgpu reports nothing after a device is lost: errors of a lost device are
//! dropped ("surfaced via the callback"), submits do nothing and map
//! requests fail. [`DeviceWatch::lost`] is therefore the only reliable sign,
//! and the renderer checks it around every frame and read-back.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use crate::error::{RendererError, Result};

/// Runs `build` (which creates GPU objects) inside Validation, OutOfMemory
/// and Internal error scopes, popped in reverse order. Any error the scopes
/// caught becomes one [`RendererError::Gpu`] naming `what`.
pub fn error_scoped<T>(device: &wgpu::Device, what: &str, build: impl FnOnce() -> T) -> Result<T> {
    let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let memory = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let internal = device.push_error_scope(wgpu::ErrorFilter::Internal);
    let value = build();
    let errors: Vec<String> = [internal.pop(), memory.pop(), validation.pop()]
        .into_iter()
        .filter_map(pollster::block_on)
        .map(|error| describe(&error))
        .collect();
    if errors.is_empty() {
        Ok(value)
    } else {
        Err(RendererError::Gpu(format!("{what}: {}", errors.join("; "))))
    }
}

/// `device.poll(poll_type)` with every failure as a [`RendererError::Gpu`]
/// naming `doing`. wgpu 30 panics in `Device::poll` on a device error other
/// than a timeout (`handle_error_fatal` in its wgpu-core backend), which is
/// how a device lost by the driver shows up there. That panic is caught
/// and reported like any other failure: a lost GPU must not take the
/// editor down with it.
pub fn poll(device: &wgpu::Device, poll_type: wgpu::PollType, doing: &str) -> Result<()> {
    let polled = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| device.poll(poll_type)));
    match polled {
        Ok(Ok(_)) => Ok(()),
        Ok(Err(error)) => Err(RendererError::Gpu(format!("{doing}: {error}"))),
        Err(panic) => {
            let cause = panic
                .downcast_ref::<String>()
                .map(String::as_str)
                .or_else(|| panic.downcast_ref::<&str>().copied())
                .unwrap_or("wgpu panicked");
            Err(RendererError::Gpu(format!("{doing}: {cause}")))
        }
    }
}

/// "internal error: …" — wgpu's own text does not name the kind.
fn describe(error: &wgpu::Error) -> String {
    let kind = match error {
        wgpu::Error::Validation { .. } => "validation error",
        wgpu::Error::Internal { .. } => "internal error",
        wgpu::Error::OutOfMemory { .. } => return "out of GPU memory".to_owned(),
    };
    // wgpu's text spans lines ("Caused by: …"); a message is one line.
    let text = error.to_string();
    format!(
        "{kind}: {}",
        text.split_whitespace().collect::<Vec<_>>().join(" ")
    )
}

/// What one device has reported outside error scopes: whether it was lost
/// (and why), and its uncaptured errors. Shared by every renderer on the
/// device; see [`DeviceWatch::install`].
#[derive(Debug, Default)]
pub struct DeviceWatch {
    /// Why the device was lost, once it was.
    lost: Mutex<Option<String>>,
    /// The first uncaptured error not yet taken by a frame.
    pending_error: Mutex<Option<String>>,
    /// Uncaptured errors since the watch was installed.
    error_count: AtomicU64,
}

impl DeviceWatch {
    /// Installs a new watch as `device`'s uncaptured-error handler and
    /// device-lost callback, replacing earlier ones. Install one per device
    /// and share it ([`RenderDevice`]): wgpu keeps one callback of each
    /// kind per device, and a device has no identity a registry could key
    /// on (ids are per instance, and the editor holds two instances after
    /// a device loss).
    pub fn install(device: &wgpu::Device) -> Arc<DeviceWatch> {
        let watch = Arc::new(DeviceWatch::default());
        // The callbacks live as long as the device; they hold the watch
        // weakly, so a device outliving its renderers keeps no watch alive.
        let sink = Arc::downgrade(&watch);
        device.on_uncaptured_error(Arc::new(move |error: wgpu::Error| {
            log::error!("wgpu: {error}");
            if let Some(watch) = sink.upgrade() {
                watch.record_error(describe(&error));
            }
        }));
        let sink = Arc::downgrade(&watch);
        device.set_device_lost_callback(move |reason, message| {
            let reason = match reason {
                wgpu::DeviceLostReason::Destroyed => "the device was destroyed".to_owned(),
                wgpu::DeviceLostReason::Unknown if message.is_empty() => "unknown cause".to_owned(),
                wgpu::DeviceLostReason::Unknown => message,
            };
            log::error!("wgpu: GPU device lost: {reason}");
            if let Some(watch) = sink.upgrade()
                && let Ok(mut lost) = watch.lost.lock()
            {
                lost.get_or_insert(reason);
            }
        });
        watch
    }

    /// Why the device was lost, if it was. wgpu calls the device-lost
    /// callback from `Device::poll` and `Queue::submit`.
    pub fn lost(&self) -> Option<String> {
        self.lost.lock().ok().and_then(|lost| lost.clone())
    }

    /// [`DeviceWatch::lost`] as an error naming `doing`, or `Ok`.
    pub fn check_lost(&self, doing: &str) -> Result<()> {
        match self.lost() {
            Some(reason) => Err(RendererError::Gpu(format!(
                "{doing}: the GPU device was lost ({reason})"
            ))),
            None => Ok(()),
        }
    }

    /// Takes the first uncaptured error since the last call.
    pub fn take_error(&self) -> Option<String> {
        self.pending_error.lock().ok().and_then(|mut e| e.take())
    }

    /// How many uncaptured errors the device has reported in all.
    pub fn error_count(&self) -> u64 {
        self.error_count.load(Ordering::Relaxed)
    }

    fn record_error(&self, error: String) {
        self.error_count.fetch_add(1, Ordering::Relaxed);
        if let Ok(mut slot) = self.pending_error.lock() {
            slot.get_or_insert(error);
        }
    }
}

/// A device and queue with the [`DeviceWatch`] every renderer on them
/// shares. Clone it to build several renderers on one device.
#[derive(Clone, Debug)]
pub struct RenderDevice {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub watch: Arc<DeviceWatch>,
}

impl RenderDevice {
    /// Installs a new watch on `device` ([`DeviceWatch::install`]): call
    /// once per device, then clone.
    pub fn new(device: wgpu::Device, queue: wgpu::Queue) -> Self {
        let watch = DeviceWatch::install(&device);
        RenderDevice {
            device,
            queue,
            watch,
        }
    }

    /// Why the device was lost, once it was. A lost device cannot be used
    /// again: rebuild the renderer on a new device (the editor does, from
    /// the scene it keeps).
    pub fn device_lost(&self) -> Option<String> {
        // The device-lost callback runs from a poll; a poll that fails is
        // itself a sign of a lost device.
        let polled = poll(&self.device, wgpu::PollType::Poll, "polling the GPU");
        self.watch
            .lost()
            .or_else(|| polled.err().map(|e| e.to_string()))
    }

    /// Polls the device (which runs its device-lost callback) and fails,
    /// naming `doing`, if it was lost.
    pub(crate) fn check_device(&self, doing: &str) -> Result<()> {
        poll(&self.device, wgpu::PollType::Poll, doing)?;
        self.watch.check_lost(doing)
    }

    /// How many uncaptured wgpu errors (outside the renderer's error
    /// scopes) the device has reported since its watch was installed: 0 in
    /// a healthy run.
    pub fn uncaptured_error_count(&self) -> u64 {
        self.watch.error_count()
    }

    /// A command encoder labelled `label` inside a validation error scope of
    /// its own: how every frame the renderer submits starts, so that the
    /// frame's validation errors are caught whoever owns the device's
    /// uncaptured-error handler (eframe's device is shared). End it with
    /// [`RenderDevice::end_frame_scope`] once the frame is submitted.
    pub(crate) fn scoped_encoder(
        &self,
        label: &str,
    ) -> (wgpu::ErrorScopeGuard, wgpu::CommandEncoder) {
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some(label) });
        (scope, encoder)
    }

    /// Ends a submitted frame's scope: fails on the validation error it
    /// caught, then (naming `doing`) on a lost device, which drops its
    /// errors, and where `with_uncaptured`, on an uncaptured error.
    pub(crate) fn end_frame_scope(
        &self,
        scope: wgpu::ErrorScopeGuard,
        doing: &str,
        with_uncaptured: bool,
    ) -> Result<()> {
        if let Some(error) = pollster::block_on(scope.pop()) {
            return Err(RendererError::Gpu(error.to_string()));
        }
        self.watch.check_lost(doing)?;
        match with_uncaptured.then(|| self.watch.take_error()).flatten() {
            Some(error) => Err(RendererError::Gpu(error)),
            None => Ok(()),
        }
    }

    /// Waits for the GPU to finish submitted work.
    pub fn wait_idle(&self) -> Result<()> {
        self.watch.check_lost("waiting for the GPU")?;
        poll(
            &self.device,
            wgpu::PollType::wait_indefinitely(),
            "waiting for the GPU failed",
        )
    }
}
