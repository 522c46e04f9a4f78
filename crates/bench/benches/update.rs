//! One learner update, batch 256, one thread: TD3 with 128-128 networks
//! (the shipped recipe's) and DDPG with the paper's (actor 512-256-128,
//! critic 512-512-256), on `slither_learn::bench::filler_replay`.

use criterion::{Criterion, criterion_group, criterion_main};
use slither_learn::bench::filler_replay;
use slither_learn::{Agent, AgentConfig};

fn update(c: &mut Criterion) {
    let (obs_dim, act_dim) = (slither_task::OBS_DIM, slither_gait::ACTION_DIM);
    let replay = filler_replay(obs_dim, act_dim);
    for (name, cfg) in [("update/td3-128-128", AgentConfig::default()), ("update/ddpg-paper", AgentConfig::paper())] {
        let mut agent = Agent::new(obs_dim, act_dim, cfg, 1).expect("the config is valid");
        c.bench_function(name, |b| b.iter(|| agent.update(&replay)));
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = update
}
criterion_main!(benches);
