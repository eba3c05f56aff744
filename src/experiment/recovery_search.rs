//! Which search the robustness measurement recovers with (docs/MODEL.md §15), as a study
//! file and the command line name it; `analysis::measure::robustness::recovery` runs it.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Which search fills a robustness row's `recovered`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SearchKind {
    /// Successive halving over the candidates of highest prior, at the same budget of
    /// trials: of the searches, the one that realised most of the oracle's gain.
    #[default]
    Racing,
    /// ITE in the archive's own space, with a shrunk prior and estimated noise.
    Ite,
    /// ITE over the behaviour descriptors with the recorded fitness as its prior and a
    /// fixed noise: the search of measurements made before the archive's space was used.
    DescriptorIte,
}

impl SearchKind {
    pub const ALL: [SearchKind; 3] = [
        SearchKind::Racing,
        SearchKind::Ite,
        SearchKind::DescriptorIte,
    ];

    pub fn is_default(&self) -> bool {
        *self == SearchKind::default()
    }

    /// Its name on the command line and in `robustness.csv`.
    pub fn name(self) -> &'static str {
        match self {
            SearchKind::Ite => "ite",
            SearchKind::Racing => "racing",
            SearchKind::DescriptorIte => "descriptor-ite",
        }
    }

    /// What it is, in a few words.
    pub fn about(self) -> &'static str {
        match self {
            SearchKind::Ite => {
                "Intelligent Trial and Error's Bayesian optimisation in the archive's own space, prior = recorded fitness shrunk by its trials"
            }
            SearchKind::Racing => {
                "successive halving over the candidates of highest prior, on trials common to them"
            }
            SearchKind::DescriptorIte => {
                "Intelligent Trial and Error's Bayesian optimisation over the behaviour descriptors, prior = recorded fitness"
            }
        }
    }

    /// Measurements made before there was a choice of search used `descriptor-ite`.
    pub fn earlier() -> Self {
        SearchKind::DescriptorIte
    }
}

impl fmt::Display for SearchKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for SearchKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        SearchKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = SearchKind::ALL.iter().map(|k| k.name()).collect();
                format!("`{s}` is no recovery search: {}", names.join(", "))
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn searches_are_read_by_name() {
        for k in SearchKind::ALL {
            assert_eq!(k.name().parse::<SearchKind>(), Ok(k));
        }
        let e = "ga".parse::<SearchKind>().unwrap_err();
        assert!(
            e.contains("`ga`") && e.contains("racing, ite, descriptor-ite"),
            "{e}"
        );
    }
}
