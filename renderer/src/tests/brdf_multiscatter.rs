//! Tests of `brdf_multiscatter.rs`.

use super::*;

/// The largest `error(α, μ)` over `points`, with where it is; printed
/// under `label`.
fn worst_case(
    label: &str,
    points: impl Iterator<Item = (f64, f64)>,
    error: impl Fn(f64, f64) -> f64,
) -> (f64, f64, f64) {
    let worst = points
        .map(|(alpha, mu)| (error(alpha, mu), alpha, mu))
        .fold((0.0, 0.0, 0.0), |a, b| if b.0 > a.0 { b } else { a });
    println!(
        "worst {label} {:.2e} at α {:.3} μ {:.2}",
        worst.0, worst.1, worst.2
    );
    worst
}

/// With F0 = 1 the compensated albedo is 1 wherever the lookup is
/// read: the bilinear table stays within 0.5 % of the exact E between
/// its nodes (n·v ≥ 0.1).
#[test]
fn the_lookup_between_nodes_stays_close_to_the_exact_albedo() {
    let points = (0..23).flat_map(|a| {
        let alpha = (0.02 + a as f64 * 0.043).min(1.0);
        (0..19).map(move |m| (alpha, 0.1 + m as f64 * 0.05))
    });
    let (error, alpha, mu) = worst_case("|E/lookup − 1|", points, |alpha, mu| {
        (single_scatter_albedo(mu, alpha) / single_scatter_albedo_lookup(mu, alpha) - 1.0).abs()
    });
    assert!(
        error <= 5e-3,
        "the GGX energy table's lookup is off by {:.2} % at α {alpha:.3} μ {mu:.2}",
        error * 100.0
    );
}

#[test]
fn single_scattering_loses_one_minus_ln2_less_at_alpha_one() {
    let e = single_scatter_albedo(1.0, 1.0);
    let want = 1.0 - std::f64::consts::LN_2;
    assert!((e - want).abs() < 2e-3, "E(1, 1) = {e}, 1 − ln 2 = {want}");
    let factor = compensation(DVec3::ONE, 1.0, 1.0, 1.0);
    assert!(
        (factor.x * e - 1.0).abs() < 5e-3,
        "factor {factor} · E {e} ≠ 1"
    );
}
