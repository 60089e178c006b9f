//! Tests of `loading/text.rs`.

use super::*;

#[test]
fn bom_is_stripped_without_a_repair() -> Result<(), String> {
    let decoded = decode_text(b"\xEF\xBB\xBFv 0 0 0\n")?;
    assert_eq!(decoded.text, "v 0 0 0\n");
    assert!(decoded.repairs.is_empty());
    Ok(())
}

#[test]
fn invalid_utf8_is_decoded_lossily_once() -> Result<(), String> {
    let decoded = decode_text(b"o caf\xE9\nv 0 0 0\xFF\n")?;
    assert_eq!(decoded.text, "o caf\u{FFFD}\nv 0 0 0\u{FFFD}\n");
    assert_eq!(decoded.repairs.len(), 1);
    assert!(
        decoded.repairs[0].contains("byte 5"),
        "{:?}",
        decoded.repairs
    );
    assert!(
        decoded.repairs[0].contains("2 bad"),
        "{:?}",
        decoded.repairs
    );
    Ok(())
}

#[test]
fn nul_bytes_are_removed() -> Result<(), String> {
    let decoded = decode_text(b"f 1 2 3\0\0\n")?;
    assert_eq!(decoded.text, "f 1 2 3\n");
    assert!(decoded.repairs[0].contains("2 NUL"));
    Ok(())
}

#[test]
fn utf16_with_and_without_bom_is_refused() {
    let le: Vec<u8> = "v 0 0 0\n"
        .encode_utf16()
        .flat_map(u16::to_le_bytes)
        .collect();
    let be: Vec<u8> = "v 0 0 0\n"
        .encode_utf16()
        .flat_map(u16::to_be_bytes)
        .collect();
    for bytes in [[&[0xFF, 0xFE][..], &le].concat(), le, be] {
        match decode_text(&bytes) {
            Ok(_) => panic!("UTF-16 accepted: {bytes:?}"),
            Err(cause) => assert!(cause.contains("UTF-16"), "{cause}"),
        }
    }
}
