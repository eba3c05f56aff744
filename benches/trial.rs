//! Throughput of the simulation: one full trial of each scene, driven by the benchmark
//! controller, the parts of a step, and the neighbour update as the swarm grows
//! (`cargo bench`). `sheepdog bench` measures trials over many threads.

use criterion::{Criterion, criterion_group, criterion_main};
use sheepdog::evo::throughput::benchmark_weights;
use sheepdog::experiment::load_scene;
use sheepdog::sim::kernels::lanes::{F4, LANES};
use sheepdog::sim::kernels::neighbours::Neighbours;
use sheepdog::sim::kernels::single_lanes::SINGLE_LANES;
use sheepdog::sim::network::Network;
use sheepdog::sim::network::{InputLanes, NetworkLanes};
use sheepdog::sim::perturbation::{
    Change, Perturbation, PerturbationState, PerturbedScene, TimedChange,
};
use sheepdog::sim::rng::derive_seed;
use sheepdog::sim::step::StepBuffers;
use sheepdog::sim::team::Controllers;
use sheepdog::sim::{Simulator, Team, World};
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

/// The parts of a step, each over the same 200 states of four easy trials: every dog's
/// reading, every sheep's turn, the neighbour update and whole steps, unperturbed and
/// under sensor noise (σ 0.1: what noise costs a step is the difference). Per state, so
/// that the parts add up to about a step. The parts run in the plain build; whole steps
/// run as the evaluator runs them, in the AVX2 build where the processor has it, so they
/// can come out shorter than the parts' sum.
fn step_parts(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/easy.ron");
    let sim = Simulator::new(&load_scene(&path).expect("the shipped scenes are valid"));
    let weights = benchmark_weights();
    let controllers = Controllers::new(Team::Homogeneous(&weights));
    let mut buffers = StepBuffers::default();
    let states = states_of(&sim, &controllers, 4, 16);
    let mut group = c.benchmark_group("step_parts");
    group.throughput(criterion::Throughput::Elements(states.len() as u64));
    group.bench_function("dog_readings", |b| {
        b.iter(|| {
            for w in &states {
                (0..w.dogs.len()).for_each(|i| {
                    black_box(sim.dog_reading(w, i));
                });
            }
        })
    });
    group.bench_function("dog_inputs", |b| {
        b.iter(|| {
            for w in &states {
                (0..w.dogs.len()).for_each(|i| {
                    black_box(sim.dog_inputs(w, i));
                });
            }
        })
    });
    group.bench_function("sheep_turns", |b| {
        b.iter(|| {
            for w in &states {
                (0..w.sheep.len()).for_each(|j| {
                    black_box(sim.sheep_turn(w, j));
                });
            }
        })
    });
    let mut scratch = states.clone();
    group.bench_function("neighbours", |b| {
        b.iter(|| scratch.iter_mut().for_each(|w| sim.update_neighbours(w)))
    });
    group.bench_function("step", |b| {
        b.iter(|| {
            for (w, state) in scratch.iter_mut().zip(&states) {
                w.clone_from(state);
                sim.step(w, &controllers, &mut buffers);
            }
        })
    });
    let noise = Perturbation {
        name: "noise-0.1".into(),
        about: String::new(),
        changes: vec![TimedChange {
            from_step: 0,
            change: Change::SensorNoise { sigma: 0.1 },
        }],
    };
    let noisy = PerturbedScene::new(&sim.scene, &noise);
    let mut draws = PerturbationState::new(&noise, 1, &sim.scene);
    group.bench_function("noisy_step", |b| {
        b.iter(|| {
            for (w, state) in scratch.iter_mut().zip(&states) {
                w.clone_from(state);
                noisy
                    .simulator_at(w.step)
                    .altered_step(w, &controllers, &mut buffers, &mut draws);
            }
        })
    });
    group.finish();
}

/// Who is near whom, by every pair and by candidates, in the easy scene made k times as
/// large at the same density (`Scene::scaled`), over the first 200 steps of a trial in
/// turn, as a trial updates them (so that the candidates are kept and made again as they
/// are there): per agent, so that a flat line across k is a cost that grows with the
/// neighbourhood, not the swarm.
fn neighbours(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/easy.ron");
    let easy = load_scene(&path).expect("the shipped scenes are valid");
    let weights = benchmark_weights();
    let controllers = Controllers::new(Team::Homogeneous(&weights));
    let mut group = c.benchmark_group("neighbours");
    for k in [1, 2, 4, 8] {
        let sim = Simulator::new(&easy.scaled(k));
        let mut buffers = StepBuffers::default();
        let mut world = sim.new_world(derive_seed(2, &[0]));
        let mut steps = Vec::new();
        for _ in 0..200 {
            sim.step(&mut world, &controllers, &mut buffers);
            steps.push((world.dogs.position.clone(), world.sheep.position.clone()));
        }
        let agents: usize = steps.iter().map(|(d, s)| d.len() + s.len()).sum();
        group.throughput(criterion::Throughput::Elements(agents as u64));
        let mut near = Neighbours::default();
        group.bench_function(format!("pairs/x{k}"), |b| {
            b.iter(|| {
                for (dogs, sheep) in &steps {
                    near.update_by_pairs(dogs, sheep, &sim.reach);
                }
            })
        });
        group.bench_function(format!("candidates/x{k}"), |b| {
            b.iter(|| {
                for (dogs, sheep) in &steps {
                    near.update_by_candidates(dogs, sheep, &sim.reach);
                }
            })
        });
    }
    group.finish();
}

/// The states of the first `trials` trials of `controllers`, every `every` steps.
fn states_of(sim: &Simulator, controllers: &Controllers, trials: u64, every: u32) -> Vec<World> {
    let mut buffers = StepBuffers::default();
    let mut states = Vec::new();
    for trial in 0..trials {
        let mut world = sim.new_world(derive_seed(2, &[trial]));
        for step in 0..sim.scene.steps_per_trial {
            sim.step(&mut world, controllers, &mut buffers);
            if step % every == 0 {
                states.push(world.clone());
            }
        }
    }
    states
}

fn network(c: &mut Criterion) {
    let net = Network::new(&benchmark_weights());
    let inputs = [1.0, 0.3, -0.2, 0.0, 0.0, 0.7, 0.1, 0.4, -0.5];
    c.bench_function("network/forward", |b| {
        b.iter(|| black_box(&net).forward(black_box(&inputs)))
    });
    // Eight dogs' networks at once, as `Simulator::step` runs them: compare with eight
    // times the single pass.
    let lanes = NetworkLanes::new([&net; SINGLE_LANES]);
    let dogs = |from: f64| -> InputLanes {
        std::array::from_fn(|i| F4::from_fn(|l| inputs[i] * (1.0 - 0.1 * (from + l as f64))))
    };
    let (low, high) = (dogs(0.0), dogs(LANES as f64));
    c.bench_function("network/lanes", |b| {
        b.iter(|| black_box(&lanes).forward(black_box(&low), black_box(&high)))
    });
}

criterion_group!(benches, trials, step_parts, neighbours, network);
criterion_main!(benches);
