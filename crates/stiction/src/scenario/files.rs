//! Files read with a size cap: a text file (experiment, chart, study, fit) as UTF-8, any file
//! as bytes.

use super::error::SpecError;

/// Read a text file; non-UTF-8 (binary) content is refused with a message.
pub fn read_text(path: &std::path::Path) -> Result<String, SpecError> {
    let bytes = read_capped(path, MAX_TEXT_BYTES, "an experiment, study or fit file")?;
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        SpecError::at("", format!("{} is not UTF-8 text (byte {at}): not an experiment file", path.display()))
    })
}

/// Largest experiment, chart, study or fit file read [bytes]: 16 MiB. Measured signals belong
/// in data files (`input.type = "data"`, `[data]` of a fit), not in TOML.
pub const MAX_TEXT_BYTES: u64 = 16 << 20;

/// Read at most `cap` bytes of `path`; a longer file (or `/dev/zero`) is refused with its size
/// limit instead of being read to the end.
pub fn read_capped(path: &std::path::Path, cap: u64, what: &str) -> Result<Vec<u8>, SpecError> {
    use std::io::Read;
    let cannot = |e: std::io::Error| SpecError::at("", format!("cannot read {}: {e}", path.display()));
    let file = std::fs::File::open(path).map_err(cannot)?;
    let mut bytes = Vec::new();
    file.take(cap + 1).read_to_end(&mut bytes).map_err(cannot)?;
    if bytes.len() as u64 > cap {
        return Err(SpecError::at(
            "",
            format!("{} is larger than {} MiB, the limit for {what}", path.display(), cap >> 20),
        ));
    }
    Ok(bytes)
}
