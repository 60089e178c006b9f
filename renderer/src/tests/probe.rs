//! Tests of `probe.rs`.

use super::*;

use crate::builtin::builtin_scene;
use crate::gpu::GpuContext;
use crate::reference::deferred::unpack;

type TestResult = std::result::Result<(), Box<dyn std::error::Error>>;

/// GPU work against ±1e-3 relative (see tests/tests/integration/gpu_vs_cpu.rs
/// for why f32 shading stays within it).
const RELATIVE_BOUND: f64 = 1e-3;
/// Below this the comparison is absolute (darker than one 8-bit step).
const VALUE_FLOOR: f64 = 1e-3;

#[test]
fn decode_of_a_background_surface_has_no_model_and_no_tangent() {
    let surface = unpack([0.0; 4], [0.0; 4], [0.0; 4], [0.0; 4]);
    let probe = decode(3, 4, surface, [0.1, 0.2, 0.3, 1.0]);
    assert!(probe.is_background());
    assert_eq!(
        (probe.model, probe.params, probe.tangent),
        (None, None, None)
    );
    assert_eq!(probe.bitangent_sign, 0.0);
    assert_eq!(probe.final_radiance, [0.1, 0.2, 0.3]);
    assert_eq!(probe.bitangent(), None);
}

#[test]
fn decode_of_mirrored_aniso_ward_flips_the_bitangent() -> TestResult {
    // Tangent +x (octahedral (1, 0)), normal +z (octahedral (0, 0)).
    let surface = unpack(
        [0.5, 0.5, 0.5, 0.0],
        [0.0, 0.0, -3.0, 0.0],
        [-6.0, 0.1, 0.1, 0.1],
        [1.0, 0.0, 0.1, -0.3],
    );
    let probe = decode(0, 0, surface, [0.0; 4]);
    assert_eq!(probe.model, Some(MaterialModel::WardAniso));
    assert_eq!(probe.tangent, Some([1.0, 0.0, 0.0]));
    assert_eq!(probe.bitangent_sign, -1.0);
    assert_eq!(probe.bitangent(), Some([0.0, -1.0, 0.0]));
    let p = probe.params.ok_or("aniso Ward must have params")?;
    assert_eq!(
        (p.alpha_x, p.alpha_y),
        (f64::from(0.1f32), f64::from(0.3f32))
    );
    assert_eq!(p.variant, crate::scene::WardVariant::Bounded);
    Ok(())
}

/// A device per backend under test ([`crate::gpu::test_contexts`]).
fn test_devices() -> std::result::Result<Vec<GpuContext>, String> {
    Ok(crate::gpu::test_contexts("the pixel probe test")?
        .into_iter()
        .map(|(_, context)| context)
        .collect())
}

fn assert_matches_reference(
    renderer: &Renderer,
    camera: &crate::scene::OrbitCamera,
    probe: &PixelProbe,
) -> TestResult {
    let lighting = renderer
        .scene()
        .map(|s| s.lighting(camera))
        .unwrap_or_default();
    let expected = lighting.shade(&probe.surface);
    for c in 0..3 {
        let (got, want) = (f64::from(probe.final_radiance[c]), expected[c]);
        let error = (got - want).abs() / want.abs().max(VALUE_FLOOR);
        if error > RELATIVE_BOUND {
            return Err(format!(
                "pixel ({}, {}) channel {c}: probe {got} vs reference {want} (error {error:e})",
                probe.x, probe.y
            )
            .into());
        }
    }
    Ok(())
}

#[test]
fn probe_decodes_material_test_like_the_ubershader() -> TestResult {
    let scene = builtin_scene("material-test")?;
    let (width, height) = (320, 180);
    for context in test_devices()? {
        let mut renderer = context.uploaded_renderer(&scene, scene.view, width, height)?;
        renderer.render(&scene.camera, &scene.view)?;
        renderer.gpu().wait_idle()?;

        let centre = probe_pixel(&renderer, width / 2, height / 2)?;
        assert_eq!((centre.x, centre.y), (width / 2, height / 2));
        assert!(
            !centre.is_background(),
            "the centre of material-test shows an object"
        );
        assert!(centre.model.is_some() && centre.params.is_some());
        let n = glam::Vec3::from_array(centre.normal);
        assert!(
            (n.length() - 1.0).abs() < 1e-5,
            "normal {n} is not unit length"
        );
        assert!(centre.final_radiance.iter().all(|c| c.is_finite()));
        assert_matches_reference(&renderer, &scene.camera, &centre)?;

        let corner = probe_pixel(&renderer, 0, 0)?;
        assert_eq!(
            corner.material_id, BACKGROUND_ID,
            "the corner is background"
        );
        assert_eq!((corner.model, corner.params), (None, None));
        let n = glam::Vec3::from_array(corner.normal);
        assert!(
            (n.length() - 1.0).abs() < 1e-5,
            "normal {n} is not unit length"
        );
        assert_matches_reference(&renderer, &scene.camera, &corner)?;

        // A grid of probes agrees with the reference on every model it hits.
        let mut ids = std::collections::BTreeSet::new();
        for y in (5..height).step_by(20) {
            for x in (5..width).step_by(20) {
                let probe = probe_pixel(&renderer, x, y)?;
                ids.insert(probe.material_id);
                assert_matches_reference(&renderer, &scene.camera, &probe)?;
            }
        }
        eprintln!("pixel probe grid saw material ids {ids:?}");
        let hit = |id: i32| ids.contains(&id) || ids.contains(&-id);
        assert!(
            hit(BACKGROUND_ID) && MaterialModel::ALL.iter().all(|m| hit(m.id())),
            "the probe grid must hit the background and every model, hit {ids:?}"
        );

        for (x, y) in [(width, 0), (0, height), (u32::MAX, u32::MAX)] {
            match probe_pixel(&renderer, x, y) {
                Err(RendererError::InvalidParameter(message)) => {
                    assert!(message.contains(&format!("({x}, {y})")), "{message}");
                }
                other => return Err(format!("({x}, {y}) gave {other:?}").into()),
            }
        }
    }
    Ok(())
}
