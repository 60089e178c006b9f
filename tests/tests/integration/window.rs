//! The real editor binary in a real window: for each built-in scene, start
//! `ubershade --scene S` on the X display, give its window the keyboard
//! focus, type the view keys through XTEST (`xdotool key`, as a keyboard
//! does: winit ignores the synthetic `XSendEvent` keys of `--window`),
//! capture the screen with ImageMagick's `import`, and check for each key
//! that
//! - the status bar names the view the key selects, and
//! - the viewport's pixels changed.
//!
//! Only the viewport's rectangle is compared: the status bar shows the
//! frame time, so a whole-window comparison changes every frame whatever a
//! key did. The editor writes its viewport rectangle and the status bar's
//! view label to the file `UBERSHADE_UI_REPORT` names
//! (`app/src/editor/shell/ui_report.rs`); the crop stays [`CROP_MARGIN`] pixels
//! inside it.
//!
//! Runs when `UBERSHADE_WINDOW_TEST=1` (`.ci/run` starts Xvfb for it and
//! sets it); with `UBERSHADE_WINDOW_TEST=1` but no `DISPLAY` it fails.
//! Without the variable it prints a note and passes. Screenshots are kept
//! in `target/window-test/` to look at.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail, ensure};
use ubershade_tests::{project_root, ubershade_bin};

/// Pixels left out on each side of the viewport's rectangle.
const CROP_MARGIN: u32 = 4;

/// The keys in the order they are sent, and the status bar label each one
/// must show. The order keeps views that can look alike apart, so every
/// key must change the viewport in every built-in scene: 4 and 5 are both
/// black where no material writes material 2; 8 and 9 both show the
/// neutral no-tangent pattern in a scene without anisotropic Ward; 6 and 0
/// are equal at exposure 0 EV.
const KEYS: [(&str, &str); 11] = [
    ("1", "1 Diffuse"),
    ("4", "4 Material 2"),
    ("2", "2 Position"),
    ("5", "5 Silhouette"),
    ("3", "3 Material 1"),
    ("6", "6 Final buffer"),
    ("8", "8 Tangents"),
    ("7", "7 Normals"),
    ("9", "9 Bitangents"),
    ("0", "Final image"),
    ("w", "Final image + wireframe"),
];

/// Kills the editor when the test ends, however it ends.
struct Editor(Child);

impl Drop for Editor {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
        // Xvfb refuses a new connection for a moment after a client was
        // killed (the next editor failed with winit's "Failed to open
        // connection to X server" when started at once, in CI too): let
        // the server settle before anything starts the next one.
        std::thread::sleep(X_SETTLE);
    }
}

/// The pause after an editor is killed, and before a failed start is
/// retried.
const X_SETTLE: Duration = Duration::from_secs(1);

fn xdotool(args: &[&str]) -> Result<String> {
    let output = Command::new("xdotool")
        .args(args)
        .output()
        .context("running xdotool")?;
    ensure!(
        output.status.success(),
        "xdotool {args:?} failed: {}",
        String::from_utf8_lossy(&output.stderr).trim()
    );
    Ok(String::from_utf8_lossy(&output.stdout).trim().to_owned())
}

fn screenshot() -> Result<image::RgbaImage> {
    let output = Command::new("import")
        .args(["-window", "root", "png:-"])
        .output()
        .context("running import")?;
    ensure!(
        output.status.success(),
        "import failed: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    Ok(image::load_from_memory(&output.stdout)?.to_rgba8())
}

/// A rectangle on the screen, in pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Rect {
    x: u32,
    y: u32,
    width: u32,
    height: u32,
}

/// The editor's last report line: the viewport rectangle inside the window
/// and the status bar's view label.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Report {
    viewport: Rect,
    label: String,
}

fn parse_report_line(line: &str) -> Option<Report> {
    let (rect, label) = line.strip_prefix("viewport ")?.split_once(" | view ")?;
    let numbers: Vec<u32> = rect
        .split_whitespace()
        .map(str::parse)
        .collect::<std::result::Result<_, _>>()
        .ok()?;
    let [x, y, width, height] = numbers[..] else {
        return None;
    };
    Some(Report {
        viewport: Rect {
            x,
            y,
            width,
            height,
        },
        label: label.to_owned(),
    })
}

fn last_report(path: &Path) -> Option<Report> {
    let text = std::fs::read_to_string(path).ok()?;
    text.lines().rev().find_map(parse_report_line)
}

/// The window's position on the screen (`xdotool getwindowgeometry`).
fn window_origin(window: &str) -> Result<(u32, u32)> {
    let shell = xdotool(&["getwindowgeometry", "--shell", window])?;
    let value = |key: &str| -> Result<u32> {
        shell
            .lines()
            .find_map(|l| l.strip_prefix(key))
            .and_then(|v| v.trim().parse::<i64>().ok())
            .map(|v| v.max(0) as u32)
            .with_context(|| format!("no {key} in xdotool's geometry: {shell}"))
    };
    Ok((value("X=")?, value("Y=")?))
}

/// The viewport's pixels on the screen, [`CROP_MARGIN`] inside its edges.
fn crop(shot: &image::RgbaImage, area: Rect) -> image::RgbaImage {
    image::imageops::crop_imm(shot, area.x, area.y, area.width, area.height).to_image()
}

fn is_blank(image: &image::RgbaImage) -> bool {
    let first = image.get_pixel(0, 0);
    image.pixels().all(|p| p == first)
}

/// Polls the viewport until `accept` holds for its pixels, or returns the
/// last capture after `timeout`.
fn wait_for(
    timeout: Duration,
    area: Rect,
    mut accept: impl FnMut(&image::RgbaImage) -> bool,
) -> Result<image::RgbaImage> {
    let start = Instant::now();
    loop {
        let shot = crop(&screenshot()?, area);
        if accept(&shot) || start.elapsed() > timeout {
            return Ok(shot);
        }
        std::thread::sleep(Duration::from_millis(250));
    }
}

/// Waits until the editor reports `label` in its status bar (or returns the
/// last report after `timeout`).
fn wait_for_label(report_file: &Path, label: &str, timeout: Duration) -> Option<Report> {
    let start = Instant::now();
    loop {
        let report = last_report(report_file);
        if report.as_ref().is_some_and(|r| r.label == label) || start.elapsed() > timeout {
            return report;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// Gives `window` the keyboard focus, retrying while X refuses it (a
/// window being mapped answers BadMatch for a moment).
fn focus(window: &str, scene: &str) -> Result<()> {
    let start = Instant::now();
    loop {
        match xdotool(&["windowfocus", "--sync", window]) {
            Ok(_) => return Ok(()),
            Err(e) if start.elapsed() > Duration::from_secs(20) => {
                return Err(e.context(format!("{scene}: the window never took the focus")));
            }
            Err(_) => std::thread::sleep(Duration::from_millis(250)),
        }
    }
}

/// How many times [`check_scene`] starts the editor before it gives up on
/// seeing its window.
const EDITOR_STARTS: usize = 3;
/// How long one start may take to map its window (about 2 s here, also
/// with the soak running beside it).
const WINDOW_TIMEOUT: Duration = Duration::from_secs(60);

/// The last `lines` lines of `path`, for an error message.
fn tail(path: &Path, lines: usize) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let all: Vec<&str> = text.lines().collect();
    all[all.len().saturating_sub(lines)..].join("\n")
}

/// Starts `ubershade --scene scene` with its output in
/// `scratch/editor-N.log` and waits for its mapped window. Fails, naming
/// the exit status and the log's tail, when the editor exits first or maps
/// no window in [`WINDOW_TIMEOUT`].
fn start_editor(
    scene: &str,
    scratch: &Path,
    report_file: &Path,
    attempt: usize,
) -> Result<(Editor, String)> {
    let log_path = scratch.join(format!("editor-{attempt}.log"));
    let log = std::fs::File::create(&log_path)
        .with_context(|| format!("creating {}", log_path.display()))?;
    let child = Command::new(ubershade_bin()?)
        .args(["--scene", scene])
        .env("UBERSHADE_RECOVERY_DIR", scratch.join("recovery"))
        .env("UBERSHADE_UI_REPORT", report_file)
        .stdout(Stdio::null())
        .stderr(log)
        .spawn()
        .context("starting the editor")?;
    let mut editor = Editor(child);
    let start = Instant::now();
    loop {
        // Only a mapped (viewable) window can take the focus.
        let found =
            xdotool(&["search", "--onlyvisible", "--name", "^ubershade$"]).unwrap_or_default();
        if let Some(id) = found.lines().next() {
            return Ok((editor, id.to_owned()));
        }
        if let Ok(Some(status)) = editor.0.try_wait() {
            bail!(
                "the editor exited ({status}) after {:.1} s without a window; {} ends:\n{}",
                start.elapsed().as_secs_f64(),
                log_path.display(),
                tail(&log_path, 20)
            );
        }
        if start.elapsed() > WINDOW_TIMEOUT {
            let _ = screenshot().and_then(|shot| {
                let path = scratch.join(format!("no-window-{attempt}.png"));
                shot.save(&path)
                    .with_context(|| format!("saving {}", path.display()))
            });
            bail!(
                "no editor window after {} s (the editor still runs); {} ends:\n{}",
                WINDOW_TIMEOUT.as_secs(),
                log_path.display(),
                tail(&log_path, 20)
            );
        }
        std::thread::sleep(Duration::from_millis(250));
    }
}

fn check_scene(scene: &str, out: &Path) -> Result<()> {
    // A recovery file of an earlier run would open the Recover prompt over
    // the viewport: each editor gets an empty recovery folder of its own.
    let scratch = out.join(scene);
    let _ = std::fs::remove_dir_all(&scratch);
    std::fs::create_dir_all(&scratch)?;
    let report_file: PathBuf = scratch.join("ui-report.txt");
    // Another start if one shows no window: a start right after the
    // previous editor was killed was refused its X connection (seen in CI
    // and here; `Editor`'s drop now waits for the server). Each attempt's
    // output is kept, and a failed attempt is reported on stdout with its
    // tail, naming its cause.
    let mut failures = Vec::new();
    let (_editor, window) = loop {
        let attempt = failures.len() + 1;
        match start_editor(scene, &scratch, &report_file, attempt) {
            Ok(started) => break started,
            Err(e) if attempt < EDITOR_STARTS => {
                println!("{scene}: start {attempt} failed, starting again: {e:#}");
                failures.push(format!("{e:#}"));
                std::thread::sleep(2 * X_SETTLE);
            }
            Err(e) => {
                failures.push(format!("{e:#}"));
                bail!("{scene}: the editor showed no window in {attempt} starts: {failures:#?}");
            }
        }
    };
    // No window manager: the window gets the keyboard focus from us, and
    // the keys then arrive through XTEST like a keyboard's.
    focus(&window, scene)?;
    let report = wait_for_label(&report_file, "Final image", Duration::from_secs(60))
        .with_context(|| format!("{scene}: the editor wrote no UI report"))?;
    ensure!(
        report.label == "Final image",
        "{scene}: the editor starts on {:?}, not the final image",
        report.label
    );
    let (origin_x, origin_y) = window_origin(&window)?;
    let (screen_w, screen_h) = screenshot()?.dimensions();
    let area_of = |viewport: Rect| -> Result<Rect> {
        ensure!(
            viewport.width > 4 * CROP_MARGIN && viewport.height > 4 * CROP_MARGIN,
            "{scene}: the viewport is {viewport:?}"
        );
        let area = Rect {
            x: origin_x + viewport.x + CROP_MARGIN,
            y: origin_y + viewport.y + CROP_MARGIN,
            width: viewport.width - 2 * CROP_MARGIN,
            height: viewport.height - 2 * CROP_MARGIN,
        };
        ensure!(
            area.x + area.width <= screen_w && area.y + area.height <= screen_h,
            "{scene}: the viewport {area:?} is not on the {screen_w}×{screen_h} screen"
        );
        Ok(area)
    };
    let first = wait_for(Duration::from_secs(60), area_of(report.viewport)?, |shot| {
        !is_blank(shot)
    })?;
    ensure!(!is_blank(&first), "{scene}: the viewport stayed blank");
    // The panels settle in the first frames (the viewport's rectangle moves
    // by a few pixels): wait for two captures in a row to agree, then take
    // the rectangle the editor reports now, and keep it.
    let mut last = first;
    wait_for(Duration::from_secs(20), area_of(report.viewport)?, |shot| {
        let settled = *shot == last;
        last = shot.clone();
        settled
    })?;
    let viewport = last_report(&report_file)
        .with_context(|| format!("{scene}: no UI report"))?
        .viewport;
    let area = area_of(viewport)?;
    let mut previous = crop(&screenshot()?, area);
    previous.save(out.join(format!("{scene}-start.png")))?;
    for (key, label) in KEYS {
        focus(&window, scene)?;
        xdotool(&["key", key])?;
        let report = wait_for_label(&report_file, label, Duration::from_secs(20));
        let shown = report.as_ref().map(|r| r.label.as_str());
        ensure!(
            shown == Some(label),
            "{scene}: after key {key} the status bar shows {shown:?}, not {label:?}"
        );
        let moved = report.as_ref().map(|r| r.viewport);
        ensure!(
            moved == Some(viewport),
            "{scene}: after key {key} the viewport moved from {viewport:?} to {moved:?}"
        );
        let changed = wait_for(Duration::from_secs(20), area, |shot| *shot != previous)?;
        // A capture can land while the viewport is being redrawn: wait until
        // two captures in a row agree.
        let mut last = changed;
        let shot = wait_for(Duration::from_secs(20), area, |shot| {
            let settled = *shot == last;
            last = shot.clone();
            settled
        })?;
        shot.save(out.join(format!("{scene}-key-{key}.png")))?;
        ensure!(
            shot != previous,
            "{scene}: key {key} ({label}) did not change the viewport's pixels"
        );
        previous = shot;
    }
    Ok(())
}

#[test]
fn editor_window_responds_to_every_view_key() -> Result<()> {
    if std::env::var("UBERSHADE_WINDOW_TEST").ok().as_deref() != Some("1") {
        eprintln!(
            "note: window test skipped (set UBERSHADE_WINDOW_TEST=1 and DISPLAY, as .ci/run does)"
        );
        return Ok(());
    }
    ensure!(
        std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty()),
        "UBERSHADE_WINDOW_TEST=1 but DISPLAY is not set: start an X server (Xvfb :99) and set DISPLAY"
    );
    let out = project_root().join("target/window-test");
    std::fs::create_dir_all(&out)?;
    for scene in ["default", "many-lights", "material-test"] {
        check_scene(scene, &out)?;
    }
    Ok(())
}

#[test]
fn report_lines_parse() {
    assert_eq!(
        parse_report_line("viewport 220 24 850 812 | view 7 Normals + wireframe"),
        Some(Report {
            viewport: Rect {
                x: 220,
                y: 24,
                width: 850,
                height: 812
            },
            label: "7 Normals + wireframe".into()
        })
    );
    assert_eq!(parse_report_line("viewport 1 2 3 | view x"), None);
    assert_eq!(parse_report_line("garbage"), None);
}
