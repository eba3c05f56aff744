//! An experiment's algorithm (docs/MODEL.md §9): a handle on a registered search, a plain
//! value that files, the command line and tables name it by. The thesis' six have constants
//! of their own; every other search is found by name in the registry.

use super::resampling::Resampling;
use super::search::map_elites::{MHET, MHOM};
use super::search::registry;
use super::search::ssga::{AMHET, ASHET, SHET, SHOM};
use super::search::{Keeps, Search};
use super::settings::Settings;
use crate::evo::genome::GenomeKind;
use crate::sim::environment::{QED_MAX_DIMENSIONS, Training};
use serde::de::{self, Deserializer, EnumAccess, VariantAccess, Visitor};
use serde::{Deserialize, Serialize, Serializer};
use std::fmt;
use std::hash::{Hash, Hasher};
use std::str::FromStr;

/// A registered search. Two handles are equal when they name the same search.
#[derive(Clone, Copy)]
pub struct Algorithm(&'static dyn Search);

impl Algorithm {
    /// SSGA, one controller for every dog.
    pub const SHOM: Algorithm = Algorithm(&SHOM);
    /// SSGA, one controller per dog.
    pub const SHET: Algorithm = Algorithm(&SHET);
    /// MAP-Elites, one controller for every dog.
    pub const MHOM: Algorithm = Algorithm(&MHOM);
    /// MAP-Elites, one controller per dog.
    pub const MHET: Algorithm = Algorithm(&MHET);
    /// SSGA over allocations of SHOM's archived controllers to dogs.
    pub const ASHET: Algorithm = Algorithm(&ASHET);
    /// SSGA over allocations of MHOM's archived controllers to dogs.
    pub const AMHET: Algorithm = Algorithm(&AMHET);

    /// The thesis' six, in its order: the study's experiments on each difficulty.
    pub const THESIS: [Algorithm; 6] = [
        Algorithm::SHOM,
        Algorithm::SHET,
        Algorithm::MHOM,
        Algorithm::MHET,
        Algorithm::ASHET,
        Algorithm::AMHET,
    ];

    /// Every registered search, in the study's order.
    pub fn all() -> Vec<Algorithm> {
        registry::all().into_iter().map(Algorithm).collect()
    }

    /// The names `all` has, as the command line takes them.
    pub fn names() -> Vec<&'static str> {
        registry::all().into_iter().map(|s| s.name()).collect()
    }

    /// Its place in the study's order.
    pub fn rank(self) -> usize {
        registry::all()
            .iter()
            .position(|s| s.name() == self.name())
            .unwrap_or(usize::MAX)
    }

    pub fn search(self) -> &'static dyn Search {
        self.0
    }

    pub fn name(self) -> &'static str {
        self.0.name()
    }

    pub fn genome_kind(self) -> GenomeKind {
        self.0.genome()
    }

    pub fn keeps(self) -> Keeps {
        self.0.keeps()
    }

    /// For an allocation algorithm, the algorithm whose runs make its reference archive.
    pub fn reference_source(self) -> Option<Algorithm> {
        self.0.reference_source().map(|name| {
            name.parse()
                .expect("a registered search's reference is registered")
        })
    }

    /// Why it cannot be trained as `training` says, if it cannot: QED indexes an archive of
    /// elites, by at most three environment dimensions (one per axis).
    pub fn training_problem(self, training: &Training) -> Option<String> {
        let grid = training.qed_grid()?;
        if self.keeps() != Keeps::Archive {
            return Some(format!(
                "QED indexes an archive of elites by environment: {self} keeps a population, not an archive (use one of {})",
                Self::listed(|a| a.keeps() == Keeps::Archive)
            ));
        }
        let n = grid.dimensions.len();
        (n > QED_MAX_DIMENSIONS).then(|| {
            format!(
                "QED's archive has {QED_MAX_DIMENSIONS} axes, one per environment dimension at most: this grid has {n} dimensions"
            )
        })
    }

    /// Why it cannot run with `settings`, if it cannot (CMA-ME: a population its emitters
    /// share evenly).
    pub fn settings_problem(self, settings: &Settings) -> Option<String> {
        self.0.settings_problem(settings)
    }

    /// Why it cannot re-sample as `resampling` says, if it cannot: SSGA already evaluates
    /// its whole population afresh every generation.
    pub fn resampling_problem(self, resampling: Resampling) -> Option<String> {
        (!resampling.is_never() && !self.0.resamples()).then(|| {
            format!(
                "{self} does not re-evaluate its elites: re-sampling ({resampling}) applies to {}",
                Self::listed(|a| a.0.resamples())
            )
        })
    }

    /// The names of the algorithms `keep` keeps, for messages ("mhom, mhet").
    fn listed(keep: impl Fn(Algorithm) -> bool) -> String {
        let names: Vec<&str> = Algorithm::all()
            .into_iter()
            .filter(|&a| keep(a))
            .map(Algorithm::name)
            .collect();
        names.join(", ")
    }
}

impl PartialEq for Algorithm {
    fn eq(&self, other: &Self) -> bool {
        self.name() == other.name()
    }
}

impl Eq for Algorithm {}

impl Hash for Algorithm {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.name().hash(state);
    }
}

impl fmt::Display for Algorithm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.0.label())
    }
}

impl fmt::Debug for Algorithm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.0.identifier())
    }
}

impl FromStr for Algorithm {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        registry::find(s).map(Algorithm).ok_or_else(|| {
            format!(
                "unknown algorithm `{s}`: expected one of {}",
                Algorithm::names().join(", ")
            )
        })
    }
}

/// Written as an enum's unit variant (`algorithm: Mhom`), as files always have.
impl Serialize for Algorithm {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_unit_variant("Algorithm", self.rank() as u32, self.0.identifier())
    }
}

impl<'de> Deserialize<'de> for Algorithm {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_enum("Algorithm", &[], AlgorithmVisitor)
    }
}

struct AlgorithmVisitor;

impl<'de> Visitor<'de> for AlgorithmVisitor {
    type Value = Algorithm;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "an algorithm, one of {}", identifiers())
    }

    fn visit_enum<A: EnumAccess<'de>>(self, data: A) -> Result<Algorithm, A::Error> {
        let (identifier, variant) = data.variant::<Identifier>()?;
        variant.unit_variant()?;
        named(&identifier.0)
    }

    fn visit_str<E: de::Error>(self, s: &str) -> Result<Algorithm, E> {
        named(s)
    }
}

/// The algorithm a file names `identifier`, or an error that lists the ones it may name.
fn named<E: de::Error>(identifier: &str) -> Result<Algorithm, E> {
    registry::all()
        .into_iter()
        .find(|s| s.identifier() == identifier)
        .map(Algorithm)
        .ok_or_else(|| {
            E::custom(format!(
                "unknown algorithm `{identifier}`: expected one of {}",
                identifiers()
            ))
        })
}

fn identifiers() -> String {
    let names: Vec<String> = registry::all()
        .into_iter()
        .map(|s| format!("`{}`", s.identifier()))
        .collect();
    names.join(", ")
}

/// A variant's name, read as an identifier.
struct Identifier(String);

impl<'de> Deserialize<'de> for Identifier {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Identifier;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an algorithm's name")
            }
            fn visit_str<E: de::Error>(self, s: &str) -> Result<Identifier, E> {
                Ok(Identifier(s.to_string()))
            }
        }
        d.deserialize_identifier(V)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn files_name_algorithms_as_they_always_have() {
        let text = ron::to_string(&vec![Algorithm::MHOM, Algorithm::AMHET]).unwrap();
        assert_eq!(text, "[Mhom,Amhet]");
        let back: Vec<Algorithm> = ron::from_str(&text).unwrap();
        assert_eq!(back, vec![Algorithm::MHOM, Algorithm::AMHET]);
        let e = ron::from_str::<Algorithm>("Mhomm").unwrap_err().to_string();
        assert!(
            e.contains("unknown algorithm `Mhomm`") && e.contains("`Amhet`"),
            "{e}"
        );
    }

    #[test]
    fn the_command_line_names_them_in_any_case() {
        assert_eq!("MHet".parse::<Algorithm>().unwrap(), Algorithm::MHET);
        assert_eq!(Algorithm::MHET.to_string(), "MHET");
        let e = "cmaes".parse::<Algorithm>().unwrap_err();
        assert!(
            e.contains("shom, shet, mhom, mhet, ashet, amhet, cma-me, deep-grid"),
            "{e}"
        );
        assert_eq!(Algorithm::AMHET.reference_source(), Some(Algorithm::MHOM));
        assert!(Algorithm::SHOM.rank() < Algorithm::MHOM.rank());
    }
}
