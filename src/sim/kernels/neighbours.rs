//! Who is near whom: every agent's neighbours measured once per step, after the moves, and
//! kept for the sensors of the next step and for the descriptors of this one.
//!
//! Every sensor of the model only reacts to agents within a short reach, so each agent
//! keeps the list of those within the largest reach any of its sensors has, in index order.
//! A small world measures every pair; a larger one measures each agent against its
//! candidates (`candidates`), the few agents that may be within reach, kept between steps,
//! so that an agent costs what its neighbourhood holds. Both give the same lists to
//! the bit: each pair measured once, from its earlier agent (the offset q − p, negated for
//! the later agent, and the squared distance), in index order. The reference model
//! (`sim::reference`) measures every pair; the differential tests run scenes whose radars
//! and radii differ from the shipped ones, and a crowd of hundreds, so a reach that fell
//! short of what a sensor can see would show there. The file is long because it holds
//! both paths and the tests that hold them to each other and to a scan of every pair.

use super::candidates::{Candidates, Ranges};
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
    /// How much farther the candidates look (`candidates`), so that they serve several
    /// steps: a matter of speed, not of the model.
    pub skin: f64,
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
    /// The cells of the last update: scratch, not state.
    scratch: Scratch,
}

/// From this many agents on, a step measures each agent against its candidates.
pub const BY_CANDIDATES_FROM: usize = 64;

/// What an update needs: the squared reaches.
struct Squared {
    dog: f64,
    sheep_to_dog: f64,
    /// The larger of the two above: a dog–sheep pair kept for either list.
    either: f64,
    sheep_to_sheep: f64,
}

impl Squared {
    fn of(reach: &Reach) -> Squared {
        let dog = reach.dog * reach.dog;
        let sheep_to_dog = reach.sheep_to_dog * reach.sheep_to_dog;
        Squared {
            dog,
            sheep_to_dog,
            either: dog.max(sheep_to_dog),
            sheep_to_sheep: reach.sheep_to_sheep * reach.sheep_to_sheep,
        }
    }
}

impl Neighbours {
    /// Measures who is near whom: by pairs in a small world, by candidates in a larger one.
    #[inline(always)]
    pub fn update(&mut self, dogs: &[Vec2], sheep: &[Vec2], reach: &Reach) {
        if dogs.len() + sheep.len() >= BY_CANDIDATES_FROM {
            self.update_by_candidates(dogs, sheep, reach);
        } else {
            self.update_by_pairs(dogs, sheep, reach);
        }
    }

    /// Empty lists for `dogs` dogs and `sheep` sheep, and every nearest distance ∞.
    #[inline(always)]
    fn begin(&mut self, dogs: usize, sheep: usize) {
        reset(&mut self.dogs_near_dog, dogs);
        reset(&mut self.sheep_near_dog, dogs);
        reset(&mut self.dogs_near_sheep, sheep);
        reset(&mut self.sheep_near_sheep, sheep);
        for nearest in [&mut self.nearest_dog, &mut self.nearest_sheep] {
            nearest.clear();
            nearest.resize(dogs, f64::INFINITY);
        }
    }

    /// Measures every pair once, from its earlier agent. The pair loops are written as
    /// slice iterators (no bounds checks) with a NaN-free `min`; most pairs are far apart,
    /// so the branch that files the near ones is well predicted.
    #[inline(always)]
    pub fn update_by_pairs(&mut self, dogs: &[Vec2], sheep: &[Vec2], reach: &Reach) {
        let r2 = Squared::of(reach);
        self.begin(dogs.len(), sheep.len());
        let Neighbours {
            dogs_near_dog,
            sheep_near_dog,
            dogs_near_sheep,
            sheep_near_sheep,
            nearest_dog,
            nearest_sheep,
            ..
        } = self;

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
                if d2 <= r2.dog {
                    file_both(dogs_near_dog, i, k, offset, d2);
                }
            }
            *mine = nearest;
            let mut nearest = f64::INFINITY;
            for (j, &q) in sheep.iter().enumerate() {
                let offset = q - p;
                let d2 = offset.length_squared();
                nearest = min(nearest, d2);
                if d2 <= r2.either {
                    file_dog_sheep(sheep_near_dog, dogs_near_sheep, i, j, offset, d2, &r2);
                }
            }
            nearest_sheep[i] = nearest;
        }
        for (j, &p) in sheep.iter().enumerate() {
            for (n, &q) in sheep[j + 1..].iter().enumerate() {
                let offset = q - p;
                let d2 = offset.length_squared();
                if d2 <= r2.sheep_to_sheep {
                    file_both(sheep_near_sheep, j, j + 1 + n, offset, d2);
                }
            }
        }
        // Lists of later agents received their earlier neighbours first, so every list is
        // already in index order.
    }

    /// Measures each agent against its candidates (`candidates`), each pair once from its
    /// earlier agent, as `update_by_pairs` does: rows ascending, so every list is filled in
    /// index order. The nearest dog and sheep of a dog are the nearest of its candidates,
    /// or of the agents its candidates say its nearest is among.
    #[inline(never)]
    pub fn update_by_candidates(&mut self, dogs: &[Vec2], sheep: &[Vec2], reach: &Reach) {
        let r2 = Squared::of(reach);
        self.begin(dogs.len(), sheep.len());
        let Neighbours {
            dogs_near_dog,
            sheep_near_dog,
            dogs_near_sheep,
            sheep_near_sheep,
            nearest_dog,
            nearest_sheep,
            scratch,
        } = self;
        let c = &mut scratch.candidates;
        let ranges = Ranges {
            dog_dog: reach.dog,
            dog_sheep: reach.dog.max(reach.sheep_to_dog),
            sheep_sheep: reach.sheep_to_sheep,
        };
        c.refresh(dogs, sheep, ranges, reach.skin);
        for (i, &p) in dogs.iter().enumerate() {
            // The dogs before this one have filed themselves already, and measured
            // themselves against it for its nearest.
            for &k in c.later_dogs.row(i) {
                let k = k as usize;
                let offset = dogs[k] - p;
                let d2 = offset.length_squared();
                nearest_dog[i] = min(nearest_dog[i], d2);
                nearest_dog[k] = min(nearest_dog[k], d2);
                if d2 <= r2.dog {
                    file_both(dogs_near_dog, i, k, offset, d2);
                }
            }
            let mut near = f64::INFINITY;
            for &j in c.sheep_of_dog.row(i) {
                let j = j as usize;
                let offset = sheep[j] - p;
                let d2 = offset.length_squared();
                near = min(near, d2);
                if d2 <= r2.either {
                    file_dog_sheep(sheep_near_dog, dogs_near_sheep, i, j, offset, d2, &r2);
                }
            }
            if c.nearest_sheep.apart[i] {
                near = nearest_among(c.nearest_sheep.among.row(i), sheep, p);
            }
            nearest_sheep[i] = near;
        }
        for (i, &p) in dogs.iter().enumerate() {
            if c.nearest_dog.apart[i] {
                nearest_dog[i] = nearest_among(c.nearest_dog.among.row(i), dogs, p);
            }
        }
        for (j, &p) in sheep.iter().enumerate() {
            for &k in c.later_sheep.row(j) {
                let k = k as usize;
                let offset = sheep[k] - p;
                let d2 = offset.length_squared();
                if d2 <= r2.sheep_to_sheep {
                    file_both(sheep_near_sheep, j, k, offset, d2);
                }
            }
        }
    }
}

/// The squared distance from `p` to the nearest of `points[k]` for k in `among` (∞ for
/// none).
#[inline(always)]
fn nearest_among(among: &[u32], points: &[Vec2], p: Vec2) -> f64 {
    let mut best = f64::INFINITY;
    for &k in among {
        best = min(best, (points[k as usize] - p).length_squared());
    }
    best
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

/// Files a near pair of two agents of one kind, measured from the earlier, `a`: each
/// as the other's neighbour.
#[inline(always)]
fn file_both(lists: &mut [Vec<Neighbour>], a: usize, b: usize, offset: Vec2, d2: f64) {
    lists[a].push(neighbour(b, offset, d2));
    lists[b].push(neighbour(a, offset * -1.0, d2));
}

/// Files dog `i` and sheep `j`, measured from the dog and within either reach: the
/// sheep as the dog's neighbour within a dog's reach, the dog as the sheep's within a
/// sheep's reach of dogs.
#[inline(always)]
fn file_dog_sheep(
    sheep_near_dog: &mut [Vec<Neighbour>],
    dogs_near_sheep: &mut [Vec<Neighbour>],
    i: usize,
    j: usize,
    offset: Vec2,
    d2: f64,
    r2: &Squared,
) {
    if d2 <= r2.dog {
        sheep_near_dog[i].push(neighbour(j, offset, d2));
    }
    if d2 <= r2.sheep_to_dog {
        dogs_near_sheep[j].push(neighbour(i, offset * -1.0, d2));
    }
}

fn reset(lists: &mut Vec<Vec<Neighbour>>, n: usize) {
    lists.resize_with(n, Vec::new);
    lists.iter_mut().for_each(Vec::clear);
}

/// The candidates of the last update, kept only to save work: neighbours with the same
/// lists are equal, and print alike, whatever their scratch holds, and a copy starts with
/// none.
#[derive(Default)]
struct Scratch {
    candidates: Candidates,
}

impl Clone for Scratch {
    fn clone(&self) -> Self {
        Scratch::default()
    }
}

impl PartialEq for Scratch {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl std::fmt::Debug for Scratch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("Scratch")
    }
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
            skin: 0.0,
        };
        let mut n = Neighbours::default();
        n.update_by_pairs(&dogs, &sheep, &reach);
        let idx = |l: &[Neighbour]| l.iter().map(|n| n.index).collect::<Vec<_>>();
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
    fn candidates_give_the_lists_of_every_pair_to_the_bit_as_agents_move() {
        let mut rng = crate::sim::rng::Rng::new(41);
        for round in 0..300 {
            // Up to 150 of each, so that the far search uses its cells as well as its scan,
            // and the candidates are made by pairs and by cells.
            let (n_dogs, n_sheep) = (rng.below(150) as usize, rng.below(150) as usize);
            let side = rng.uniform(50.0, 1500.0);
            // A quarter of the agents on lattice lines or against a wall, as clamped
            // agents are: equal coordinates give offsets of +0 one way and −0 the other.
            let place = |rng: &mut crate::sim::rng::Rng| {
                let mut at = || match rng.below(8) {
                    0 => 2.5,
                    1 => (rng.below(6) as f64) * 10.0,
                    _ => rng.uniform(0.0, side),
                };
                Vec2::new(at(), at())
            };
            let mut dogs: Vec<Vec2> = (0..n_dogs).map(|_| place(&mut rng)).collect();
            let mut sheep: Vec<Vec2> = (0..n_sheep).map(|_| place(&mut rng)).collect();
            let reach = Reach {
                dog: rng.uniform(1.0, 200.0),
                sheep_to_dog: rng.uniform(1.0, 200.0),
                sheep_to_sheep: rng.uniform(1.0, 200.0),
                skin: rng.uniform(0.0, 40.0),
            };
            let mut kept = Neighbours::default();
            // Used scratch first: the lists of another world.
            kept.update_by_candidates(&sheep, &dogs, &reach);
            // Steps: every agent a little way, now and then one far or a sheep gone.
            for step in 0..6 {
                let mut pairs = Neighbours::default();
                pairs.update_by_pairs(&dogs, &sheep, &reach);
                kept.update_by_candidates(&dogs, &sheep, &reach);
                // Debug prints every f64 exactly, −0 apart from 0.
                assert_eq!(format!("{kept:?}"), format!("{pairs:?}"), "{round} {step}");
                let mut nudge = |p: &mut Vec2| {
                    let a = rng.uniform(-1.0, 1.0) * reach.skin * 0.3;
                    let b = rng.uniform(-1.0, 1.0) * reach.skin * 0.3;
                    *p += Vec2::new(a, b);
                };
                dogs.iter_mut().for_each(&mut nudge);
                sheep.iter_mut().for_each(&mut nudge);
                match rng.below(4) {
                    0 if !dogs.is_empty() => dogs[0] = place(&mut rng),
                    1 if !sheep.is_empty() => {
                        sheep.remove(rng.below(sheep.len() as u64) as usize);
                    }
                    _ => {}
                }
            }
        }
    }

    /// The rule every list keeps, bit for bit: a pair is measured from its earlier agent
    /// (a dog before a sheep), its offset negated for the later one, and its squared
    /// distance as measured. `later(k)`: whether neighbour k comes after this agent.
    fn measured_from_the_earlier(
        list: &[Neighbour],
        p: Vec2,
        others: &[Vec2],
        later: impl Fn(usize) -> bool,
    ) {
        for m in list {
            let q = others[m.index as usize];
            let (offset, d2) = if later(m.index as usize) {
                ((q - p), (q - p).length_squared())
            } else {
                ((p - q) * -1.0, (p - q).length_squared())
            };
            let bits = |v: Vec2| (v.x.to_bits(), v.y.to_bits());
            assert_eq!(bits(m.offset), bits(offset), "{m:?}");
            assert_eq!(m.distance_squared.to_bits(), d2.to_bits(), "{m:?}");
        }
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
                skin: 0.0,
            };
            let mut n = Neighbours::default();
            n.update_by_pairs(&dogs, &sheep, &reach);
            // The plain twin: every pair, in index order.
            let within = |from: Vec2, to: &[Vec2], skip: Option<usize>, r: f64| -> Vec<u32> {
                (0..to.len())
                    .filter(|&k| Some(k) != skip && (to[k] - from).length_squared() <= r * r)
                    .map(|k| k as u32)
                    .collect()
            };
            let idx = |l: &[Neighbour]| l.iter().map(|n| n.index).collect::<Vec<_>>();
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
                measured_from_the_earlier(&n.dogs_near_dog[i], p, &dogs, |k| k > i);
                measured_from_the_earlier(&n.sheep_near_dog[i], p, &sheep, |_| true);
            }
            for (j, &p) in sheep.iter().enumerate() {
                let to_dogs = within(p, &dogs, None, reach.sheep_to_dog);
                assert_eq!(idx(&n.dogs_near_sheep[j]), to_dogs, "{round}");
                let to_sheep = within(p, &sheep, Some(j), reach.sheep_to_sheep);
                assert_eq!(idx(&n.sheep_near_sheep[j]), to_sheep, "{round}");
                measured_from_the_earlier(&n.dogs_near_sheep[j], p, &dogs, |_| false);
                measured_from_the_earlier(&n.sheep_near_sheep[j], p, &sheep, |k| k > j);
            }
        }
    }
}
