//! # slither-learn — MLP, replay, DDPG/TD3 over a generic env trait (issue 5).
