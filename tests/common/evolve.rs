//! `sheepdog evolve`, argument by argument: `evolve().scene(…).algorithm("mhom").out(dir)`,
//! then run (`run`, `run_ok`), started in the background (`command`), or its arguments
//! taken as they are (`args`).

use super::spawn::{Ran, assert_ok, output_within, sheepdog};
use std::path::Path;
use std::process::Command;
use std::time::Duration;

/// The arguments of one `sheepdog evolve`. Always `--quiet`: the tests read what a run
/// writes, and what it prints only when it fails.
#[derive(Clone, Debug)]
pub struct Evolve {
    args: Vec<String>,
}

/// `sheepdog evolve --quiet`, to which the builder's methods add.
pub fn evolve() -> Evolve {
    Evolve {
        args: vec!["evolve".into(), "--quiet".into()],
    }
}

fn text(path: &Path) -> String {
    path.to_str()
        .unwrap_or_else(|| panic!("{} is not UTF-8", path.display()))
        .to_string()
}

impl Evolve {
    /// Any argument the methods below do not name.
    pub fn arg(mut self, arg: impl Into<String>) -> Self {
        self.args.push(arg.into());
        self
    }

    fn option(self, name: &str, value: impl ToString) -> Self {
        self.arg(name).arg(value.to_string())
    }

    /// `--scene`: a scene file, or a shipped scene's name.
    pub fn scene(self, scene: &str) -> Self {
        self.option("--scene", scene)
    }

    /// `--algorithm`, by its command-line name (`mhom`, `ashet`, …).
    pub fn algorithm(self, name: &str) -> Self {
        self.option("--algorithm", name)
    }

    pub fn population(self, n: u32) -> Self {
        self.option("--population", n)
    }

    pub fn generations(self, n: u32) -> Self {
        self.option("--generations", n)
    }

    pub fn seed(self, seed: u64) -> Self {
        self.option("--seed", seed)
    }

    /// `--reference`: the reference archive of an allocation run.
    pub fn reference(self, archive: impl AsRef<Path>) -> Self {
        let archive = text(archive.as_ref());
        self.option("--reference", archive)
    }

    /// `--out`: the run directory.
    pub fn out(self, dir: impl AsRef<Path>) -> Self {
        let dir = text(dir.as_ref());
        self.option("--out", dir)
    }

    pub fn stop_after(self, generations: u32) -> Self {
        self.option("--stop-after", generations)
    }

    pub fn resume(self) -> Self {
        self.arg("--resume")
    }

    pub fn force(self) -> Self {
        self.arg("--force")
    }

    /// The arguments, `evolve` first.
    pub fn args(&self) -> &[String] {
        &self.args
    }

    /// The `sheepdog` command that evolves so (from the crate's root).
    pub fn command(&self) -> Command {
        let mut cmd = sheepdog();
        cmd.args(&self.args);
        cmd
    }

    /// Runs it to the end, bounded by `limit`: what it did.
    pub fn run_within(&self, limit: Duration) -> Ran {
        output_within(&mut self.command(), limit)
    }

    /// Runs it to the end, bounded by the harness' `LIMIT`: what it did.
    pub fn run(&self) -> Ran {
        self.run_within(super::spawn::LIMIT)
    }

    /// Runs it, which must succeed (`assert_ok`).
    #[track_caller]
    pub fn run_ok(&self) -> Ran {
        let out = self.run();
        assert_ok(&out);
        out
    }
}
