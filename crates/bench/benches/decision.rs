//! One decision of the default local task: 2 s simulated under a fixed
//! sidewinding action (`slither_nav::bench::DECISION_ACTION`), the episode
//! reset when it is cut.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use slither_learn::Env;
use slither_nav::bench::DECISION_ACTION;
use slither_task::{LocalNavConfig, LocalNavEnv};

fn decision(c: &mut Criterion) {
    let mut env = LocalNavEnv::new(LocalNavConfig::default()).expect("the default task builds");
    env.reset(1);
    let mut episodes = 1;
    c.bench_function("decision", |b| {
        b.iter(|| {
            if env.step(black_box(&DECISION_ACTION)).truncated {
                episodes += 1;
                env.reset(episodes);
            }
        })
    });
}

criterion_group! {
    name = benches;
    // A decision takes milliseconds: fewer samples keep the run near a minute.
    config = Criterion::default().sample_size(20);
    targets = decision
}
criterion_main!(benches);
