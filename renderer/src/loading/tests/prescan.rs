//! Tests of `loading/prescan.rs`.

use super::*;

#[test]
fn prescan_rejects_indices_tobj_would_overflow_on() {
    let base = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\n";
    let none = LoadProgress::new();
    assert_eq!(
        prescan(&format!("{base}f 1 2 3\nf -1 -2 -3\n"), &none),
        Ok(())
    );
    for (face, needle) in [
        ("f 1/-9 2/1 3/1", "relative texture coordinate index -9"),
        (
            "f 1/9223372036854775807 2 3",
            "texture coordinate index 9223372036854775807",
        ),
        ("f 1 2 0", "vertex index 0"),
        ("f 1 2 4", "vertex index 4 is out of range (3 in the file)"),
        (
            "vt 1 1\nf 1/3 2/1 3/1",
            "texture coordinate index 3 is out of range (2 in the file)",
        ),
        ("f -4 1 2", "relative vertex index -4"),
        (
            "f 1 2 99999999999999999999",
            "vertex index 99999999999999999999 is too large",
        ),
    ] {
        match prescan(&format!("{base}{face}\n"), &LoadProgress::new()) {
            Ok(()) => panic!("{face} accepted"),
            Err(e) => assert!(e.contains(needle) && e.contains("line "), "{face}: {e}"),
        }
    }
    // Normal indices without any `vn` are ignored, as tobj does.
    assert_eq!(
        prescan(&format!("{base}f 1//9 2//-7 3//0\n"), &none),
        Ok(())
    );
    // A forward reference to a vertex defined later is allowed (tobj resolves it).
    assert_eq!(
        prescan("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", &none),
        Ok(())
    );
}
