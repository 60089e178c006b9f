//! Text decoding of OBJ and MTL files before tobj sees them (tobj fails a
//! whole file on one byte that is not UTF-8).
//!
//! - A UTF-8 byte-order mark is stripped silently.
//! - UTF-16 (a UTF-16 byte-order mark, or every other byte NUL in the first
//!   line) is an error that says so: such a file must be saved as UTF-8.
//! - Invalid UTF-8 is decoded lossily (each bad sequence becomes U+FFFD) with
//!   one warning giving the first bad byte's offset and the count.
//! - NUL bytes are removed with one warning (tobj reads `f 1 2 3\0` as a
//!   face parse error; no OBJ statement contains a NUL).

use std::borrow::Cow;

/// The UTF-8 byte-order mark.
const UTF8_BOM: &[u8] = b"\xEF\xBB\xBF";

/// How many leading bytes are checked for the NUL pattern of BOM-less UTF-16.
const UTF16_SNIFF_BYTES: usize = 64;

/// Text ready for tobj, and what was repaired on the way.
pub(super) struct DecodedText<'a> {
    pub text: Cow<'a, str>,
    /// Repairs, each a cause without the file name (the caller adds it).
    pub repairs: Vec<String>,
}

/// Whether `bytes` look like UTF-16: a UTF-16 byte-order mark, or text in
/// which every other byte of the start is NUL (ASCII in UTF-16 LE or BE).
fn looks_like_utf16(bytes: &[u8]) -> bool {
    if bytes.starts_with(&[0xFF, 0xFE]) || bytes.starts_with(&[0xFE, 0xFF]) {
        return true;
    }
    let head = &bytes[..bytes.len().min(UTF16_SNIFF_BYTES)];
    if head.len() < 4 {
        return false;
    }
    let zeros_at = |parity: usize| {
        head.iter()
            .enumerate()
            .filter(|(i, _)| i % 2 == parity)
            .all(|(_, b)| *b == 0)
    };
    zeros_at(0) || zeros_at(1)
}

/// Decodes an OBJ or MTL file's bytes; `Err` gives the cause (UTF-16).
pub(super) fn decode_text(bytes: &[u8]) -> Result<DecodedText<'_>, String> {
    if looks_like_utf16(bytes) {
        return Err(
            "the file is UTF-16 text; only UTF-8 (or ASCII) is supported: save it as UTF-8"
                .to_owned(),
        );
    }
    let bytes = bytes.strip_prefix(UTF8_BOM).unwrap_or(bytes);
    let mut repairs = Vec::new();
    let mut text = match std::str::from_utf8(bytes) {
        Ok(text) => Cow::Borrowed(text),
        Err(first) => {
            let lossy = String::from_utf8_lossy(bytes);
            let replaced = lossy.matches('\u{FFFD}').count()
                - String::from_utf8_lossy(&bytes[..first.valid_up_to()])
                    .matches('\u{FFFD}')
                    .count();
            repairs.push(format!(
                "invalid UTF-8 at byte {} ({replaced} bad sequence(s) replaced by U+FFFD); decoded lossily",
                first.valid_up_to()
            ));
            Cow::Owned(lossy.into_owned())
        }
    };
    let nuls = text.bytes().filter(|b| *b == 0).count();
    if nuls > 0 {
        repairs.push(format!("{nuls} NUL byte(s) removed"));
        text = Cow::Owned(text.replace('\0', ""));
    }
    Ok(DecodedText { text, repairs })
}

#[cfg(test)]
#[path = "tests/text.rs"]
mod tests;
