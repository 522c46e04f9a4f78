//! The policy loader on arbitrary bytes: errors, never panics; a policy it
//! accepts can act.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(p) = slither_learn::checkpoint::Policy::from_bytes(data, "fuzz") {
        let obs = vec![0.5f32; p.obs_dim()];
        let _ = p.act(&obs);
    }
});
