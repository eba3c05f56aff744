//! What an evaluation's fitness is made of its trials' scores (docs/MODEL.md §19): their
//! mean, as the thesis, or the mean of the worst share of them (a lower-tail CVaR), for a
//! swarm that must hold under the hard changes of its training.

use super::evaluation::Evaluation;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum Objective {
    /// The mean of the trial scores.
    #[default]
    Mean,
    /// The mean of the ⌈q · T⌉ lowest of the T trial scores, q in (0, 1]: `Worst(1.0)` is
    /// the mean, `Worst(0.0001)` the worst trial.
    Worst(f64),
}

impl Objective {
    pub fn is_mean(&self) -> bool {
        *self == Objective::Mean
    }

    /// How many of `trials` scores the fitness averages.
    pub fn counted(&self, trials: usize) -> usize {
        match *self {
            Objective::Mean => trials,
            Objective::Worst(q) => ((q * trials as f64).ceil() as usize).clamp(1, trials.max(1)),
        }
    }

    /// The fitness of an evaluation whose trials scored `scores` (in trial order). The
    /// mean sums in trial order; the worst share sums from the lowest score up.
    pub fn fitness(&self, scores: &[f64]) -> f64 {
        let n = scores.len().max(1) as f64;
        match self {
            Objective::Mean => scores.iter().sum::<f64>() / n,
            Objective::Worst(_) => {
                let mut sorted = scores.to_vec();
                sorted.sort_by(f64::total_cmp);
                let k = self.counted(scores.len());
                sorted[..k].iter().sum::<f64>() / k.max(1) as f64
            }
        }
    }

    /// `evaluation` with its fitness made of its trials' scores by this objective: as it is
    /// under the mean (whose sum in trial order `Evaluation::from_trials` already made).
    pub fn scored(&self, mut evaluation: Evaluation) -> Evaluation {
        if !self.is_mean() {
            evaluation.fitness = self.fitness(&evaluation.scores());
        }
        evaluation
    }

    /// Why it cannot score an evaluation, if it cannot.
    pub fn problem(&self) -> Option<String> {
        match *self {
            Objective::Worst(q) if !(q > 0.0 && q <= 1.0) => Some(format!(
                "Worst({q}) averages the worst share q of the trials: q must be in (0, 1]"
            )),
            _ => None,
        }
    }

    /// What a report's label says of it: "", or "-W0.33".
    pub fn suffix(&self) -> String {
        match self {
            Objective::Mean => String::new(),
            Objective::Worst(q) => format!("-W{q}"),
        }
    }
}

impl fmt::Display for Objective {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Objective::Mean => f.write_str("mean"),
            Objective::Worst(q) => write!(f, "worst-{q}"),
        }
    }
}

impl FromStr for Objective {
    type Err = String;
    /// `mean`, or `worst-Q` with Q in (0, 1].
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || {
            format!(
                "unknown objective `{s}`: expected mean, or worst-Q with Q in (0, 1] (worst-0.34: the mean of the worst third of the trials)"
            )
        };
        if s.eq_ignore_ascii_case("mean") {
            return Ok(Objective::Mean);
        }
        let q: f64 = s
            .strip_prefix("worst-")
            .and_then(|q| q.parse().ok())
            .ok_or_else(bad)?;
        let o = Objective::Worst(q);
        match o.problem() {
            Some(p) => Err(p),
            None => Ok(o),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_worst_share_averages_the_lowest_scores() {
        let scores = [0.9, 0.2, 0.5, 0.1, 1.0, 0.6];
        assert_eq!(
            Objective::Mean.fitness(&scores),
            (0.9 + 0.2 + 0.5 + 0.1 + 1.0 + 0.6) / 6.0
        );
        // ⌈0.34 · 6⌉ = 3: the three lowest are 0.1, 0.2 and 0.5.
        let third = Objective::Worst(0.34);
        assert_eq!(third.counted(6), 3);
        assert_eq!(third.fitness(&scores), (0.1 + 0.2 + 0.5) / 3.0);
        // ⌈0.5 · 3⌉ = 2 of three trials.
        assert_eq!(Objective::Worst(0.5).fitness(&[0.4, 0.8, 0.0]), 0.2);
        assert_eq!(Objective::Worst(0.01).fitness(&scores), 0.1);
        assert_eq!(Objective::Worst(1.0).counted(6), 6);
    }

    #[test]
    fn objectives_are_read_and_refused_by_name() {
        assert_eq!("mean".parse::<Objective>(), Ok(Objective::Mean));
        assert_eq!(
            "worst-0.25".parse::<Objective>(),
            Ok(Objective::Worst(0.25))
        );
        for bad in ["worst-0", "worst-1.5", "worst", "median"] {
            let e = bad.parse::<Objective>().unwrap_err();
            assert!(e.contains("(0, 1]"), "{bad}: {e}");
        }
        assert_eq!(Objective::Worst(0.25).to_string(), "worst-0.25");
    }
}
