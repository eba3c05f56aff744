//! Who is near whom: every pair of agents measured once per step, after the moves, and
//! kept for the sensors of the next step and for the descriptors of this one.
//!
//! Every sensor of the model only reacts to agents within a short reach, so each agent
//! keeps the list of those within the largest reach any of its sensors has, in index order.
//! The reference model (`sim::reference`) measures every pair instead; the differential
//! tests run scenes whose radars and radii differ from the shipped ones, so a reach that
//! fell short of what a sensor can see would show there.

use super::vec2::Vec2;

/// Another agent near this one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Neighbour {
    /// Its index among the dogs or the remaining sheep.
    pub index: u32,
    /// From this agent's centre to the other's.
    pub offset: Vec2,
    pub distance_squared: f64,
}

/// The largest centre distances at which each kind of agent can react to each other kind
/// (the model says what they are: `Simulator::new`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reach {
    /// A dog's radar, for dogs and sheep alike.
    pub dog: f64,
    /// A sheep's reaction to dogs.
    pub sheep_to_dog: f64,
    /// A sheep's reaction to other sheep (avoidance or flocking).
    pub sheep_to_sheep: f64,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Neighbours {
    pub dogs_near_dog: Vec<Vec<Neighbour>>,
    pub sheep_near_dog: Vec<Vec<Neighbour>>,
    pub dogs_near_sheep: Vec<Vec<Neighbour>>,
    pub sheep_near_sheep: Vec<Vec<Neighbour>>,
    /// For each dog, the squared distance to the nearest other dog (∞ when alone).
    pub nearest_dog: Vec<f64>,
    /// For each dog, the squared distance to the nearest sheep (∞ when none is left).
    pub nearest_sheep: Vec<f64>,
}

impl Neighbours {
    /// Measures every pair once. The pair loops are the hot path of the step, so they are
    /// written as slice iterators (no bounds checks) with a NaN-free `min`; most pairs are
    /// far apart, so the branch that files the near ones is well predicted.
    #[inline(always)]
    pub fn update(&mut self, dogs: &[Vec2], sheep: &[Vec2], reach: &Reach) {
        let dog2 = reach.dog * reach.dog;
        let sheep_dog2 = reach.sheep_to_dog * reach.sheep_to_dog;
        let either2 = dog2.max(sheep_dog2);
        let sheep2 = reach.sheep_to_sheep * reach.sheep_to_sheep;
        let Neighbours {
            dogs_near_dog,
            sheep_near_dog,
            dogs_near_sheep,
            sheep_near_sheep,
            nearest_dog,
            nearest_sheep,
        } = self;
        reset(dogs_near_dog, dogs.len());
        reset(sheep_near_dog, dogs.len());
        reset(dogs_near_sheep, sheep.len());
        reset(sheep_near_sheep, sheep.len());
        nearest_dog.clear();
        nearest_dog.resize(dogs.len(), f64::INFINITY);
        nearest_sheep.clear();
        nearest_sheep.resize(dogs.len(), f64::INFINITY);

        for (i, &p) in dogs.iter().enumerate() {
            // The dogs after this one: each pair once, for both ends.
            let (mine, theirs) = nearest_dog[i..].split_first_mut().expect("dog i exists");
            let mut nearest = *mine;
            for (n, (&q, theirs)) in dogs[i + 1..].iter().zip(theirs).enumerate() {
                let k = i + 1 + n;
                let offset = q - p;
                let d2 = offset.length_squared();
                nearest = min(nearest, d2);
                *theirs = min(*theirs, d2);
                if d2 <= dog2 {
                    dogs_near_dog[i].push(neighbour(k, offset, d2));
                    dogs_near_dog[k].push(neighbour(i, offset * -1.0, d2));
                }
            }
            *mine = nearest;
            let mut nearest = f64::INFINITY;
            for (j, &q) in sheep.iter().enumerate() {
                let offset = q - p;
                let d2 = offset.length_squared();
                nearest = min(nearest, d2);
                if d2 <= either2 {
                    if d2 <= dog2 {
                        sheep_near_dog[i].push(neighbour(j, offset, d2));
                    }
                    if d2 <= sheep_dog2 {
                        dogs_near_sheep[j].push(neighbour(i, offset * -1.0, d2));
                    }
                }
            }
            nearest_sheep[i] = nearest;
        }
        for (j, &p) in sheep.iter().enumerate() {
            for (n, &q) in sheep[j + 1..].iter().enumerate() {
                let k = j + 1 + n;
                let offset = q - p;
                let d2 = offset.length_squared();
                if d2 <= sheep2 {
                    sheep_near_sheep[j].push(neighbour(k, offset, d2));
                    sheep_near_sheep[k].push(neighbour(j, offset * -1.0, d2));
                }
            }
        }
        // Lists of later agents received their earlier neighbours first, so every list is
        // already in index order.
    }
}

/// The smaller of two distances (neither is NaN), in one instruction where `f64::min`
/// needs several to handle NaN.
fn min(a: f64, b: f64) -> f64 {
    if b < a { b } else { a }
}

fn neighbour(index: usize, offset: Vec2, distance_squared: f64) -> Neighbour {
    Neighbour {
        index: index as u32,
        offset,
        distance_squared,
    }
}

fn reset(lists: &mut Vec<Vec<Neighbour>>, n: usize) {
    lists.resize_with(n, Vec::new);
    lists.iter_mut().for_each(Vec::clear);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_hold_exactly_the_agents_within_reach_in_index_order() {
        let dogs = [
            Vec2::new(0.0, 0.0),
            Vec2::new(10.0, 0.0),
            Vec2::new(200.0, 0.0),
            Vec2::new(5.0, 5.0),
        ];
        let sheep = [
            Vec2::new(0.0, 40.0),
            Vec2::new(0.0, 60.0),
            Vec2::new(0.0, 65.0),
        ];
        let reach = Reach {
            dog: 50.0,
            sheep_to_dog: 45.0,
            sheep_to_sheep: 10.0,
        };
        let mut n = Neighbours::default();
        n.update(&dogs, &sheep, &reach);
        let idx = |l: &Vec<Neighbour>| l.iter().map(|n| n.index).collect::<Vec<_>>();
        assert_eq!(idx(&n.dogs_near_dog[0]), vec![1, 3]);
        assert_eq!(idx(&n.dogs_near_dog[3]), vec![0, 1]);
        assert!(n.dogs_near_dog[2].is_empty());
        assert_eq!(idx(&n.sheep_near_dog[0]), vec![0]);
        assert_eq!(
            idx(&n.dogs_near_sheep[0]),
            vec![0, 1, 3],
            "41.2 px from dog 1: within 45"
        );
        assert_eq!(idx(&n.sheep_near_sheep[1]), vec![2]);
        assert_eq!(n.dogs_near_dog[1][0].offset, Vec2::new(-10.0, 0.0));
        assert_eq!(n.nearest_dog[2], 190.0 * 190.0);
        assert_eq!(n.nearest_sheep[2], 200.0 * 200.0 + 40.0 * 40.0);
    }

    #[test]
    fn lists_are_every_pair_within_reach_as_a_scan_of_all_pairs_finds_them() {
        let mut rng = crate::sim::rng::Rng::new(23);
        for round in 0..200 {
            let (n_dogs, n_sheep) = (1 + rng.below(12) as usize, rng.below(15) as usize);
            let place = |rng: &mut crate::sim::rng::Rng| {
                Vec2::new(rng.uniform(0.0, 300.0), rng.uniform(0.0, 300.0))
            };
            let dogs: Vec<Vec2> = (0..n_dogs).map(|_| place(&mut rng)).collect();
            let sheep: Vec<Vec2> = (0..n_sheep).map(|_| place(&mut rng)).collect();
            let reach = Reach {
                dog: rng.uniform(10.0, 200.0),
                sheep_to_dog: rng.uniform(10.0, 200.0),
                sheep_to_sheep: rng.uniform(10.0, 200.0),
            };
            let mut n = Neighbours::default();
            n.update(&dogs, &sheep, &reach);
            // The plain twin: every pair, in index order.
            let within = |from: Vec2, to: &[Vec2], skip: Option<usize>, r: f64| -> Vec<u32> {
                (0..to.len())
                    .filter(|&k| Some(k) != skip && (to[k] - from).length_squared() <= r * r)
                    .map(|k| k as u32)
                    .collect()
            };
            let idx = |l: &Vec<Neighbour>| l.iter().map(|n| n.index).collect::<Vec<_>>();
            for (i, &p) in dogs.iter().enumerate() {
                assert_eq!(
                    idx(&n.dogs_near_dog[i]),
                    within(p, &dogs, Some(i), reach.dog),
                    "{round}"
                );
                assert_eq!(
                    idx(&n.sheep_near_dog[i]),
                    within(p, &sheep, None, reach.dog),
                    "{round}"
                );
                let nearest = |to: &[Vec2], skip: Option<usize>| {
                    (0..to.len())
                        .filter(|&k| Some(k) != skip)
                        .map(|k| (to[k] - p).length_squared())
                        .fold(f64::INFINITY, f64::min)
                };
                assert_eq!(n.nearest_dog[i], nearest(&dogs, Some(i)), "{round}");
                assert_eq!(n.nearest_sheep[i], nearest(&sheep, None), "{round}");
                for m in &n.dogs_near_dog[i] {
                    assert_eq!(m.offset, dogs[m.index as usize] - p);
                }
            }
            for (j, &p) in sheep.iter().enumerate() {
                let to_dogs = within(p, &dogs, None, reach.sheep_to_dog);
                assert_eq!(idx(&n.dogs_near_sheep[j]), to_dogs, "{round}");
                let to_sheep = within(p, &sheep, Some(j), reach.sheep_to_sheep);
                assert_eq!(idx(&n.sheep_near_sheep[j]), to_sheep, "{round}");
            }
        }
    }
}
