//! The texture semantics of DESIGN.md §3.3, read back from the g-buffer:
//! colour textures (sRGB) multiply their uniform; a scalar texture's red
//! channel (linear) times the slot's scale replaces the uniform; an empty
//! slot leaves the uniform as it is.

use anyhow::{Context, Result, ensure};
use glam::{Mat4, Vec3};
use ubershade_renderer::primitives::plane;
use ubershade_renderer::scene::{
    Material, MaterialModel, OrbitCamera, Param, Scene, SceneObject, TextureImage, TextureSource,
};
use ubershade_tests::{for_each_backend, render};

fn constant_texture(name: &str, rgba: [u8; 4]) -> TextureImage {
    TextureImage {
        source: TextureSource::Builtin(name.into()),
        width: 4,
        height: 4,
        rgba8: rgba.repeat(16),
    }
}

/// The IEC 61966-2-1 decode, as the *Srgb texture formats apply it.
fn srgb_to_linear(byte: u8) -> f32 {
    let c = f32::from(byte) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// A quad filling the view, with one material.
fn quad_scene(material: Material, textures: Vec<TextureImage>) -> Scene {
    Scene {
        name: "texture semantics".into(),
        meshes: vec![plane(4.0, 4.0, 1)],
        materials: vec![material],
        textures,
        objects: vec![SceneObject {
            name: "quad".into(),
            mesh: 0,
            material: 0,
            transform: Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2),
        }],
        camera: OrbitCamera {
            target: Vec3::ZERO,
            distance: 3.0,
            yaw: 0.0,
            pitch: 0.0,
            ..OrbitCamera::default()
        },
        ..Scene::default()
    }
}

/// G-buffer texels 1–4 at the centre pixel.
fn centre_texels(
    scene: &Scene,
    context: &ubershade_renderer::gpu::GpuContext,
) -> Result<[[f32; 4]; 4]> {
    let (w, h) = (64, 48);
    let renderer = render(context, scene, scene.view, w, h)?;
    let centre = (h / 2 * w + w / 2) as usize;
    let gbuffer = renderer.readback().gbuffer_all()?;
    let at = |slot: &[[f32; 4]]| slot.get(centre).copied().context("centre pixel read back");
    Ok([
        at(&gbuffer.diffuse)?,
        at(&gbuffer.position)?,
        at(&gbuffer.material1)?,
        at(&gbuffer.material2)?,
    ])
}

fn close(got: f32, want: f32, what: &str) -> Result<()> {
    // llvmpipe decodes sRGB texels with an approximation (measured: 0.57658
    // for byte 200, exactly 0.57758; 0.1283 for byte 100, exactly 0.1274):
    // up to 0.7 %, a third of an 8-bit step. 1 % allows that and still fails
    // any wrong semantics (a missing sRGB decode, a missing ×, a wrong scale
    // are all ≥ 20 % off).
    ensure!(
        (got - want).abs() <= 1e-2 * want.abs().max(1e-3),
        "{what}: got {got}, want {want}"
    );
    Ok(())
}

const COLOUR: [u8; 4] = [200, 100, 50, 255];
const SCALAR: [u8; 4] = [128, 7, 3, 255];

/// Fails unless the material-1 texel `material1` holds `model`'s id.
fn ensure_model(material1: [f32; 4], model: MaterialModel) -> Result<()> {
    ensure!(
        material1[0] == model.id() as f32,
        "material id {}, expected {model:?}'s",
        material1[0]
    );
    Ok(())
}

#[test]
fn colour_textures_multiply_and_scalar_textures_replace_times_scale() -> Result<()> {
    let mut phong = Material::new("phong", MaterialModel::BlinnPhong);
    phong.diffuse = [0.5, 0.8, 1.0];
    phong.specular = [0.25, 0.5, 1.0];
    phong.exponent = 64.0;
    phong.set_texture(Param::Diffuse, Some(0));
    phong.set_texture(Param::Specular, Some(0));
    phong.set_texture(Param::Exponent, Some(1));
    let textures = vec![
        constant_texture("colour", COLOUR),
        constant_texture("scalar", SCALAR),
    ];
    let textured = quad_scene(phong.clone(), textures.clone());

    let mut scaled = phong.clone();
    scaled.set_scale(Param::Exponent, 100.0);
    let scaled = quad_scene(scaled, textures.clone());

    let mut plain = phong.clone();
    plain.set_texture(Param::Diffuse, None);
    plain.set_texture(Param::Specular, None);
    plain.set_texture(Param::Exponent, None);
    let plain = quad_scene(plain, textures.clone());

    let mut cook = Material::new("cook", MaterialModel::CookTorrance);
    cook.set_texture(Param::M, Some(1));
    cook.set_texture(Param::N, Some(2));
    let cook = quad_scene(
        cook,
        vec![
            constant_texture("colour", COLOUR),
            constant_texture("m", SCALAR),
            constant_texture("n", [3, 0, 0, 255]),
        ],
    );

    let mut aniso = Material::new("aniso", MaterialModel::WardAniso);
    aniso.alpha_x = 0.3;
    aniso.set_texture(Param::AlphaY, Some(1));
    let aniso = quad_scene(aniso, textures.clone());

    let mut unshaded = Material::new("unshaded", MaterialModel::Unshaded);
    unshaded.color = [1.0, 0.5, 0.25];
    unshaded.set_texture(Param::Diffuse, Some(0));
    let unshaded = quad_scene(unshaded, textures);

    let texture_colour = [
        srgb_to_linear(COLOUR[0]),
        srgb_to_linear(COLOUR[1]),
        srgb_to_linear(COLOUR[2]),
    ];
    let scalar_value = f32::from(SCALAR[0]) / 255.0;

    for_each_backend(|_, context| {
        let [diffuse, _, material1, material2] = centre_texels(&textured, context)?;
        ensure_model(material1, MaterialModel::BlinnPhong)?;
        for c in 0..3 {
            close(
                diffuse[c],
                phong.diffuse[c] * texture_colour[c],
                "diffuse = uniform × sRGB texture",
            )?;
            close(
                material1[1 + c],
                phong.specular[c] * texture_colour[c],
                "specular = uniform × sRGB texture",
            )?;
        }
        close(
            material2[0],
            scalar_value * 255.0,
            "exponent = texture × 255",
        )?;

        let [_, _, _, material2] = centre_texels(&scaled, context)?;
        close(
            material2[0],
            scalar_value * 100.0,
            "exponent = texture × custom scale 100",
        )?;

        let [diffuse, _, material1, material2] = centre_texels(&plain, context)?;
        for c in 0..3 {
            close(diffuse[c], phong.diffuse[c], "untextured diffuse = uniform")?;
            close(
                material1[1 + c],
                phong.specular[c],
                "untextured specular = uniform",
            )?;
        }
        close(material2[0], 64.0, "untextured exponent = uniform")?;

        let [_, _, material1, material2] = centre_texels(&cook, context)?;
        ensure_model(material1, MaterialModel::CookTorrance)?;
        close(material2[0], scalar_value, "m = texture × 1")?;
        close(material2[1], 3.0, "n = texture × 255")?;

        let [_, _, material1, material2] = centre_texels(&aniso, context)?;
        ensure!(
            material1[0].abs() == MaterialModel::WardAniso.id() as f32,
            "material id {}",
            material1[0]
        );
        close(material2[2], 0.3, "untextured alpha_x = uniform")?;
        close(material2[3], scalar_value, "alpha_y = texture × 1")?;

        let [diffuse, _, material1, _] = centre_texels(&unshaded, context)?;
        ensure_model(material1, MaterialModel::Unshaded)?;
        for c in 0..3 {
            close(
                diffuse[c],
                unshaded.materials[0].color[c] * texture_colour[c],
                "unshaded colour × sRGB texture",
            )?;
        }
        Ok(())
    })
}

/// The mesh passes draw each texture set with its own pipeline
/// (renderer/src/passes/surface_pipelines.rs): texturing a slot of an
/// untextured material builds that set's geometry pipeline on the next
/// frame, once, and the frame shows the texture; untexturing it again
/// builds nothing and shows the uniform.
#[test]
fn a_new_texture_set_builds_one_geometry_pipeline_and_shows_its_texture() -> Result<()> {
    let mut plain = Material::new("plain", MaterialModel::Lambertian);
    plain.diffuse = [0.5, 0.8, 1.0];
    let mut textured = plain.clone();
    textured.set_texture(Param::Diffuse, Some(0));
    let scene = quad_scene(plain.clone(), vec![constant_texture("colour", COLOUR)]);
    let (w, h) = (64, 48);
    let centre = (h / 2 * w + w / 2) as usize;
    for_each_backend(|backend, context| {
        let mut renderer = render(context, &scene, scene.view, w, h)?;
        let diffuse_at_centre = |renderer: &ubershade_renderer::Renderer| -> Result<[f32; 4]> {
            let gbuffer = renderer.readback().gbuffer_all()?;
            gbuffer.diffuse.get(centre).copied().context("centre pixel")
        };
        let before = renderer.stats().pipeline_creations;
        for (step, material, pipelines, colour) in [
            ("texturing the diffuse slot", &textured, 1, true),
            ("the next frame", &textured, 1, true),
            ("untexturing it", &plain, 1, false),
            ("texturing it again", &textured, 1, true),
        ] {
            renderer.apply(ubershade_renderer::Edit::Material {
                index: 0,
                material: Box::new(material.clone()),
            })?;
            renderer.render(&scene.camera, &scene.view)?;
            let built = renderer.stats().pipeline_creations - before;
            ensure!(
                built == pipelines,
                "{backend}: after {step}, {built} pipelines were built since the untextured frame, not {pipelines}"
            );
            let diffuse = diffuse_at_centre(&renderer)?;
            let texture = if colour {
                srgb_to_linear(COLOUR[0])
            } else {
                1.0
            };
            close(
                diffuse[0],
                plain.diffuse[0] * texture,
                &format!("{backend}, {step}: diffuse red"),
            )?;
        }
        Ok(())
    })
}
