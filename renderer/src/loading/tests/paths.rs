//! Tests of `loading/paths.rs`.

use super::*;

#[test]
fn foreign_paths_fall_back_to_the_file_name() {
    let obj = Path::new("/models/a");
    let c = texture_candidates("C:\\Users\\x\\wood.png", obj, obj);
    assert_eq!(c, vec![PathBuf::from("/models/a/wood.png")]);
    let c = texture_candidates("/etc/shadow", obj, obj);
    assert_eq!(c, vec![PathBuf::from("/models/a/shadow")]);
    let c = texture_candidates("file:///etc/passwd", obj, obj);
    assert_eq!(c, vec![PathBuf::from("/models/a/passwd")]);
    let c = texture_candidates("tex\\wood.png", obj, Path::new("/models/a/mtl"));
    assert_eq!(c[0], PathBuf::from("/models/a/tex/wood.png"));
    assert_eq!(c[1], PathBuf::from("/models/a/mtl/tex/wood.png"));
    assert!(c.contains(&PathBuf::from("/models/a/wood.png")));
}

#[test]
fn names_climbing_out_or_linking_out_are_refused() -> std::io::Result<()> {
    let base = std::env::temp_dir().join(format!("ubershade-paths-{}", std::process::id()));
    let model = base.join("model");
    std::fs::create_dir_all(model.join("sub"))?;
    std::fs::write(base.join("secret.png"), "outside")?;
    std::fs::write(model.join("sub/inside.png"), "inside")?;
    #[cfg(unix)]
    std::os::unix::fs::symlink(base.join("secret.png"), model.join("link.png"))?;

    let climb = texture_candidates("../secret.png", &model, &model);
    let outcome = resolve_inside(&climb, &model);
    assert!(
        matches!(&outcome, Resolved::Refused(r) if r[0].contains("outside")),
        "{outcome:?}"
    );
    let inside = texture_candidates("sub\\inside.png", &model, &model);
    assert_eq!(
        resolve_inside(&inside, &model),
        Resolved::File(model.join("sub/inside.png").canonicalize()?)
    );
    assert_eq!(
        resolve_inside(&texture_candidates("sub", &model, &model), &model),
        Resolved::Refused(vec![format!(
            "{} is not a regular file",
            model.join("sub").display()
        )])
    );
    #[cfg(unix)]
    {
        let link = texture_candidates("link.png", &model, &model);
        assert!(matches!(
            resolve_inside(&link, &model),
            Resolved::Refused(_)
        ));
    }
    assert_eq!(
        resolve_inside(&texture_candidates("none.png", &model, &model), &model),
        Resolved::NotFound
    );
    std::fs::remove_dir_all(&base)
}
