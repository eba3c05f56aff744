//! The searches (docs/MODEL.md §9, "Searches"): the interface the evolution loop drives,
//! each search in its own file, and the registry that lists them.

pub mod interface;
pub mod map_elites;
pub mod registry;
pub mod ssga;

pub use interface::{Held, Keeps, Kept, Memory, Parts, Search};
