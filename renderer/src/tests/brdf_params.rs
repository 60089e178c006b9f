//! Tests of `brdf_params.rs`.

use super::*;

#[test]
fn gpu_image_puts_each_parameter_at_its_offset() {
    let p = BrdfParams::defaults(MaterialModel::CookTorrance).with(Param::N, [1.33, 0.0, 0.0]);
    let gpu = p.to_gpu();
    assert_eq!(gpu.words[0] as i32, MaterialModel::CookTorrance.id());
    let at = gpu_word_offset(Param::N);
    assert_eq!(f32::from_bits(gpu.words[at]), 1.33);
    let at = gpu_word_offset(Param::Diffuse);
    assert_eq!(f32::from_bits(gpu.words[at + 2]), 0.6);
    assert_eq!(std::mem::size_of::<GpuBrdfParams>() % 16, 0);
}

#[test]
fn defaults_follow_material_new() {
    let p = BrdfParams::defaults(MaterialModel::CookTorrance);
    let m = Material::new("x", MaterialModel::CookTorrance);
    assert_eq!(p.model, MaterialModel::CookTorrance);
    assert_eq!(p.m, f64::from(m.m));
    assert_eq!(p.n, f64::from(m.n));
    assert_eq!(p.diffuse, m.diffuse.map(f64::from));
    assert_eq!(p.variant, m.variant);
}

#[test]
fn cli_params_parse() -> std::result::Result<(), Box<dyn std::error::Error>> {
    let mut p = BrdfParams::defaults(MaterialModel::WardAniso);
    p.set_cli_param("diffuse", "0.1, 0.2,0.3")?;
    p.set_cli_param("specular", "1,0,0.5")?;
    p.set_cli_param("color", "2,2,2")?;
    p.set_cli_param("exponent", "128")?;
    p.set_cli_param("m", "0.25")?;
    p.set_cli_param("n", "1.33")?;
    p.set_cli_param("alpha", "0.07")?;
    p.set_cli_param("alpha_x", "0.05")?;
    p.set_cli_param("alpha_y", "-3")?;
    p.set_cli_param("variant", "bounded")?;
    assert_eq!(p.diffuse, [0.1, 0.2, 0.3]);
    assert_eq!(p.specular, [1.0, 0.0, 0.5]);
    assert_eq!(p.color, [2.0, 2.0, 2.0]);
    assert_eq!((p.exponent, p.m, p.n), (128.0, 0.25, 1.33));
    assert_eq!((p.alpha, p.alpha_x, p.alpha_y), (0.07, 0.05, -3.0));
    assert_eq!(p.variant, WardVariant::Bounded);
    p.set_cli_param("variant", "ward1992")?;
    assert_eq!(p.variant, WardVariant::Ward1992);
    Ok(())
}

#[test]
fn bad_cli_params_name_parameter_and_cause() {
    let cases = [
        ("diffuse", "1,2", "3 comma-separated"),
        ("specular", "1,2,3,4", "got 4"),
        ("color", "1,x,3", "`x` is not a number"),
        ("diffuse", "1,-1,3", "negative"),
        ("exponent", "inf", "not finite"),
        ("m", "NaN", "not finite"),
        ("alpha", "", "is not a number"),
        ("variant", "ward2010", "ward1992"),
        ("roughness", "0.3", "unknown parameter `roughness`"),
    ];
    for (name, value, cause) in cases {
        let mut p = BrdfParams::defaults(MaterialModel::Ward);
        let before = p;
        match p.set_cli_param(name, value) {
            Ok(()) => panic!("{name}={value} was accepted"),
            Err(e) => {
                let msg = e.to_string();
                assert!(msg.contains(name), "{msg:?} does not name {name}");
                assert!(msg.contains(cause), "{msg:?} does not say {cause:?}");
            }
        }
        assert_eq!(p, before, "a rejected value must not change the parameters");
    }
}
