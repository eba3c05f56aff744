//! Variation and selection with DEAP's semantics (docs/MODEL.md §9): tournament selection,
//! two-point crossover on consecutive pairs, per-gene mutation, combined as `varAnd`.
//! Operators only vary: they know nothing of fitness beyond what they are handed.

use super::genome::Genome;
use crate::sim::rng::Rng;

/// Picks `count` indices into `fitness`, each the fittest of `size` aspirants drawn with
/// replacement; the first drawn wins a tie (as Python's `max`).
pub fn tournament(rng: &mut Rng, fitness: &[f64], count: usize, size: usize) -> Vec<usize> {
    let n = fitness.len() as u64;
    (0..count)
        .map(|_| {
            let mut best = rng.below(n) as usize;
            for _ in 1..size {
                let a = rng.below(n) as usize;
                if fitness[a] > fitness[best] {
                    best = a;
                }
            }
            best
        })
        .collect()
}

/// Cut points 1 ≤ c1 < c2 ≤ n, drawn as DEAP's `cxTwoPoint` draws them.
pub fn cut_points(rng: &mut Rng, n: usize) -> (usize, usize) {
    debug_assert!(n >= 2);
    let c1 = 1 + rng.below(n as u64) as usize;
    let c2 = 1 + rng.below(n as u64 - 1) as usize;
    if c2 >= c1 { (c1, c2 + 1) } else { (c2, c1) }
}

/// Swaps genes [c1, c2) between two genomes of the same length.
pub fn two_point_crossover<T>(rng: &mut Rng, a: &mut [T], b: &mut [T]) {
    let n = a.len().min(b.len());
    if n < 2 {
        return;
    }
    let (c1, c2) = cut_points(rng, n);
    a[c1..c2].swap_with_slice(&mut b[c1..c2]);
}

/// Adds N(0, σ) to each gene with probability `indpb`, then clamps it to [−1, 1].
pub fn gaussian_mutation(rng: &mut Rng, genes: &mut [f64], indpb: f64, sigma: f64) {
    for g in genes {
        if rng.chance(indpb) {
            *g = (*g + sigma * rng.normal()).clamp(-1.0, 1.0);
        }
    }
}

/// Replaces each gene with probability `indpb` by a uniform index in [0, m − 1].
pub fn uniform_index_mutation(rng: &mut Rng, genes: &mut [u32], indpb: f64, m: u32) {
    for g in genes {
        if rng.chance(indpb) {
            *g = rng.below(m as u64) as u32;
        }
    }
}

/// `count` offspring of parents picked from `pool` (genome, fitness) by tournaments of
/// `size`, then varied: the SSGA and MAP-Elites step (docs/MODEL.md §9).
pub fn tournament_offspring(
    rng: &mut Rng,
    pool: &[(&Genome, f64)],
    count: usize,
    size: usize,
    variation: &Variation,
) -> Vec<Genome> {
    let fitness: Vec<f64> = pool.iter().map(|p| p.1).collect();
    let picks = tournament(rng, &fitness, count, size);
    let parents: Vec<&Genome> = picks.iter().map(|&k| pool[k].0).collect();
    vary(rng, &parents, variation).0
}

/// What `vary` may do to an offspring.
#[derive(Clone, Copy, Debug)]
pub struct Variation {
    pub crossover_probability: f64,
    pub mutation_probability: f64,
    pub weight_gene_probability: f64,
    pub weight_sigma: f64,
    pub allocation_gene_probability: f64,
    /// Controllers in the reference archive (the bound of allocation genes).
    pub reference_size: u32,
}

/// What happened to each offspring, for tests and statistics.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct VariationLog {
    pub crossed: Vec<bool>,
    pub mutated: Vec<bool>,
}

/// DEAP's `varAnd`: copies of the parents; each consecutive pair (0,1), (2,3)… crossed
/// with its probability; then each offspring mutated with its probability.
pub fn vary(rng: &mut Rng, parents: &[&Genome], v: &Variation) -> (Vec<Genome>, VariationLog) {
    let mut offspring: Vec<Genome> = parents.iter().map(|&g| g.clone()).collect();
    let mut log = VariationLog {
        crossed: vec![false; offspring.len()],
        mutated: vec![false; offspring.len()],
    };
    for i in (1..offspring.len()).step_by(2) {
        if rng.chance(v.crossover_probability) {
            let (left, right) = offspring.split_at_mut(i);
            match (&mut left[i - 1], &mut right[0]) {
                (Genome::Weights(a), Genome::Weights(b)) => two_point_crossover(rng, a, b),
                (Genome::Allocation(a), Genome::Allocation(b)) => two_point_crossover(rng, a, b),
                _ => unreachable!("a population holds one kind of genome"),
            }
            log.crossed[i - 1] = true;
            log.crossed[i] = true;
        }
    }
    for (k, g) in offspring.iter_mut().enumerate() {
        if rng.chance(v.mutation_probability) {
            match g {
                Genome::Weights(w) => {
                    gaussian_mutation(rng, w, v.weight_gene_probability, v.weight_sigma)
                }
                Genome::Allocation(a) => {
                    uniform_index_mutation(rng, a, v.allocation_gene_probability, v.reference_size)
                }
            }
            log.mutated[k] = true;
        }
    }
    (offspring, log)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cut_points_always_satisfy_the_bounds_and_cover_them() {
        let mut rng = Rng::new(1);
        for n in [2usize, 3, 10, 110] {
            let mut seen_first = vec![false; n + 1];
            let mut seen_last = vec![false; n + 1];
            for _ in 0..20_000 {
                let (c1, c2) = cut_points(&mut rng, n);
                assert!(1 <= c1 && c1 < c2 && c2 <= n, "n={n}: {c1} {c2}");
                seen_first[c1] = true;
                seen_last[c2] = true;
            }
            assert!(
                (1..n).all(|c| seen_first[c]),
                "n={n}: every first cut occurs"
            );
            assert!(
                (2..=n).all(|c| seen_last[c]),
                "n={n}: every second cut occurs"
            );
        }
    }

    #[test]
    fn crossover_swaps_exactly_one_middle_segment() {
        let mut rng = Rng::new(2);
        for _ in 0..1000 {
            let mut a: Vec<u32> = (0..10).collect();
            let mut b: Vec<u32> = (100..110).collect();
            two_point_crossover(&mut rng, &mut a, &mut b);
            let swapped: Vec<bool> = a.iter().map(|&g| g >= 100).collect();
            let first = swapped
                .iter()
                .position(|&s| s)
                .expect("at least one gene swaps");
            let last = swapped.iter().rposition(|&s| s).unwrap();
            assert!(first >= 1, "gene 0 never moves");
            assert!(
                swapped[first..=last].iter().all(|&s| s),
                "one contiguous segment"
            );
            for k in 0..10 {
                assert_eq!(
                    a[k] + b[k],
                    100 + 2 * k as u32,
                    "genes swap position for position"
                );
            }
        }
    }

    #[test]
    fn tournament_picks_the_best_aspirant_and_favours_the_fit() {
        let mut rng = Rng::new(3);
        let fitness = [0.1, 0.9, 0.5, 0.3];
        let picks = tournament(&mut rng, &fitness, 40_000, 3);
        let mut counts = [0usize; 4];
        picks.iter().for_each(|&p| counts[p] += 1);
        // P(best of 3 draws with replacement is index 1) = 1 − (3/4)^3 = 0.578.
        let share = counts[1] as f64 / 40_000.0;
        assert!((share - 0.578).abs() < 0.01, "{share}");
        // Index 0 wins only when all three aspirants are index 0: (1/4)^3.
        assert!((counts[0] as f64 / 40_000.0 - 1.0 / 64.0).abs() < 0.003);
        assert_eq!(tournament(&mut rng, &fitness, 50, 1).len(), 50);
    }

    #[test]
    fn vary_crosses_half_the_pairs_and_mutates_a_fifth_with_the_gene_rates() {
        let v = Variation {
            crossover_probability: 0.5,
            mutation_probability: 0.2,
            weight_gene_probability: 0.05,
            weight_sigma: 1.0,
            allocation_gene_probability: 0.1,
            reference_size: 7,
        };
        let mut rng = Rng::new(4);
        let parent = Genome::Weights(vec![0.0; 110]);
        let parents: Vec<&Genome> = vec![&parent; 100];
        let (mut crossed, mut mutated, mut changed_genes, mut genes_of_mutated) = (0, 0, 0, 0);
        for _ in 0..200 {
            let (offspring, log) = vary(&mut rng, &parents, &v);
            crossed += log.crossed.iter().filter(|&&c| c).count();
            mutated += log.mutated.iter().filter(|&&m| m).count();
            for (g, &m) in offspring.iter().zip(&log.mutated) {
                let Genome::Weights(w) = g else {
                    unreachable!()
                };
                assert!(w.iter().all(|x| (-1.0..=1.0).contains(x)));
                let changed = w.iter().filter(|&&x| x != 0.0).count();
                if m {
                    changed_genes += changed;
                    genes_of_mutated += 110;
                } else {
                    assert_eq!(changed, 0, "only mutation changes all-zero parents");
                }
            }
        }
        let total = 200.0 * 100.0;
        assert!(
            (crossed as f64 / total - 0.5).abs() < 0.02,
            "crossed {}",
            crossed as f64 / total
        );
        assert!(
            (mutated as f64 / total - 0.2).abs() < 0.01,
            "mutated {}",
            mutated as f64 / total
        );
        let rate = changed_genes as f64 / genes_of_mutated as f64;
        assert!((rate - 0.05).abs() < 0.003, "gene rate {rate}");
    }

    #[test]
    fn allocation_mutation_keeps_indices_in_range_at_its_rate() {
        let mut rng = Rng::new(5);
        let mut changed = 0;
        let mut seen = [false; 7];
        for _ in 0..5_000 {
            let mut genes = vec![7u32; 20]; // 7 is out of range: any replaced gene shows
            uniform_index_mutation(&mut rng, &mut genes, 0.1, 7);
            for g in genes {
                if g != 7 {
                    changed += 1;
                    seen[g as usize] = true;
                }
            }
        }
        let rate = changed as f64 / 100_000.0;
        assert!((rate - 0.1).abs() < 0.005, "{rate}");
        assert!(seen.iter().all(|&s| s), "every index in [0, 6] is drawn");
    }

    #[test]
    fn gaussian_mutation_clamps_to_the_bounds() {
        let mut rng = Rng::new(6);
        let mut genes = vec![0.99; 1000];
        gaussian_mutation(&mut rng, &mut genes, 1.0, 10.0);
        assert!(genes.iter().all(|g| (-1.0..=1.0).contains(g)));
        assert!(genes.contains(&1.0) && genes.contains(&-1.0));
    }
}
