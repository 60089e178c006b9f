//! Tests of `pass_timing.rs`.

use super::*;

#[test]
fn labels_and_keys_are_unique_and_map_back() {
    for pass in FramePass::ALL {
        assert_eq!(FramePass::from_label(pass.label()), Some(pass));
        let same_key = FramePass::ALL.iter().filter(|p| p.key() == pass.key());
        assert_eq!(same_key.count(), 1, "{pass:?}'s key is unique");
    }
    assert_eq!(FramePass::from_label("frame"), None);
}
