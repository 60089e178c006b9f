//! Tests of `loading/obj.rs`.

use super::*;

#[test]
fn mtllib_names_split_at_unescaped_spaces() {
    assert_eq!(split_mtllib("a.mtl  b\\ c.mtl"), vec!["a.mtl", "b c.mtl"]);
    assert_eq!(split_mtllib("dir\\x.mtl"), vec!["dir\\x.mtl"]);
    assert_eq!(unescape_spaces("my\\ lib.mtl"), "my lib.mtl");
}
