//! The integration tests' one harness: every run of the `sheepdog` binary, bounded in time
//! so that a hang fails a test instead of stalling it, and the set-ups and readings that
//! more than one test file needs.
//!
//! - `spawn`: the binary as a `Command`, a command run to its end (`Ran`), and the checks of
//!   how it ended (`assert_ok`, `assert_refused`);
//! - `started`: a command left running in the background, to signal and to wait on;
//! - `evolve`: the arguments of one `sheepdog evolve`, built one by one;
//! - `setup`: the shipped scenes, the fixed genomes, small experiments, thread pools;
//! - `files`: what runs leave on disk, read and compared.

#![allow(dead_code)] // each test file uses its own part of the harness

pub mod evolve;
pub mod files;
pub mod setup;
pub mod spawn;
pub mod started;
