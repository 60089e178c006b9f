//! Tests of `viewport/adaptive.rs`.

use super::*;

const FULL: (u32, u32) = (1280, 720);

fn slow() -> FrameCost {
    FrameCost {
        cpu_ms: SLOW_FRAME_MS * 2.0,
        gpu_ms: None,
    }
}

#[test]
fn slow_drag_frames_step_down_to_a_quarter_and_the_release_restores() {
    let mut adaptive = AdaptiveResolution::default();
    assert_eq!(adaptive.render_size(FULL, false, slow()), FULL);
    assert_eq!(adaptive.render_size(FULL, true, slow()), (640, 360));
    assert_eq!(adaptive.status_label().as_deref(), Some("adaptive 1/2"));
    // The half-size frames are measured before the next step.
    for _ in 1..FRAMES_PER_STEP {
        assert_eq!(adaptive.render_size(FULL, true, slow()), (640, 360));
    }
    assert_eq!(adaptive.render_size(FULL, true, slow()), (320, 180));
    assert_eq!(adaptive.render_size(FULL, true, slow()), (320, 180));
    assert_eq!(adaptive.render_size(FULL, false, slow()), FULL);
    assert_eq!(adaptive.status_label(), None);
}

#[test]
fn fast_frames_or_off_keep_the_full_size() {
    let mut adaptive = AdaptiveResolution::default();
    let fast = FrameCost {
        cpu_ms: 1.0,
        gpu_ms: Some(2.0),
    };
    assert_eq!(adaptive.render_size(FULL, true, fast), FULL);
    adaptive.enabled = false;
    assert_eq!(adaptive.render_size(FULL, true, slow()), FULL);
    assert_eq!(adaptive.render_size((3, 1), true, slow()), (3, 1));
}
