//! One module per subcommand: its arguments and what it prints.

pub mod batch;
pub mod bench;
pub mod evaluate;
pub mod evolve;
pub mod progress;
pub mod reference;
pub mod replay;
pub mod report;
pub mod robustness;
pub mod workbench;
