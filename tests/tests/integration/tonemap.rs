//! Tone mapping (issue 13, item 6): for every operator and an exposure
//! that pushes the material-test's highlights far past 1, each pixel of
//! the view pass's sRGB output equals the CPU mirror
//! (`ubershade_renderer::tonemap::ToneMap::apply`, then the sRGB encode) of
//! the same frame's linear radiance read back from the final buffer, within
//! one 8-bit step. The operators must also differ from each other where the
//! radiance is above 1, or the test would pass with tone mapping ignored.

use anyhow::{Result, ensure};
use ubershade_renderer::color::linear_to_srgb;
use ubershade_renderer::scene::{ToneMap, ViewSettings};
use ubershade_renderer::tonemap::exposure_scale;
use ubershade_tests::{for_each_backend_on, render};

const WIDTH: u32 = 160;
const HEIGHT: u32 = 120;
/// +2.5 EV: about a third of the lit pixels go past 1 before the operator.
const EXPOSURE_EV: f32 = 2.5;

#[test]
fn every_tone_map_matches_its_cpu_mirror_on_the_frame_radiance() -> Result<()> {
    for_each_backend_on("material-test", |_, context, scene| {
        let mut outputs = Vec::new();
        for op in ToneMap::ALL {
            let view = ViewSettings {
                exposure: exposure_scale(EXPOSURE_EV),
                tonemap: op,
                ..scene.view
            };
            let renderer = render(context, scene, view, WIDTH, HEIGHT)?;
            let radiance = renderer.readback().final_radiance()?;
            let output = renderer.readback().output()?;
            let mut worst = (0u8, 0usize, 0usize);
            let mut above_one = 0usize;
            for (pixel, texel) in radiance.rgba.iter().enumerate() {
                for (channel, value) in texel.iter().take(3).enumerate() {
                    let exposed = f64::from(*value) * f64::from(view.exposure);
                    above_one += usize::from(exposed > 1.0);
                    let mapped = op.apply(exposed) as f32;
                    let want = (linear_to_srgb(mapped) * 255.0).round() as u8;
                    let got = output.bytes[pixel * 4 + channel];
                    let diff = got.abs_diff(want);
                    if diff > worst.0 {
                        worst = (diff, pixel, channel);
                    }
                }
            }
            let (diff, pixel, channel) = worst;
            ensure!(
                diff <= 1,
                "{}: pixel ({}, {}) channel {channel}: output differs from the CPU tone map by {diff} steps \
                 (radiance {:?} × {})",
                op.cli_name(),
                pixel % WIDTH as usize,
                pixel / WIDTH as usize,
                radiance.rgba[pixel],
                view.exposure
            );
            ensure!(
                above_one > radiance.rgba.len() / 20,
                "only {above_one} channels above 1 at {EXPOSURE_EV} EV: the test would not tell operators apart"
            );
            println!(
                "{}: max difference {diff} step(s), {above_one} channels above 1",
                op.cli_name()
            );
            outputs.push((op, output.bytes));
        }
        for (i, (a, bytes_a)) in outputs.iter().enumerate() {
            for (b, bytes_b) in &outputs[i + 1..] {
                let differing = bytes_a.iter().zip(bytes_b).filter(|(x, y)| x != y).count();
                ensure!(
                    differing > bytes_a.len() / 20,
                    "{} and {} give nearly the same image ({differing} bytes differ)",
                    a.cli_name(),
                    b.cli_name()
                );
            }
        }
        Ok(())
    })
}
