//! Recovery by racing (successive halving, Karnin et al. 2013; docs/MODEL.md §15): the
//! candidates first in the search's order race on trials common to all of them; each
//! round keeps the better half, whose trials then double.

/// How a race of `arms` candidates spends a budget of `trials` trials: the number that
/// race (the most, up to `arms`, of which k · ⌈log₂ k⌉ trials fit), and per round the
/// candidates left and the trials each then runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Schedule {
    pub racing: usize,
    /// (candidates in the round, trials each runs in it).
    pub rounds: Vec<(usize, u32)>,
}

fn rounds_for(k: usize) -> u32 {
    (usize::BITS - (k.max(1) - 1).leading_zeros()).max(1)
}

/// The schedule of a race over at most `arms` candidates with `trials` trials in all:
/// k candidates race where k · ⌈log₂ k⌉ ≤ `trials` (at least one), over R = max(1,
/// ⌈log₂ k⌉) rounds of ⌊trials / R⌋ trials each; round r's n_r candidates run
/// max(1, ⌊⌊trials / R⌋ / n_r⌋) trials each, and ⌈n_r / 2⌉ go on. No trials, no rounds:
/// the first candidate is chosen unraced.
pub fn schedule(arms: usize, trials: u32) -> Schedule {
    if trials == 0 {
        return Schedule {
            racing: 1,
            rounds: Vec::new(),
        };
    }
    let fits = |k: usize| k as u64 * rounds_for(k) as u64 <= trials as u64;
    let racing = (1..=arms.max(1)).rev().find(|&k| fits(k)).unwrap_or(1);
    let per_round = trials / rounds_for(racing);
    let mut rounds = Vec::new();
    let mut left = racing;
    while left > 1 || rounds.is_empty() {
        rounds.push((left, (per_round / left as u32).max(1)));
        left = left.div_ceil(2);
        if left == 1 {
            break;
        }
    }
    Schedule { racing, rounds }
}

/// What a race did: per round the candidates that ran and their means over every trial
/// they ran so far, and the one it chose.
#[derive(Clone, Debug, PartialEq)]
pub struct RaceResult {
    pub rounds: Vec<Vec<(usize, f64)>>,
    pub chosen: usize,
}

/// Races the first candidates of `order` with `trials` trials in all (`schedule`):
/// `evaluate(candidate, round, n)` gives the scores of the round's trials 0 … n − 1,
/// the same trials for every candidate of the round. After each round the candidates
/// are ranked by their mean over all their trials (of equals the earlier in `order`
/// first) and the better half, rounded up, goes on; the last round's best is chosen.
pub fn race(
    order: &[usize],
    trials: u32,
    mut evaluate: impl FnMut(usize, u32, u32) -> Vec<f64>,
) -> RaceResult {
    assert!(!order.is_empty(), "a race needs candidates");
    let plan = schedule(order.len(), trials);
    /// A candidate in the race: its place in `order`, and the sum and count of its scores.
    struct Runner {
        candidate: usize,
        place: usize,
        sum: f64,
        count: usize,
    }
    let mut alive: Vec<Runner> = order[..plan.racing]
        .iter()
        .enumerate()
        .map(|(place, &candidate)| Runner {
            candidate,
            place,
            sum: 0.0,
            count: 0,
        })
        .collect();
    let mean = |r: &Runner| r.sum / r.count.max(1) as f64;
    let mut rounds = Vec::new();
    for (round, &(_, each)) in plan.rounds.iter().enumerate() {
        for runner in alive.iter_mut() {
            let scores = evaluate(runner.candidate, round as u32, each);
            runner.sum += scores.iter().sum::<f64>();
            runner.count += scores.len();
        }
        // Best first; of equals, the earlier in the order.
        alive.sort_by(|a, b| mean(b).total_cmp(&mean(a)).then(a.place.cmp(&b.place)));
        rounds.push(alive.iter().map(|r| (r.candidate, mean(r))).collect());
        alive.truncate(alive.len().div_ceil(2));
    }
    let chosen = alive[0].candidate;
    RaceResult { rounds, chosen }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eight_candidates_on_24_trials_race_one_two_and_four_trials() {
        // 8 · ⌈log₂ 8⌉ = 24 trials fit, in 3 rounds of 8 trials: 8 × 1, 4 × 2, 2 × 4.
        assert_eq!(
            schedule(8, 24),
            Schedule {
                racing: 8,
                rounds: vec![(8, 1), (4, 2), (2, 4)]
            }
        );
        // The thesis' budget of 20 evaluations of 3 trials: 15 race (15 · 4 = 60).
        let s = schedule(229, 60);
        assert_eq!(s.racing, 15);
        assert_eq!(s.rounds, vec![(15, 1), (8, 1), (4, 3), (2, 7)]);
        let spent: u32 = s.rounds.iter().map(|&(n, t)| n as u32 * t).sum();
        assert!(spent <= 60, "{spent}");
        // Fewer candidates than the budget allows all race.
        assert_eq!(schedule(3, 60).racing, 3);
        assert_eq!(schedule(1, 60).rounds, vec![(1, 60)]);
        assert_eq!(schedule(8, 0).rounds, Vec::new());
        let r = race(&[3, 1], 0, |_, _, _| unreachable!());
        assert_eq!(r.chosen, 3);
    }

    #[test]
    fn a_race_of_eight_keeps_the_better_half_each_round() {
        // Candidate c scores c / 10 on every trial; the order lists them worst first.
        let order: Vec<usize> = (0..8).collect();
        let mut ran = Vec::new();
        let r = race(&order, 24, |c, round, n| {
            ran.push((c, round, n));
            vec![c as f64 / 10.0; n as usize]
        });
        assert_eq!(r.chosen, 7);
        assert_eq!(r.rounds[0].len(), 8);
        assert_eq!(
            r.rounds[1].iter().map(|e| e.0).collect::<Vec<_>>(),
            vec![7, 6, 5, 4]
        );
        assert_eq!(
            r.rounds[2].iter().map(|e| e.0).collect::<Vec<_>>(),
            vec![7, 6]
        );
        assert_eq!(ran.iter().map(|e| e.2).sum::<u32>(), 24);
        assert!(ran.contains(&(6, 2, 4)));
    }

    #[test]
    fn means_are_over_every_trial_a_candidate_ran() {
        // Candidate 1 wins round 0 by luck and loses on the trials of round 1.
        let r = race(&[0, 1, 2, 3], 8, |c, round, n| {
            let v = match (c, round) {
                (1, 0) => 1.0,
                (1, _) => 0.0,
                (0, _) => 0.6,
                _ => 0.1,
            };
            vec![v; n as usize]
        });
        assert_eq!(r.chosen, 0);
        // 4 race in 2 rounds of 4 trials: one trial each, then two each. Candidate 1's
        // mean after round 1 is over its three trials: (1 + 0 + 0) / 3.
        let one = r.rounds[1].iter().find(|e| e.0 == 1).unwrap().1;
        assert!((one - 1.0 / 3.0).abs() < 1e-12, "{one}");
    }
}
