//! What the report compares side by side: an algorithm with its re-sampling and its
//! training ("MHOM", "MHOM-AS", "SHOM-RT": randomised training, "MHOM-QED"), or a search
//! run elsewhere whose archive was recorded as the algorithm's (docs/MODEL.md §17:
//! "CMA-ME", recorded as MHOM).

use super::algorithm::Algorithm;
use super::resampling::Resampling;
use crate::sim::environment::TrainingKind;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::fmt;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Variant {
    pub algorithm: Algorithm,
    pub resampling: Resampling,
    /// The search that chose the genomes, when it is not the algorithm's own.
    pub search: Option<SearchName>,
    /// How its trials were set: in one scene, in random environments, or QED
    /// (docs/MODEL.md §19).
    pub training: TrainingKind,
}

impl Variant {
    pub fn new(algorithm: Algorithm, resampling: Resampling) -> Self {
        Variant {
            algorithm,
            resampling,
            search: None,
            training: TrainingKind::OneScene,
        }
    }

    /// The study's order: by algorithm, each followed by its re-sampling variants, each
    /// of those by its training (one scene, randomised, QED); the searches run elsewhere
    /// after all of them, by name.
    pub fn rank(self) -> (usize, Option<SearchName>) {
        let a = self.algorithm.rank();
        let r = Resampling::ALL
            .iter()
            .position(|&x| x == self.resampling)
            .unwrap_or(0);
        let kinds = TrainingKind::ALL.len();
        let t = TrainingKind::ALL
            .iter()
            .position(|&x| x == self.training)
            .unwrap_or(0);
        let own = kinds * (a * Resampling::ALL.len() + r) + t;
        match self.search {
            None => (own, None),
            Some(name) => (usize::MAX, Some(name)),
        }
    }
}

impl From<Algorithm> for Variant {
    fn from(algorithm: Algorithm) -> Self {
        Variant::new(algorithm, Resampling::Never)
    }
}

impl fmt::Display for Variant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.search {
            Some(name) => write!(f, "{name}"),
            None => write!(
                f,
                "{}{}{}",
                self.algorithm,
                self.resampling.suffix(),
                self.training.suffix()
            ),
        }
    }
}

/// The name of a search run elsewhere, as tables and figures label it: 1 to 16 letters,
/// digits, `-`, `_` or `.` ("CMA-ME"). Kept inline, so that a variant stays a plain value.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SearchName {
    bytes: [u8; SearchName::MAX],
    len: u8,
}

impl SearchName {
    pub const MAX: usize = 16;

    pub fn new(name: &str) -> Result<Self, String> {
        let allowed = |c: char| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.');
        if name.is_empty() || name.len() > Self::MAX || !name.chars().all(allowed) {
            return Err(format!(
                "`{name}` cannot name a search: use 1 to {} letters, digits, -, _ and .",
                Self::MAX
            ));
        }
        let mut bytes = [0; Self::MAX];
        bytes[..name.len()].copy_from_slice(name.as_bytes());
        Ok(SearchName {
            bytes,
            len: name.len() as u8,
        })
    }

    pub fn as_str(&self) -> &str {
        std::str::from_utf8(&self.bytes[..self.len as usize]).expect("built from a str")
    }
}

impl fmt::Display for SearchName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl fmt::Debug for SearchName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:?}", self.as_str())
    }
}

impl Serialize for SearchName {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for SearchName {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        SearchName::new(&text).map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_search_name_is_short_and_plain() {
        assert_eq!(SearchName::new("CMA-ME").unwrap().as_str(), "CMA-ME");
        assert_eq!(SearchName::new(&"x".repeat(16)).unwrap().as_str().len(), 16);
        for bad in ["", "a b", "CMA/ME", &"x".repeat(17)] {
            assert!(SearchName::new(bad).is_err(), "{bad:?}");
        }
        let outside = Variant {
            search: Some(SearchName::new("CMA-ME").unwrap()),
            ..Variant::from(Algorithm::MHOM)
        };
        assert_eq!(outside.to_string(), "CMA-ME");
        assert!(outside.rank() > Variant::from(Algorithm::AMHET).rank());
        let trained = Variant {
            training: TrainingKind::Randomised,
            ..Variant::new(Algorithm::MHOM, Resampling::Archive)
        };
        assert_eq!(trained.to_string(), "MHOM-AS-RT");
        let qed = Variant {
            training: TrainingKind::Qed,
            ..Variant::from(Algorithm::MHOM)
        };
        assert_eq!(qed.to_string(), "MHOM-QED");
        assert!(Variant::from(Algorithm::MHOM).rank() < qed.rank());
        assert!(qed.rank() < Variant::new(Algorithm::MHOM, Resampling::Archive).rank());
        let plain = Variant::new(Algorithm::MHOM, Resampling::Archive);
        assert!(plain.rank() < trained.rank());
        assert!(trained.rank() < Variant::new(Algorithm::MHOM, Resampling::Adaptive).rank());
        let text = ron::to_string(&Some(SearchName::new("CMA-ME").unwrap())).unwrap();
        assert_eq!(
            ron::from_str::<Option<SearchName>>(&text)
                .unwrap()
                .unwrap()
                .as_str(),
            "CMA-ME"
        );
        assert!(ron::from_str::<SearchName>("\"a b\"").is_err());
    }
}
