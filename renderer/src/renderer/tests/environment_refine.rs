//! Tests of `renderer/environment_refine.rs`.

use super::*;

#[test]
fn display_intervals_grow_from_the_first_to_the_last_and_restart() {
    let mut schedule = DisplaySchedule::default();
    let mut intervals = Vec::new();
    let mut now = 0.0;
    for _ in 0..12 {
        intervals.push(schedule.interval_s());
        now += schedule.interval_s() * 1.000_001;
        assert!(schedule.due(now), "not due after its interval at {now} s");
        assert!(!schedule.due(now - 0.01 * schedule.interval_s()));
        schedule.displayed(now, false);
    }
    assert_eq!(intervals[0], FIRST_DISPLAY_INTERVAL_S);
    assert!(
        intervals.windows(2).all(|w| w[1] >= w[0]),
        "display intervals shrink: {intervals:?}"
    );
    assert_eq!(
        intervals.last().copied().unwrap_or_default(),
        LAST_DISPLAY_INTERVAL_S,
        "the display interval does not grow to the last: {intervals:?}"
    );
    schedule.displayed(now, true);
    assert_eq!(
        schedule.interval_s(),
        FIRST_DISPLAY_INTERVAL_S,
        "a restart keeps the long interval"
    );
}

#[test]
fn slices_follow_the_measured_rate() {
    let size = (800, 640); // 80 workgroup rows of 6 400 pixels
    // A refinement at the cursor with a measured rate.
    let at = |cursor_row: u32, rate: Option<f64>| Refinement {
        cursor_row,
        seconds_per_pixel_sample: rate,
        error_target: 0.01,
        ..Refinement::default()
    };
    // Before any measurement: an eighth of the rows, one sample.
    let first = at(0, None).plan_slice(size, (0.06, 0.06), (0, 1000));
    assert_eq!((first.rows, first.samples), (10, 1));
    // 1 µs per pixel-sample and 60 ms: 60 000 pixel-samples = 9 rows.
    let slow = at(10, Some(1e-6)).plan_slice(size, (0.06, 0.06), (1, 1000));
    assert_eq!(
        (slow.row_start, slow.rows, slow.samples),
        (10, 9, 1),
        "a slice does not follow the rate from the cursor"
    );
    // Near the bottom the slice stops at the last row.
    let bottom = at(78, Some(1e-6)).plan_slice(size, (0.06, 0.06), (1, 1000));
    assert_eq!(bottom.rows, 2);
    // 10 ns per pixel-sample: 6 million in 60 ms = 11.7 passes of 512 000.
    let fast = at(0, Some(1e-8)).plan_slice(size, (0.06, 0.06), (1, 1000));
    assert_eq!(
        (fast.rows, fast.samples),
        (80, 11),
        "a budget of many passes is not spent on whole passes"
    );
    // Never past the samples left, nor past one frame's most.
    assert_eq!(
        at(0, Some(1e-8))
            .plan_slice(size, (0.06, 0.06), (1, 3))
            .samples,
        3
    );
    assert_eq!(
        at(0, Some(1e-8))
            .plan_slice(size, (100.0, 100.0), (1, 100_000))
            .samples,
        MAX_SAMPLES_PER_FRAME
    );
    // Once the pixels have samples, a sweep's slices add several to
    // fewer rows: a quarter of the count at most, within 16, and what
    // one row fits of the budget.
    let deep = at(0, Some(1e-6)).plan_slice(size, (0.06, 0.06), (40, 1000));
    assert_eq!(
        (deep.rows, deep.samples),
        (1, 9),
        "a slice at 40 spp adds one sample to many rows, not several to few"
    );
    let roomy = at(0, Some(1e-6)).plan_slice(size, (0.6, 0.6), (40, 1000));
    assert_eq!((roomy.rows, roomy.samples), (9, 10));
    let mut sweep = at(0, Some(1e-6));
    let later = sweep.plan_slice(size, (0.6, 0.6), (400, 1000));
    assert_eq!((later.rows, later.samples), (5, MAX_SLICE_SAMPLES));
    assert_eq!(
        at(0, Some(1e-6))
            .plan_slice(size, (0.6, 0.6), (400, 3))
            .samples,
        3,
        "a sweep adds more than the samples left"
    );
    // A sweep that starts late in a budget takes its samples from the
    // whole budget.
    let late = at(0, Some(1e-6)).plan_slice(size, (0.006, 0.6), (400, 1000));
    assert_eq!(
        (late.rows, late.samples),
        (1, MAX_SLICE_SAMPLES),
        "a sweep started at the end of a budget adds few samples"
    );
    // Every slice of a sweep adds its first slice's samples, whatever
    // the budget, so a finished sweep leaves every pixel the same count.
    sweep.cursor_row = 5;
    let next = sweep.plan_slice(size, (0.06, 0.06), (400, 1000));
    assert_eq!(
        (next.row_start, next.rows, next.samples),
        (5, 1, MAX_SLICE_SAMPLES),
        "a slice within a sweep changes its samples"
    );
    // Always at least a row.
    assert_eq!(
        at(0, Some(1e-3))
            .plan_slice(size, (1e-9, 1e-9), (1, 10))
            .rows,
        1
    );
}

#[test]
fn the_budget_follows_the_ui_frame_within_its_bounds() {
    let least = Duration::from_secs_f64(REFINE_BUDGET_PER_UI_FRAME_S);
    assert_eq!(
        refine_budget(0.001),
        least,
        "a cheap UI frame gets the least budget"
    );
    assert_eq!(refine_budget(f64::NAN), least);
    let mid = refine_budget(0.05).as_secs_f64();
    assert!(
        (mid - 0.05 * REFINE_PER_UI_TIME).abs() < 1e-9,
        "a 50 ms UI frame gets {mid} s of sampling"
    );
    assert_eq!(
        refine_budget(10.0),
        Duration::from_secs_f64(MAX_REFINE_BUDGET_S),
        "the UI waits at most the largest budget"
    );
}

#[test]
fn the_estimate_sums_the_workgroups() {
    let estimate = ReferenceEstimate::from_statistics(&[
        2.0, 40.0, 10.0, 0.0, //
        1.0, 20.0, 0.0, 0.0, //
        0.0, 0.0, 0.0, 0.0,
    ]);
    assert_eq!(estimate.lit_pixels, 60);
    assert_eq!(estimate.sampling_pixels, 10);
    assert!((estimate.mean_error - 0.05).abs() < 1e-12);
    assert!(estimate.converged(0.05));
    assert!(!estimate.converged(0.04));
    assert!(
        !estimate.converged(0.0),
        "a target of 0 stops only with no pixel sampling"
    );
    let done = ReferenceEstimate {
        sampling_pixels: 0,
        ..estimate
    };
    assert!(done.converged(0.0), "no pixel sampling is not converged");
}
