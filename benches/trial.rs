//! Throughput of the simulation: one full trial of each scene, driven by the benchmark
//! controller (`cargo bench`). `sheepdog bench` measures the same over many threads.

use criterion::{Criterion, criterion_group, criterion_main};
use sheepdog::evo::throughput::benchmark_weights;
use sheepdog::experiment::load_scene;
use sheepdog::sim::network::Network;
use sheepdog::sim::{Simulator, Team};
use std::hint::black_box;
use std::path::Path;

fn trials(c: &mut Criterion) {
    let weights = benchmark_weights();
    for name in ["easy", "medium", "difficult"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenes/{name}.ron"));
        let sim = Simulator::new(&load_scene(&path).expect("the shipped scenes are valid"));
        let mut seed = 0u64;
        c.bench_function(&format!("trial/{name}"), |b| {
            b.iter(|| {
                seed += 1;
                black_box(sim.run_trial(Team::Homogeneous(&weights), seed))
            })
        });
    }
}

fn network(c: &mut Criterion) {
    let net = Network::new(&benchmark_weights());
    let inputs = [1.0, 0.3, -0.2, 0.0, 0.0, 0.7, 0.1, 0.4, -0.5];
    c.bench_function("network/forward", |b| {
        b.iter(|| black_box(&net).forward(black_box(&inputs)))
    });
    // Two dogs' networks at once, as `Simulator::step` runs them: compare with twice the
    // single pass.
    let other = [1.0, -0.6, 0.4, 0.2, -0.1, 0.0, 0.0, 0.9, 0.3];
    c.bench_function("network/forward_pair", |b| {
        b.iter(|| Network::forward_pair([black_box(&net); 2], [black_box(&inputs), &other]))
    });
}

criterion_group!(benches, trials, network);
criterion_main!(benches);
