//! The rule by which the robustness measurement chooses a run's champion (docs/MODEL.md
//! §15), as a study file and the command line name it; `analysis::measure::robustness::champion`
//! applies it.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Which rule chooses the champion.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum ChampionRule {
    /// The grid rule for runs trained in a grid (randomised training, QED), the recorded
    /// fitness for runs evolved in one scene.
    #[default]
    Auto,
    /// The candidate of highest recorded fitness, for every run.
    Recorded,
    /// The grid rule for every run: a run evolved in one scene is chosen on the
    /// settings' grid.
    Grid,
}

impl ChampionRule {
    pub const ALL: [ChampionRule; 3] = [
        ChampionRule::Auto,
        ChampionRule::Recorded,
        ChampionRule::Grid,
    ];

    pub fn is_auto(&self) -> bool {
        *self == ChampionRule::Auto
    }

    pub fn name(self) -> &'static str {
        match self {
            ChampionRule::Auto => "auto",
            ChampionRule::Recorded => "recorded",
            ChampionRule::Grid => "grid",
        }
    }
}

impl fmt::Display for ChampionRule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ChampionRule {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        ChampionRule::ALL
            .into_iter()
            .find(|r| r.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| {
                format!("unknown champion rule `{s}`: expected one of auto, recorded, grid")
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules_are_read_by_name() {
        assert_eq!("grid".parse::<ChampionRule>(), Ok(ChampionRule::Grid));
        assert_eq!(
            "Recorded".parse::<ChampionRule>(),
            Ok(ChampionRule::Recorded)
        );
        assert!(
            "best"
                .parse::<ChampionRule>()
                .unwrap_err()
                .contains("auto, recorded, grid")
        );
    }
}
