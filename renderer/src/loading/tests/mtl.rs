//! Tests of `loading/mtl.rs`.

use super::*;

#[test]
fn texture_options_are_stripped() {
    let cases = [
        ("diffuse.jpg", "diffuse.jpg"),
        (
            "-bm 0.5 -s 1 1 1 normal map with spaces.png",
            "normal map with spaces.png",
        ),
        ("-clamp on ambient.jpg", "ambient.jpg"),
        ("-o 0.1 diffuse.jpg", "diffuse.jpg"),
        ("-s 0.1 0.2 specular.jpg", "specular.jpg"),
        (
            "-t 0.1 0.2 0.3 specular_highlight.jpg",
            "specular_highlight.jpg",
        ),
        (
            "-mm 0.1 0.3 specular_highlight.jpg",
            "specular_highlight.jpg",
        ),
        ("-imfchan r bumpmap2.jpg -bm 1.5", "bumpmap2.jpg"),
        ("-type cube_top specular.jpg", "specular.jpg"),
        ("-colorspace sRGB -o 0.1 diffuse.jpg", "diffuse.jpg"),
        ("-texres 512 input.jpg", "input.jpg"),
        ("-unknown 3 x.png", "x.png"),
        ("texture 01.png", "texture 01.png"),
        ("-bm 2 bump 01.png", "bump 01.png"),
        ("  C:\\tex\\a b.png  ", "C:\\tex\\a b.png"),
    ];
    for (raw, want) in cases {
        assert_eq!(texture_file_name(raw), want, "raw: {raw}");
    }
}

#[test]
fn malformed_statements_are_dropped_before_tobj() {
    let text = "newmtl a\nKd 1 2\nKs 0.5 0.5 0.5\nNs x\nmap_Kd\nd 0.5\n";
    let (kept, repairs) = drop_malformed_statements(text);
    assert_eq!(kept, "newmtl a\nKs 0.5 0.5 0.5\nd 0.5\n");
    assert_eq!(repairs.len(), 3, "{repairs:?}");
    assert!(repairs[0].starts_with("line 2:") && repairs[0].contains("Kd 1 2"));
    // tobj takes the rest without failing or panicking.
    let parsed = tobj::load_mtl_buf(&mut kept.as_bytes());
    assert!(parsed.is_ok(), "{parsed:?}");
}

fn mapped(src: &tobj::Material) -> (Material, Vec<String>) {
    let mut cache = TextureCache::new(Path::new("/nonexistent"), TextureLimits::default());
    let mut warnings = Vec::new();
    let m = map_material(
        src,
        Path::new("/nonexistent/t.mtl"),
        &mut cache,
        &mut warnings,
    );
    (m, warnings)
}

#[test]
fn anisor_quarter_turn_swaps_the_axes() {
    let mut src = tobj::Material {
        name: "brushed".to_owned(),
        ..Default::default()
    };
    src.unknown_param.insert("Pr".to_owned(), "0.2".to_owned());
    src.unknown_param
        .insert("aniso".to_owned(), "0.5".to_owned());
    let (plain, _) = mapped(&src);
    assert_eq!(plain.model, MaterialModel::WardAniso);
    assert!(plain.alpha_x > plain.alpha_y);
    src.unknown_param
        .insert("anisor".to_owned(), "0.25".to_owned());
    let (turned, warnings) = mapped(&src);
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(
        (turned.alpha_x, turned.alpha_y),
        (plain.alpha_y, plain.alpha_x)
    );
}

#[test]
fn non_finite_values_keep_defaults_with_warnings() {
    let src = tobj::Material {
        name: "evil".to_owned(),
        diffuse: Some([f32::NAN, 0.5, -1.0]),
        shininess: Some(f32::NAN),
        optical_density: Some(f32::INFINITY),
        ..Default::default()
    };
    let (m, warnings) = mapped(&src);
    let default = Material::default();
    assert_eq!(m.diffuse, [default.diffuse[0], 0.5, 0.0]);
    assert_eq!(m.exponent, default.exponent);
    assert_eq!(m.n, default.n);
    assert_eq!(warnings.len(), 4, "{warnings:?}");
    assert!(
        warnings
            .iter()
            .all(|w| w.contains("t.mtl") && w.contains("evil"))
    );
}
