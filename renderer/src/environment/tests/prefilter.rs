//! Tests of `environment/prefilter.rs`.

use super::*;

#[test]
fn uniform_radiance_has_irradiance_pi_in_every_direction() {
    let e_map = IrradianceMap::convolve(&EnvironmentMap::uniform([1.0, 0.5, 2.0]));
    for n in [
        [0.0, 1.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 0.0, -1.0],
        [0.6, -0.8, 0.0],
    ] {
        let e = e_map.irradiance(n);
        for (got, want) in e.iter().zip([1.0, 0.5, 2.0]) {
            assert!(
                (got - PI * want).abs() < 2e-3 * PI * want,
                "E({n:?}) = {got}, want π·{want}"
            );
        }
    }
}

#[test]
fn a_bright_upper_hemisphere_lights_up_facing_normals_more() {
    // L = 1 above the horizon, 0 below: E(up) = π, E(down) = 0 and
    // E(horizontal) = π/2 (to the texels' discretization, 1 %).
    let (w, h) = (64, 32);
    let texels = (0..h)
        .flat_map(|row| (0..w).map(move |_| if row < h / 2 { [1.0; 3] } else { [0.0; 3] }))
        .collect();
    let map = EnvironmentMap {
        width: w,
        height: h,
        texels,
    };
    let e_map = IrradianceMap::convolve(&map);
    for (n, want) in [
        ([0.0, 1.0, 0.0], PI),
        ([0.0, -1.0, 0.0], 0.0),
        ([1.0, 0.0, 0.0], PI / 2.0),
    ] {
        let got = e_map.irradiance(n)[0];
        assert!(
            (got - want).abs() < 0.06 * PI,
            "E({n:?}) = {got}, want {want}"
        );
    }
}

#[test]
fn a_small_bright_sun_keeps_its_power() {
    // One hot texel of a 2048 × 1024 map: the box filter keeps its power,
    // so E along its direction is L · Ω_texel.
    let (w, h) = (2048u32, 1024u32);
    let mut texels = vec![[0.0f32; 3]; (w * h) as usize];
    let (column, row) = (w / 4, h / 4);
    texels[(row * w + column) as usize] = [1.0e4; 3];
    let map = EnvironmentMap {
        width: w,
        height: h,
        texels,
    };
    let sun = uv_to_direction(
        (f64::from(column) + 0.5) / f64::from(w),
        (f64::from(row) + 0.5) / f64::from(h),
    );
    let want = 1.0e4 * map.texel_solid_angle(row);
    let got = IrradianceMap::convolve(&map).irradiance(sun)[0];
    assert!(
        (got - want).abs() < 0.05 * want,
        "E(sun) = {got}, want {want}"
    );
}

#[test]
fn mips_halve_down_to_one_texel_and_keep_the_mean() {
    let map = EnvironmentMap {
        width: 8,
        height: 2,
        texels: (0..16).map(|i| [i as f32, 1.0, 0.0]).collect(),
    };
    let levels = source_mips(&map);
    let sizes: Vec<(u32, u32)> = levels.iter().map(|l| (l.width, l.height)).collect();
    assert_eq!(sizes, vec![(8, 2), (4, 1), (2, 1), (1, 1)]);
    let last = &levels[levels.len() - 1].texels[0];
    assert!((last[0] - 7.5).abs() < 1e-5, "mean {}", last[0]);
    assert_eq!(last[1], 1.0);
}

mod sky_tests {
    use super::*;
    use crate::brdf_params::BrdfParams;
    use crate::environment::Environment;
    use crate::reference::environment::{ShadingFrame, reflected_radiance};
    use crate::scene::MaterialModel;
    use glam::DVec3;

    /// Under the sky (sun included), the irradiance map's E(n) / π agrees
    /// with the quadrature of a white Lambertian surface within 0.5 % for
    /// normals up, sideways and down.
    #[test]
    fn the_irradiance_map_matches_the_quadrature_under_the_sky() {
        let map = crate::environment::EnvironmentMap::sky();
        let environment = Environment::default();
        let e_map = IrradianceMap::convolve(&map);
        let lambert = BrdfParams {
            diffuse: [1.0; 3],
            ..BrdfParams::defaults(MaterialModel::Lambertian)
        };
        for n in [
            DVec3::Y,
            DVec3::new(0.6, 0.8, 0.0),
            DVec3::X,
            DVec3::new(0.0, 0.3, -0.9539392014169456),
            -DVec3::Y,
        ] {
            let (t, b) = n.any_orthonormal_pair();
            let frame = ShadingFrame { n, t, b, v: n };
            let want = reflected_radiance(&lambert, frame, &environment, &map, 2)[1];
            let got = e_map.irradiance(n.to_array())[1] / PI;
            println!("n = {n:?}: irradiance map {got:.5}, quadrature {want:.5}");
            assert!(
                (got - want).abs() < 0.005 * want,
                "n = {n:?}: irradiance map E/π = {got:.5} vs quadrature {want:.5}"
            );
        }
    }
}
