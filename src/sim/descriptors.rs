//! The three behaviour descriptors of a swarm (docs/MODEL.md §7): how far dogs keep from each
//! other, from the sheep and from the pen, sampled after every step's moves and captures.

use super::geometry::Vec2;
use super::kernels::lanes::{F4, LANES};
use super::kernels::samples::sum_of_roots;
use super::simulator::Simulator;
use super::world::World;
use serde::{Deserialize, Serialize};

/// Descriptors normalised by the scene's practical maxima; an evaluation's are in [0, 1].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Descriptors {
    /// D: mean distance to the nearest other dog.
    pub dog_dog: f64,
    /// S: mean distance to the nearest remaining sheep.
    pub dog_sheep: f64,
    /// P: mean distance to the pen's edge.
    pub dog_pen: f64,
}

impl Descriptors {
    pub fn clipped(self) -> Self {
        Descriptors {
            dog_dog: self.dog_dog.clamp(0.0, 1.0),
            dog_sheep: self.dog_sheep.clamp(0.0, 1.0),
            dog_pen: self.dog_pen.clamp(0.0, 1.0),
        }
    }

    pub fn as_array(self) -> [f64; 3] {
        [self.dog_dog, self.dog_sheep, self.dog_pen]
    }
}

/// One step's sample: each distance in px, averaged over the dogs; `None` where there is
/// nothing to measure (a lone dog, no sheep left).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepSample {
    pub dog_dog: Option<f64>,
    pub dog_sheep: Option<f64>,
    pub dog_pen: f64,
}

impl Simulator {
    /// This step's sample: each distance averaged over the dogs (the nearest-neighbour
    /// distances were measured with the neighbours, after the step's moves and captures).
    #[inline(always)]
    pub fn sample(&self, world: &World) -> StepSample {
        let dogs = &world.dogs.position;
        let near = &world.neighbours;
        let n = dogs.len() as f64;
        StepSample {
            dog_dog: (dogs.len() > 1).then_some(sum_of_roots(&near.nearest_dog) / n),
            dog_sheep: (!world.sheep.is_empty()).then_some(sum_of_roots(&near.nearest_sheep) / n),
            dog_pen: self.pen_edge_distance_sum(dogs) / n,
        }
    }
}

impl Simulator {
    /// Σ `pen_edge_distance` over the dogs at `dogs`, in order, from −0 as `Iterator::sum`
    /// adds.
    #[inline(always)]
    pub(crate) fn pen_edge_distance_sum(&self, dogs: &[Vec2]) -> f64 {
        let c = self.pen_centre;
        let mut pen = -0.0;
        for group in dogs.chunks(LANES) {
            let at = |l: usize| group[l.min(group.len() - 1)];
            let edge = self.pen_edge_distances(
                F4::from_fn(|l| at(l).x - c.x),
                F4::from_fn(|l| at(l).y - c.y),
            );
            for &e in &edge.0[..group.len()] {
                pen += e;
            }
        }
        pen
    }
}

/// Means of the step samples over a trial. A descriptor with no sample is 0.
#[derive(Clone, Debug, Default)]
pub struct DescriptorMeans {
    sums: [f64; 3],
    counts: [u32; 3],
}

impl DescriptorMeans {
    #[inline(always)]
    pub fn add(&mut self, s: StepSample) {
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

    /// The means, divided by the scene's practical maxima (not clipped: that is done once
    /// an evaluation has averaged its trials).
    pub fn normalised(&self, sim: &Simulator) -> Descriptors {
        let m = &sim.scene.descriptors;
        let mean = |k: usize| {
            if self.counts[k] == 0 {
                0.0
            } else {
                self.sums[k] / self.counts[k] as f64
            }
        };
        Descriptors {
            dog_dog: mean(0) / m.dog_dog_max,
            dog_sheep: mean(1) / m.dog_sheep_max,
            dog_pen: mean(2) / m.dog_pen_max,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::geometry::Vec2;
    use crate::sim::test_support::{easy_scene, world_with};

    #[test]
    fn known_distances_give_the_expected_sample() {
        let sim = Simulator::new(&easy_scene());
        // Dogs 30 px apart on the line y = 300, 150 and 120 px left of the pen centre (50
        // and 20 px from its edge); one sheep 40 px above the first dog.
        let world = world_with(
            &sim,
            &[
                (Vec2::new(150.0, 300.0), 0.0),
                (Vec2::new(180.0, 300.0), 0.0),
            ],
            &[(Vec2::new(150.0, 260.0), 0.0)],
        );
        let s = sim.sample(&world);
        assert_eq!(s.dog_dog, Some(30.0));
        assert_eq!(s.dog_sheep, Some((40.0 + 50.0) / 2.0));
        assert_eq!(s.dog_pen, (50.0 + 20.0) / 2.0);
    }

    #[test]
    fn steps_without_sheep_are_not_sampled_for_dog_sheep() {
        let sim = Simulator::new(&easy_scene());
        let with = world_with(
            &sim,
            &[(Vec2::new(150.0, 300.0), 0.0)],
            &[(Vec2::new(150.0, 260.0), 0.0)],
        );
        let without = world_with(&sim, &[(Vec2::new(150.0, 300.0), 0.0)], &[]);
        let mut means = DescriptorMeans::default();
        means.add(sim.sample(&with));
        means.add(sim.sample(&without));
        let d = means.normalised(&sim);
        assert!((d.dog_sheep - 40.0 / 339.41).abs() < 1e-12);
        assert!((d.dog_pen - 50.0 / 259.41).abs() < 1e-12);
        assert_eq!(d.dog_dog, 0.0, "a lone dog has no dog-dog distance");
    }

    #[test]
    fn clipping_keeps_descriptors_in_the_unit_interval() {
        let d = Descriptors {
            dog_dog: 1.3,
            dog_sheep: -0.1,
            dog_pen: 0.5,
        }
        .clipped();
        assert_eq!(d.as_array(), [1.0, 0.0, 0.5]);
    }

    #[test]
    fn the_pen_distances_summed_in_lanes_are_the_plain_sum_to_the_last_bit() {
        let sim = Simulator::new(&easy_scene());
        let mut rng = crate::sim::rng::Rng::new(17);
        for n in [1, 3, 4, 5, 20] {
            let dogs: Vec<Vec2> = (0..n)
                .map(|_| Vec2::new(rng.uniform(2.5, 597.5), rng.uniform(2.5, 597.5)))
                .collect();
            let plain = dogs.iter().fold(-0.0, |s, &p| s + sim.pen_edge_distance(p));
            assert_eq!(
                sim.pen_edge_distance_sum(&dogs).to_bits(),
                plain.to_bits(),
                "{n}"
            );
        }
    }
}
