//! # slither-bench — criterion benchmarks of the three costs everything else is made of
//!
//! - `step`: one physics step of the robot wriggling on flat ground and in
//!   a 20×20 maze (the drive of `slither bench sim`, outside the timing);
//! - `decision`: one decision of the default local task (2 s simulated: 100
//!   CPG ticks, 2,000 physics steps with their PIDs, the observation);
//! - `update`: one learner update, batch 256, TD3 128-128 and the paper's
//!   networks with DDPG (as `slither bench learn`).
//!
//! ```text
//! cargo bench -p slither-bench                   # all three
//! cargo bench -p slither-bench --bench step      # one
//! cargo bench -p slither-bench -- --save-baseline before   # then --baseline before
//! ```
//!
//! `slither bench all --json` prints the same figures as one JSON object,
//! and `slither bench compare --baseline OLD_BINARY` times two binaries in
//! alternation. This crate holds no code: the setups are the libraries'
//! own (`slither_sim::bench`, `slither_learn::bench`,
//! `slither_nav::bench`).
