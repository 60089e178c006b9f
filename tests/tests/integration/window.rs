//! The real editor binary in a real window: for each built-in scene, start
//! `ubershade --scene S` on the X display, send keys 1–9, 0 and w with
//! xdotool, capture the screen with ImageMagick's `import`, and check that
//! the viewport is not blank and that every key changes what is shown.
//!
//! Runs when `UBERSHADE_WINDOW_TEST=1` and `DISPLAY` is set (`.ci/run`
//! starts Xvfb for it); otherwise it prints a note and passes. Screenshots
//! are kept in `target/window-test/` to look at.

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{Context, Result, bail, ensure};
use ubershade_tests::{project_root, ubershade_bin};

/// Kills the editor when the test ends, however it ends.
struct Editor(Child);

impl Drop for Editor {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

fn xdotool(args: &[&str]) -> Result<String> {
    let output = Command::new("xdotool")
        .args(args)
        .output()
        .context("running xdotool")?;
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

/// The central part of the window, where the viewport is.
fn viewport_region(image: &image::RgbaImage) -> image::RgbaImage {
    let (w, h) = image.dimensions();
    image::imageops::crop_imm(image, w * 3 / 10, h / 5, w * 2 / 5, h * 3 / 5).to_image()
}

fn is_blank(image: &image::RgbaImage) -> bool {
    let first = image.get_pixel(0, 0);
    image.pixels().all(|p| p == first)
}

/// Polls the screen until `accept` holds for the region `crop` takes, or
/// returns the last capture after `timeout`.
fn wait_for(
    timeout: Duration,
    crop: impl Fn(&image::RgbaImage) -> image::RgbaImage,
    mut accept: impl FnMut(&image::RgbaImage) -> bool,
) -> Result<image::RgbaImage> {
    let start = Instant::now();
    loop {
        let shot = crop(&screenshot()?);
        if accept(&shot) {
            return Ok(shot);
        }
        if start.elapsed() > timeout {
            return Ok(shot);
        }
        std::thread::sleep(Duration::from_millis(250));
    }
}

fn check_scene(scene: &str, out: &Path) -> Result<()> {
    // A recovery file of an earlier run would open the Recover prompt over
    // the viewport: each editor gets an empty recovery folder of its own.
    let recovery = project_root()
        .join("target/window-test/recovery")
        .join(scene);
    let _ = std::fs::remove_dir_all(&recovery);
    let child = Command::new(ubershade_bin()?)
        .args(["--scene", scene])
        .env("UBERSHADE_RECOVERY_DIR", &recovery)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .context("starting the editor")?;
    let _editor = Editor(child);
    let start = Instant::now();
    let window = loop {
        let found = xdotool(&["search", "--name", "^ubershade$"])?;
        if let Some(id) = found.lines().next() {
            break id.to_owned();
        }
        if start.elapsed() > Duration::from_secs(60) {
            bail!("{scene}: no editor window after 60 s");
        }
        std::thread::sleep(Duration::from_millis(250));
    };
    xdotool(&["windowfocus", &window])?;
    let first = wait_for(Duration::from_secs(60), viewport_region, |shot| {
        !is_blank(shot)
    })?;
    ensure!(!is_blank(&first), "{scene}: the viewport stayed blank");
    // Change is checked on the whole window: in an all-Lambertian scene
    // material 2 and the silhouette are both black by design, and only the
    // status line (which names the view) tells them apart.
    let mut previous = screenshot()?;
    previous.save(out.join(format!("{scene}-start.png")))?;
    for key in ["1", "2", "3", "4", "5", "6", "7", "8", "9", "0", "w"] {
        xdotool(&["windowfocus", &window])?;
        xdotool(&["key", key])?;
        let changed = wait_for(Duration::from_secs(20), image::RgbaImage::clone, |shot| {
            *shot != previous
        })?;
        // A capture can land between the status line and the viewport
        // updating: wait until two captures in a row agree.
        let mut last = changed;
        let shot = wait_for(Duration::from_secs(20), image::RgbaImage::clone, |shot| {
            let settled = *shot == last;
            last = shot.clone();
            settled
        })?;
        shot.save(out.join(format!("{scene}-key-{key}.png")))?;
        ensure!(
            shot != previous,
            "{scene}: key {key} did not change the viewport"
        );
        previous = shot;
    }
    Ok(())
}

#[test]
fn editor_window_responds_to_every_view_key() -> Result<()> {
    if std::env::var("UBERSHADE_WINDOW_TEST").ok().as_deref() != Some("1")
        || std::env::var_os("DISPLAY").is_none()
    {
        eprintln!(
            "note: window test skipped (set UBERSHADE_WINDOW_TEST=1 and DISPLAY, as .ci/run does)"
        );
        return Ok(());
    }
    let out = project_root().join("target/window-test");
    std::fs::create_dir_all(&out)?;
    for scene in ["default", "many-lights", "material-test"] {
        check_scene(scene, &out)?;
    }
    Ok(())
}
