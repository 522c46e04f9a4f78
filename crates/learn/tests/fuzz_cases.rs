//! Inputs kept from fuzzing the policy loader (`fuzz/`, target
//! policy_loader): each loads (and acts) or fails with an error.

#[test]
fn fuzz_corpus_policies_load_or_fail_cleanly() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/cases/policy_loader");
    let mut cases = 0;
    for entry in std::fs::read_dir(&dir).expect("fuzz/cases/policy_loader") {
        let data = std::fs::read(entry.unwrap().path()).unwrap();
        match slither_learn::checkpoint::Policy::from_bytes(&data, "case") {
            Ok(p) => assert_eq!(p.act(&vec![0.5; p.obs_dim()]).len(), p.act_dim()),
            Err(e) => assert!(!e.to_string().is_empty()),
        }
        cases += 1;
    }
    assert!(cases >= 5, "only {cases} cases in {}", dir.display());
}
