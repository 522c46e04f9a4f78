//! Inputs kept from fuzzing the map loader (`fuzz/`, target map_loader):
//! each loads or fails with an error, never a panic.

#[test]
fn fuzz_corpus_maps_load_or_fail_cleanly() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/cases/map_loader");
    let mut cases = 0;
    for entry in std::fs::read_dir(&dir).expect("fuzz/cases/map_loader") {
        let data = std::fs::read(entry.unwrap().path()).unwrap();
        // As the fuzz target splits it: YAML, a NUL, the image.
        let split = data.iter().position(|&b| b == 0).unwrap_or(data.len());
        let yaml = String::from_utf8_lossy(&data[..split]);
        let image = data.get(split + 1..).unwrap_or(&[]);
        if let Err(e) = slither_plan::map_from_bytes(std::path::Path::new("case.yaml"), &yaml, image) {
            assert!(!e.to_string().is_empty());
        }
        cases += 1;
    }
    assert!(cases >= 5, "only {cases} cases in {}", dir.display());
}
