//! `render`'s load progress on a terminal: an indicatif bar on stderr, fed
//! from the load's [`LoadProgress`] by a small thread. When stderr is not a
//! terminal (a pipe, a file, CI) nothing is drawn, so the output stays the
//! error and warning lines alone.

use std::io::IsTerminal;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};
use ubershade_renderer::loading::LoadProgress;

/// Bar positions (the fraction in thousandths).
const BAR_STEPS: u64 = 1000;
/// How often the bar reads the progress.
const REFRESH: Duration = Duration::from_millis(100);

/// A load's progress, shown on the terminal while it lives.
pub struct LoadBar {
    progress: Arc<LoadProgress>,
    drawing: Option<(Arc<AtomicBool>, JoinHandle<()>)>,
}

impl LoadBar {
    /// Starts the bar (only when stderr is a terminal).
    pub fn start() -> Self {
        let progress = Arc::new(LoadProgress::new());
        let drawing = std::io::stderr().is_terminal().then(|| {
            let done = Arc::new(AtomicBool::new(false));
            let (thread_done, thread_progress) = (done.clone(), progress.clone());
            let thread = std::thread::spawn(move || draw(&thread_progress, &thread_done));
            (done, thread)
        });
        LoadBar { progress, drawing }
    }

    /// The progress the load reports to.
    pub fn progress(&self) -> &LoadProgress {
        &self.progress
    }

    /// Removes the bar (before warnings or errors are printed).
    pub fn finish(&mut self) {
        if let Some((done, thread)) = self.drawing.take() {
            done.store(true, Ordering::Release);
            let _ = thread.join();
        }
    }
}

impl Drop for LoadBar {
    fn drop(&mut self) {
        self.finish();
    }
}

/// The bar's thread: redraws until `done`, then clears the bar.
fn draw(progress: &LoadProgress, done: &AtomicBool) {
    let bar = ProgressBar::new(BAR_STEPS);
    if let Ok(style) = ProgressStyle::with_template("{spinner} {msg:16} [{bar:40}] {percent:>3}%") {
        bar.set_style(style.progress_chars("=> "));
    }
    while !done.load(Ordering::Acquire) {
        bar.set_message(progress.stage());
        bar.set_position((progress.fraction() * BAR_STEPS as f32) as u64);
        std::thread::sleep(REFRESH);
    }
    bar.finish_and_clear();
}
