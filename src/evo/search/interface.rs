//! What a search is to the evolution loop (docs/MODEL.md §9, "Searches"): it names itself,
//! says what its genomes hold and what its result is, chooses each generation's genomes
//! and keeps what their evaluations gave. The loop does the rest the same for every search:
//! the first random population, the trial seeds, evaluation, re-sampling, counting, metrics
//! and checkpoints. A search keeps its own state between generations in `Memory`, plain
//! data that the checkpoint holds and the search checks on read.

use crate::evo::archive::{Archive, Individual};
use crate::evo::genome::{Decoder, Genome, GenomeKind};
use crate::evo::operators::Variation;
use crate::evo::settings::Settings;
use crate::sim::environment::Training;
use crate::sim::rng::Rng;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::any::Any;
use std::fmt;
use std::sync::Arc;

/// A search the loop can run. Adding one is a file that implements this and one line in
/// `registry.rs` (or a call to `registry::register`, from outside the crate).
pub trait Search: Send + Sync + 'static {
    /// The name the command line, the workbench and Python take: lower case letters,
    /// digits and `-` ("mhom", "cma-me").
    fn name(&self) -> &'static str;
    /// The name experiment and checkpoint files write it as: a RON identifier ("Mhom",
    /// "CmaMe").
    fn identifier(&self) -> &'static str;
    /// What tables and figures call it ("MHOM", "CMA-ME").
    fn label(&self) -> &'static str;
    /// One line for menus, `--help` and the docs' list of searches.
    fn about(&self) -> &'static str;
    /// What its genomes hold.
    fn genome(&self) -> GenomeKind;
    /// What its result is: its population (metrics over it, the archive its projection) or
    /// its archive (metrics over the archive, and re-sampling and QED apply).
    fn keeps(&self) -> Keeps;
    /// For an allocation search, the name of the search whose archives make its reference.
    fn reference_source(&self) -> Option<&'static str> {
        None
    }
    /// Whether elites of its archive may be re-evaluated (docs/MODEL.md §9, "Re-sampling").
    fn resamples(&self) -> bool {
        self.keeps() == Keeps::Archive
    }
    /// Why it cannot run with these settings, if it cannot.
    fn settings_problem(&self, settings: &Settings) -> Option<String> {
        let _ = settings;
        None
    }
    /// Generation 1's genomes: by default `population` random ones, each gene uniform in
    /// its range.
    fn first(&self, parts: &Parts<'_>, rng: &mut Rng) -> Asked {
        let genomes = (0..parts.settings.population)
            .map(|_| parts.decoder.random(rng))
            .collect();
        Asked::genomes(genomes)
    }
    /// The genomes of generation `held.generation + 1` (from 2), drawing every random
    /// number from `rng`.
    fn ask(&self, held: Held<'_>, parts: &Parts<'_>, rng: &mut Rng) -> Asked;
    /// Keeps a generation's evaluated genomes, in the order they were asked (the first
    /// generation's too): into its archive and its memory.
    fn tell(&self, kept: Kept<'_>, parts: &Parts<'_>, offspring: &[Individual]);
    /// Problems with a state read back, as (field under `evolution`, message): its memory,
    /// and its archive against its population where one follows from the other. `genes` is
    /// the length of the run's genomes.
    fn state_problems(
        &self,
        held: Held<'_>,
        settings: &Settings,
        genes: usize,
    ) -> Vec<(String, String)> {
        let _ = (settings, genes);
        match held.memory.is_empty() {
            true => Vec::new(),
            false => vec![(
                "memory".into(),
                format!("{} keeps no memory between generations", self.label()),
            )],
        }
    }
}

/// What a search's result is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Keeps {
    /// A population, replaced each generation (SSGA).
    Population,
    /// A grid archive of elites, offspring inserted into it (MAP-Elites and its kin).
    Archive,
}

/// A run's state as a search reads it.
#[derive(Clone, Copy)]
pub struct Held<'a> {
    /// Generations done.
    pub generation: u32,
    /// The last generation's evaluated genomes.
    pub population: &'a [Individual],
    pub archive: &'a Archive,
    pub memory: &'a Memory,
}

/// What a search changes when told a generation's evaluations.
pub struct Kept<'a> {
    /// Generations done before this one.
    pub generation: u32,
    /// The generation before's evaluated genomes.
    pub population: &'a [Individual],
    pub archive: &'a mut Archive,
    pub memory: &'a mut Memory,
    /// What the search noted when it asked for these genomes (`Asked::note`).
    pub note: &'a Memory,
    /// The run's generator after the ask, for any draw the search makes when told.
    pub rng: &'a mut Rng,
}

/// What a search asks to have evaluated, and what it notes for when it is told.
#[derive(Clone, Debug, PartialEq)]
pub struct Asked {
    pub genomes: Vec<Genome>,
    /// What the search's `tell` needs of the asking that its memory does not hold (CMA-ME:
    /// the solutions before they were clipped into genomes); empty by default.
    pub note: Memory,
}

impl Asked {
    /// Genomes with nothing noted.
    pub fn genomes(genomes: Vec<Genome>) -> Asked {
        Asked {
            genomes,
            note: Memory::default(),
        }
    }
}

/// What a search needs of its run besides its state.
pub struct Parts<'a> {
    pub settings: &'a Settings,
    pub decoder: Decoder<'a>,
    pub variation: Variation,
    pub training: &'a Training,
}

impl Parts<'_> {
    /// The archive before anything is kept (under QED indexed by environment first).
    pub fn empty_archive(&self) -> Archive {
        Archive::for_training(self.settings.bins, self.training)
    }
}

/// A search's own state between generations, as plain data: empty for searches that keep
/// none, otherwise the search's state written as RON text, which the search encodes and
/// decodes (`Memory::of`, `decoded`) and the checkpoint holds as a string. The state it
/// was made of is kept beside the text, so that a run decodes it only when it was read
/// back; both are the same value, since RON reads back every bit it writes.
#[derive(Clone, Default)]
pub struct Memory {
    text: Option<String>,
    state: Option<Arc<dyn Any + Send + Sync>>,
}

impl Memory {
    pub fn is_empty(&self) -> bool {
        self.text.is_none()
    }

    /// `state` as a memory. Numbers keep every bit: RON writes the shortest text that reads
    /// back to the same value. The text is RON's compact form, but with its strings
    /// written whole (raw where they hold a quote), since escaping them character by
    /// character is slow on megabytes of them (Deep-Grid's packed genes).
    pub fn of<T: Serialize + Send + Sync + 'static>(state: T) -> Memory {
        let compact = ron::ser::PrettyConfig::new()
            .new_line("")
            .indentor("")
            .separator("")
            .compact_arrays(true)
            .compact_structs(true)
            .compact_maps(true)
            .escape_strings(false);
        let text = ron::ser::to_string_pretty(&state, compact);
        Memory {
            text: Some(text.expect("a search's state is plain data")),
            state: Some(Arc::new(state)),
        }
    }

    /// The state this memory holds, or why it holds none of that type.
    pub fn decoded<T: DeserializeOwned + Clone + 'static>(&self) -> Result<T, String> {
        if let Some(state) = self.state.as_ref().and_then(|s| s.downcast_ref::<T>()) {
            return Ok(state.clone());
        }
        let text = self.text.as_deref().ok_or("the memory is empty")?;
        ron::from_str(text).map_err(|e| e.to_string())
    }
}

impl PartialEq for Memory {
    fn eq(&self, other: &Self) -> bool {
        self.text == other.text
    }
}

impl fmt::Debug for Memory {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Memory({:?})", self.text)
    }
}

impl Serialize for Memory {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.text.serialize(s)
    }
}

impl<'de> Deserialize<'de> for Memory {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Ok(Memory {
            text: Option::<String>::deserialize(d)?,
            state: None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    struct State {
        cell: [u32; 3],
        values: Vec<f64>,
        text: String,
        maybe: Option<u8>,
    }

    #[test]
    fn a_memory_is_compact_ron_with_its_strings_written_whole() {
        let plain = State {
            cell: [1, 2, 3],
            values: vec![0.1, 1.0 / 3.0],
            text: "AAAA+/==".into(),
            maybe: Some(4),
        };
        let memory = Memory::of(plain.clone());
        // Without a quote to escape, the text is RON's compact form exactly.
        assert_eq!(
            memory.text.as_deref(),
            Some(ron::to_string(&plain).unwrap().as_str())
        );
        let quoted = State {
            text: "a \"quoted\" word".into(),
            ..plain
        };
        let text = Memory::of(quoted.clone()).text.unwrap();
        assert!(text.contains("r#\"a \"quoted\" word\"#"), "{text}");
        let read: Memory =
            ron::from_str(&ron::to_string(&Memory::of(quoted.clone())).unwrap()).unwrap();
        assert_eq!(read.decoded::<State>().unwrap(), quoted);
    }
}
