//! The map loader on arbitrary YAML + image bytes: errors, never panics.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // First line-break-separated chunk up to a NUL is the YAML, the rest the image.
    let split = data.iter().position(|&b| b == 0).unwrap_or(data.len());
    let yaml = String::from_utf8_lossy(&data[..split]);
    let image = data.get(split + 1..).unwrap_or(&[]);
    let _ = slither_plan::map_from_bytes(std::path::Path::new("fuzz.yaml"), &yaml, image);
});
