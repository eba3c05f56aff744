//! The searches (docs/MODEL.md §9, "Searches"): the interface the evolution loop drives,
//! each search in its own file, and the registry that lists them.

pub mod cma_es;
pub mod cma_me;
pub mod deep_grid;
pub mod interface;
pub mod map_elites;
pub mod registry;
pub mod ssga;

pub use interface::{Asked, Held, Keeps, Kept, Memory, Parts, Search};
