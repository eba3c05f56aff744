//! Damaged run files, fuzzed: real run directories are written once, then every kind of
//! file a run holds (and a genome file) is damaged many times over, by seeded mutations,
//! and fed to the command that reads it.
//!
//! A command passes when it either refuses the file (a non-zero exit, no panic, an error
//! naming the file, and nothing changed on disk) or accepts a file that is still valid.
//! A file is known to be invalid when the mutation cannot leave it valid (a truncation, a
//! number made NaN or infinite, a field removed or written twice); it is known to be
//! unchanged when it reads back as the same value, and then the command must give the
//! same result as on the original. Every command is bounded in time.
//!
//! The mutations are drawn from `SHEEPDOG_FUZZ_SEED` (default 1), which the test prints;
//! with `SHEEPDOG_FUZZ_VERBOSE` set, every case says what it did and what the command said.

#[path = "../common/mod.rs"]
mod common;

mod fuzzed;
mod mutation;
mod reported;
mod runs;
mod targets;
