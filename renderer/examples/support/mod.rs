//! What the renderer's examples share: reading their size argument.

/// The `WIDTHxHEIGHT` argument `arg`, 1280×720 when absent; an error
/// naming it when it is not two whole numbers.
pub fn size_arg(arg: Option<&String>) -> Result<(u32, u32), String> {
    match arg {
        None => Ok((1280, 720)),
        Some(size) => size
            .split_once('x')
            .and_then(|(w, h)| Some((w.parse().ok()?, h.parse().ok()?)))
            .ok_or_else(|| format!("size '{size}': expected WIDTHxHEIGHT")),
    }
}
