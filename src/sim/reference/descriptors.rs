//! The behaviour descriptors of docs/MODEL.md §7, the plain way: each step's distances
//! measured between every pair, and their means over a trial.

use super::geometry::pen_edge_distance;
use super::world::{World, positions, positions_but};
use crate::sim::geometry::Vec2;
use crate::sim::{Descriptors, Scene};

/// One step's behaviour sample (§7), each distance in px averaged over the dogs: to the
/// nearest other dog (none for a lone dog), to the nearest remaining sheep (none when
/// every sheep is captured), to the pen's edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub dog_dog: Option<f64>,
    pub dog_sheep: Option<f64>,
    pub dog_pen: f64,
}

pub fn sample(scene: &Scene, world: &World) -> Sample {
    let n = world.dogs.len() as f64;
    let sheep = positions(&world.sheep);
    let nearest =
        |p: Vec2, others: &[Vec2]| (others.iter()).map(|&q| (q - p).length()).reduce(f64::min);
    let mut sums = (0.0, 0.0, 0.0);
    for (i, d) in world.dogs.iter().enumerate() {
        let p = d.position;
        sums.0 += nearest(p, &positions_but(&world.dogs, i)).unwrap_or(0.0);
        sums.1 += nearest(p, &sheep).unwrap_or(0.0);
        sums.2 += pen_edge_distance(scene, p);
    }
    Sample {
        dog_dog: (world.dogs.len() > 1).then_some(sums.0 / n),
        dog_sheep: (!sheep.is_empty()).then_some(sums.1 / n),
        dog_pen: sums.2 / n,
    }
}

/// The sums of a trial's samples, and their means at its end.
#[derive(Default)]
pub(super) struct SampleMeans {
    sums: [f64; 3],
    counts: [u32; 3],
}

impl SampleMeans {
    pub(super) fn add(&mut self, s: Sample) {
        for (k, v) in [s.dog_dog, s.dog_sheep, Some(s.dog_pen)]
            .into_iter()
            .enumerate()
        {
            if let Some(v) = v {
                self.sums[k] += v;
                self.counts[k] += 1;
            }
        }
    }

    pub(super) fn descriptors(&self, scene: &Scene) -> Descriptors {
        let mean = |k: usize| {
            if self.counts[k] == 0 {
                0.0
            } else {
                self.sums[k] / self.counts[k] as f64
            }
        };
        let m = &scene.descriptors;
        Descriptors {
            dog_dog: mean(0) / m.dog_dog_max,
            dog_sheep: mean(1) / m.dog_sheep_max,
            dog_pen: mean(2) / m.dog_pen_max,
        }
    }
}
